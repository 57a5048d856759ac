/*
 * live.h - live mode (docs/live.md, docs/design.md §6.3): Kroeger's stand computer
 * (Figure 8-1) in real time.  Every period a thread on absolute deadlines
 * reads the strut force F and the motor acceleration x_m'' from a rig
 * (rig.h), steps the computer side (discrete.h: vehicle analog,
 * stabilizer, reference) and writes the x0 command, behind the interlocks
 * of interlock.h; every cycle goes through a lock-free ring to the log
 * writer (livelog.h).
 *
 * A session: open the rig, warm up (command at hold; sensors, tare and
 * timing measured), arm (the checks below, on the control thread), fire
 * for the duration, ramp to hold, close.  Arming is refused, with the
 * reason, unless the sensors are alive and in range, the tare offsets are
 * within live.tare_max_*, the warm-up had no overrun and its p99 wake
 * latency plus p99 compute time fit in the period, and the exact
 * sampled loop of the rig model, the rig's transport delay and the chosen
 * computer at the burn's masses is stable (sampledloop.h: `margins
 * --preset P --live`; a refusal names the cause and the remedy).
 *
 * The session is a handle, in the shape of the offline run (run.h):
 *
 *   fs_live_create   the preset and the options; the rig spec is resolved
 *                    (rig.h, fs_rig_from_spec), nothing is opened yet
 *   fs_live_start    the session's control thread opens the rig, starts
 *                    the log writer and the loop: the warm-up runs
 *   fs_live_arm      the arming checks, once the warm-up has ended
 *   fs_live_fire     fires once armed (asked before, as soon as armed)
 *   fs_live_abort    trips a firing (the command ramps to hold), or
 *                    disarms before one; async-signal-safe
 *   fs_live_get_stage  where the session is, at any time, never waiting
 *   fs_live_wait     waits for the end; fs_live_get_result then holds it
 *   fs_live_free
 *
 * Every call but fs_live_wait returns at once, so a front end with a main
 * loop (the TUI's Live screen) drives a session with no thread of its own
 * and reads its stage each redraw; a command (`flightstand live`) makes
 * the same calls and waits.  The requests are C11 atomics that the loop
 * reads each cycle; the control thread waits on a condition variable
 * that the requests, and the log writer's tick for what the loop
 * published, signal (docs/live.md, "The session handle").  The loop
 * thread itself only loads and stores atomics.
 *
 * A front end watches the samples through o->monitor (decimated samples
 * and the session's stage, fed by the log writer thread: the loop thread
 * never waits on it).
 */
#ifndef FS_LIVE_H
#define FS_LIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "model/config.h"
#include "live/interlock.h"
#include "live/monitor.h"
#include "live/rig.h"
#include "live/rt.h"
#include "sim/run.h"
#include "base/status.h"

typedef struct {
	const char *rig;           /* the backend's spec (rig.h): "sim" (also
				      NULL), "replay:FILE", "udp:HOST:PORT"
				      with its options                       */
	fs_rig_faults faults;      /* sim: faults to inject                     */
	const fs_config *rig_cfg;  /* sim: the rig's own true values (--rig-set;
				      copied), NULL: the preset's            */
	double rate_hz;            /* 0: live.rate (a replay: its own rate)     */
	double duration_s;         /* 0: live.duration, else run.duration; a
				      replay: the recording's length          */
	const char *log_path;      /* NULL: no log file                         */
	bool fifo;                 /* ask for SCHED_FIFO (true)                 */
	bool check_margins;        /* refuse to arm on unstable margins (true);
				      false only to show an instability on a
				      lockstep rig                            */
	bool check_timing;         /* refuse to arm on warm-up overruns or
				      latency (true); false for benchmarks
				      that measure a loaded machine           */
	bool free_run;             /* lockstep rigs only: run cycles back to
				      back, not on the clock (timing figures
				      and the timing check then mean nothing:
				      skipped, overruns not counted)          */
	bool paced;                /* lockstep rigs only: like free_run, but
				      paced to the wall clock in blocks of 64
				      cycles, so a 3 s firing takes about 3 s:
				      a demonstration on a machine that cannot
				      hold the period (a classroom laptop) */
	const char *program;       /* what runs the session ("flightstand
				      0.1.0"), for the log's config block  */
	const char *const *overrides; /* the preset's overrides as the user
				      gave them ("reference.e=0.95"), for
				      the log's config block (n_overrides) */
	int n_overrides;
	fs_monitor *monitor;       /* NULL, or a front end's monitor
				      (monitor.h; one per session): fed by
				      the log writer, never by the loop      */
} fs_live_opts;

void fs_live_opts_default(fs_live_opts *o /* OUT */);

/* The timing figures, us. */
typedef struct { double p50, p99, p999, max; } fs_live_timing;

