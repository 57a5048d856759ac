/*
 * interlock.h - the live loop's states and interlocks (docs/live.md, docs/design.md
 * §6.3): idle -> armed -> firing -> done, or -> tripped -> safe.
 *
 * Pure logic on plain data, called once per cycle on the real-time thread
 * (no allocation, no system call): the inputs of a cycle are checked
 * (rig fault, stale sequence number, non-finite or out-of-range value,
 * force), then the command the computer side proposes (stroke, rate), then
 * the cycle's timing (overrun policy) and the operator's abort.  The first
 * trip is kept with its cycle; from then on the command moves from its
 * last value to the hold position at the rate limit, never in a step, and
 * the state becomes safe when it gets there.  A completed firing ramps to
 * hold the same way.
 */
#ifndef FS_INTERLOCK_H
#define FS_INTERLOCK_H

#include <stdbool.h>
#include <stdint.h>

#include "model/config.h"
#include "live/rig.h"

/* X-macro: enum, name (logs, JSON), description. */
#define FS_TRIP_LIST(X)                                                            \
	X(FS_TRIP_NONE, "none", "no trip")                                         \
	X(FS_TRIP_NONFINITE, "nonfinite", "a sensor value is not finite")          \
	X(FS_TRIP_RANGE, "sensor_range", "a sensor is at ADC full scale or beyond "\
	  "live.accel_limit")                                                      \
	X(FS_TRIP_STALE, "stale", "no new sequence number for live.stale_periods " \
	  "periods")                                                               \
	X(FS_TRIP_RIG_FAULT, "rig_fault", "the rig reports a fault")               \
	X(FS_TRIP_FORCE, "force", "|F| above live.load_cell_rating or "            \
	  "live.force_limit")                                                      \
	X(FS_TRIP_STROKE, "stroke", "x0 command outside +-live.stroke")            \
	X(FS_TRIP_RATE, "rate", "x0 command rate above live.rate_limit")           \
	X(FS_TRIP_OVERRUN, "overrun", "live.overrun_limit consecutive overruns")   \
	X(FS_TRIP_ABORT, "abort", "operator abort (Ctrl-C or SIGTERM)")           \
	X(FS_TRIP_ABORT_TUI, "abort_tui", "operator abort from the TUI (x, Esc, ! or q)")

typedef enum {
#define FS_TRIP_ENUM(e, name, text) e,
	FS_TRIP_LIST(FS_TRIP_ENUM)
#undef FS_TRIP_ENUM
	FS_TRIP_COUNT
} fs_trip;

#define FS_LIVE_STATE_LIST(X) \
	X(FS_LIVE_IDLE, "idle") X(FS_LIVE_ARMED, "armed") \
	X(FS_LIVE_FIRING, "firing") X(FS_LIVE_DONE, "done") \
	X(FS_LIVE_TRIPPED, "tripped") X(FS_LIVE_SAFE, "safe")

typedef enum {
#define FS_LIVE_STATE_ENUM(e, name) e,
	FS_LIVE_STATE_LIST(FS_LIVE_STATE_ENUM)
#undef FS_LIVE_STATE_ENUM
	FS_LIVE_STATE_COUNT
} fs_live_state;

const char *fs_trip_name(fs_trip t);
const char *fs_trip_text(fs_trip t);
/* The trip of a name, or -1. */
int fs_trip_parse(const char *name);
const char *fs_live_state_name(fs_live_state s);

typedef struct {
	/* limits, copied at init */
	double stroke, rate_limit, hold, force_max, accel_max;
	long stale_periods, overrun_limit;
	fs_overrun_policy overrun_policy;
	double step_max;   /* rate_limit * period: the most a command moves  */
	double ramp_step;  /* the trip ramp's step, just under step_max      */
	/* state */
	fs_live_state state;
	fs_trip trip;      /* the first trip                                 */
	long trip_cycle;   /* cycle of the first trip, -1                    */
	uint64_t last_seq;
	bool have_seq;
	long stale_run;    /* periods since the last new sequence number     */
	long overrun_run;  /* consecutive overruns                           */
	double cmd;        /* the last command written, length               */
} fs_ilock;

/* Limits from spec at loop period period_s; state idle, command at hold. */
void fs_ilock_init(fs_ilock *il, const fs_live_spec *spec, double period_s);

/* Checks one cycle's read (rr and, when rr is FS_RIG_NEW, *smp with the
 * tared force F and acceleration a).  Returns the trip it finds
 * (FS_TRIP_NONE if the sample is good; a repeated sequence number is not
 * a trip until stale_periods have passed, and the sample is then not
 * fresh: *fresh false).  Counts but does not act: fs_ilock_trip acts. */
fs_trip fs_ilock_check_input(fs_ilock *il, fs_rig_read rr,
			     const fs_rig_sample *smp, double F, double a,
			     bool *fresh /* OUT */);

/* Checks the computer's proposed displacement x0 (from hold), length. */
fs_trip fs_ilock_check_command(const fs_ilock *il, double x0);

/* Records one cycle's timing; returns FS_TRIP_OVERRUN when the policy
 * says trip. */
fs_trip fs_ilock_check_timing(fs_ilock *il, bool overrun);

/* Trips (armed or firing only; idle, done and the tripped states ignore
 * it, and only the first trip is kept).  Returns true if this call
 * tripped. */
bool fs_ilock_trip(fs_ilock *il, fs_trip why, long cycle);

/* The command to write this cycle: hold + x0 while firing with no trip,
 * otherwise the last command moved towards hold by at most ramp_step
 * (tripped becomes safe, and done stays done, once it is there).  Stores
 * and returns it. */
double fs_ilock_command(fs_ilock *il, double x0);

#endif
