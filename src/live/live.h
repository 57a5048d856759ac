/*
 * live.h - live mode (issue 13, DESIGN §6.3): Kroeger's stand computer
 * (Figure 8-1) in real time.  Every period a thread on absolute deadlines
 * reads the strut force F and the motor acceleration x_m'' from a rig
 * (rig.h), steps the computer side (discrete.h: vehicle analog,
 * stabilizer, reference) and writes the x0 command, behind the interlocks
 * of interlock.h; every cycle goes through a lock-free ring to the log
 * writer (livelog.h).
 *
 * A session: open the rig, warm up (command at hold; sensors, tare and
 * timing measured), arm (the checks below, on the calling thread), fire
 * for the duration, ramp to hold, close.  Arming is refused, with the
 * reason, unless the sensors are alive and in range, the tare offsets are
 * within live.tare_max_*, the warm-up had no overrun and its p99 wake
 * latency plus p99 compute time fit in the period, and the exact
 * sampled loop of the rig model, the rig's transport delay and the chosen
 * computer at the burn's masses is stable (sampledloop.h: `margins
 * --preset P --live`; a refusal names the cause and the remedy).
 *
 * A front end watches a session it runs on a thread of its own through
 * o->monitor (decimated samples and the session's stage, fed by the log
 * writer thread: the loop thread never waits on it) and steers it with
 * o->fire (an operator's "fire" after arming) and o->abort.
 */
#ifndef FS_LIVE_H
#define FS_LIVE_H

#include <stdbool.h>
#include <stdint.h>

#include "config.h"
#include "interlock.h"
#include "monitor.h"
#include "rig.h"
#include "rt.h"
#include "run.h"
#include "status.h"

typedef struct {
	const fs_rig_ops *rig;     /* the backend (fs_rig_find)                 */
	const char *rig_path;      /* replay: the recording                     */
	fs_rig_faults faults;      /* sim: faults to inject                     */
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
	volatile const int *abort; /* the operator's abort flag (may be NULL)   */
	volatile const int *fire;  /* NULL: fire as soon as armed; else, once
				      the arming checks pass, hold (loop
				      cycling, command at hold) until *fire
				      (fire) or *abort (disarm: refusal
				      "disarmed by the operator")            */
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
	bool have_summary;
	fs_summary summary;         /* the run metrics of the firing           */
	uint64_t log_bytes;
	char rig_report[512];        /* the backend's counters (udp), or ""  */
} fs_live_result;

/* Runs one session of cfg (validated by fs_preset_finish) as o says.
 * Returns FS_OK when the session ran, whatever its outcome (done,
 * tripped, refused: see r); FS_ERR_INPUT for bad options, FS_ERR_IO /
 * FS_ERR_NOMEM when the rig, the log or a thread could not be set up or a
 * log write failed (r then still describes the run when it ran). */
fs_status fs_live_run(const fs_config *cfg, const fs_live_opts *o,
		      fs_live_result *r /* OUT */, fs_error *err);

#endif