typedef struct {
	bool armed;
	char refusal[512];          /* why arming was refused ("" if armed)   */
	fs_live_state state;        /* at the end                             */
	fs_trip trip;               /* the first trip, FS_TRIP_NONE           */
	long trip_cycle;            /* its cycle, -1                          */
	double trip_t_s;            /* its firing time                        */
	double trip_F, trip_xdd_m, trip_x0_cmd; /* the sample it tripped on  */
	int trips;                  /* 0 or 1 (the first trip ends a firing) */
	double rate_hz, period_s, duration_s;
	uint64_t cycles, firing_samples, lost_samples, overruns;
	fs_rt_info rt;
	fs_live_timing latency_us, compute_us; /* over the whole run          */
	fs_live_timing warm_latency_us, warm_compute_us; /* the warm-up      */
	double tare_F, tare_xdd_m;
	double margins_delay_s;     /* the delay the arming check used        */
	bool margins_checked, margins_stable;
	double margins_rho;         /* the sampled loop's spectral radius     */
	double margins_growth_per_s; /* ln(rho) / T, 1/s                      */
	double max_cmd_step;        /* largest |x0_cmd change| in one period  */
	double max_act_speed;       /* a second-order actuator: the largest
				      |velocity| of the rate check's model of
				      it (bounded by live.rate_limit), length/s;
				      NaN for an ideal one                  */
	bool calibrated;            /* live.calibrate: the warm-up measured K_om,
				      and the computer fired with it         */
	double kom_calibrated, kom_calibrated_ci; /* that K_om and its 95 %
				      half-width, force/length               */
	double kom_before;          /* the K_om the preset gave (live.kom, else
				      the strut's)                           */
	bool have_summary;
	fs_summary summary;         /* the run metrics of the firing           */
	bool T_measured;            /* the rig reported the thrust T on every
				      sample; false: T_ind_err_* are NaN, not
				      measured                               */
	uint64_t log_bytes;
	char rig_report[512];        /* the backend's counters (udp), or ""  */
} fs_live_result;

typedef struct fs_live fs_live;

/* The bounds of what a session runs (docs/live.md, "The perimeter"): the
 * loop's rate (a replay's period must fall within it too), the firing's
 * length and the warm-up's, so that every count of cycles fits a long and
 * every wait ends within one period of an abort. */
#define FS_LIVE_RATE_MIN 1.0      /* Hz                                */
#define FS_LIVE_RATE_MAX 1e6      /* Hz                                */
#define FS_LIVE_DURATION_MAX 1e5  /* s, the firing                     */
#define FS_LIVE_WARMUP_MAX 60.0   /* s                                 */

/* A session of cfg (validated by fs_preset_finish; copied, as are o and
 * its strings) as o says.  FS_ERR_INPUT for a bad rig spec or bad
 * options (a rate, duration or warm-up outside the bounds above, a log
 * that is the preset or the rig's file), FS_ERR_NOMEM. */
fs_status fs_live_create(const fs_config *cfg, const fs_live_opts *o,
			 fs_live **out /* OUT */, fs_error *err);

/* Starts the session's control thread, which opens the rig and starts the
 * log writer and the loop thread (the warm-up).  Returns at once:
 * FS_ERR_INPUT when started already, FS_ERR_IO when the thread cannot be
 * made.  A rig that cannot be opened ends the session (fs_live_wait
 * returns why). */
fs_status fs_live_start(fs_live *s, fs_error *err);

/* Asks for the arming checks, which run on the control thread once the
 * warm-up has ended (the loop keeps holding meanwhile).  A session that is
 * never armed holds at the end of its warm-up until it is aborted. */
void fs_live_arm(fs_live *s);

/* Asks to fire: once the arming checks pass (at once, if they have). */
void fs_live_fire(fs_live *s);

/* Aborts: a firing trips (FS_TRIP_ABORT, the command ramps to hold), a
 * session not yet firing is disarmed (r->refusal says so).  One atomic
 * store: async-signal-safe (a SIGINT handler may call it); the loop acts
 * on it within a cycle, the control thread within one log-writer drain
 * (FS_LOG_DRAIN_MS). */
void fs_live_abort(fs_live *s);

/* The same with the trip a firing records: FS_TRIP_ABORT (what
 * fs_live_abort records: Ctrl-C or SIGTERM) or FS_TRIP_ABORT_TUI (the
 * operator's abort from the TUI); async-signal-safe as well. */
void fs_live_abort_as(fs_live *s, fs_trip why);

/* The session's stage now (any thread, never waits). */
fs_monitor_stage fs_live_get_stage(const fs_live *s);

/* Waits for the session's end (fs_live_get_stage FS_MON_ENDED).  Returns
 * FS_OK when the session ran, whatever its outcome (done, tripped,
 * refused: see the result); FS_ERR_IO / FS_ERR_NOMEM when the rig, the
 * log or a thread could not be set up or a log write failed (the result
 * then still describes the run when it ran); FS_ERR_INPUT for options the
 * rig refuses.  A session never started returns FS_ERR_INPUT. */
fs_status fs_live_wait(fs_live *s, fs_error *err);

/* The result, complete once fs_live_wait has returned; owned by s. */
const fs_live_result *fs_live_get_result(const fs_live *s);

/* Aborts a session still running, waits for it and frees it; *s = NULL. */
void fs_live_free(fs_live **s);

/* One whole session (create, start, arm, fire, wait), for callers with
 * nothing to steer: *r is the result, the status that of fs_live_wait (or
 * of a create or start that failed, r then zeroed with trip_cycle -1). */
fs_status fs_live_run(const fs_config *cfg, const fs_live_opts *o,
		      fs_live_result *r /* OUT */, fs_error *err);

#endif
