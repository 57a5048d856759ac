/*
 * monitor.h - watching a live session from a front end (docs/live-protocol.md, the
 * TUI's Live screen) without touching the real-time thread.
 *
 * The loop thread already hands every cycle to the log writer through the
 * log ring (live.c, livelog.c).  The monitor hangs off the writer's side:
 * the writer thread feeds it every record it takes (fs_monitor_feed), and
 * the monitor keeps running counts and pushes one decimated sample at
 * about rate_hz (and at once on a change of state) into a second SPSC
 * ring of its own, which the front end pops.  A full monitor ring drops
 * the sample and counts it; nothing ever waits, and nothing is allocated
 * after fs_monitor_create.  The loop thread does exactly what it does
 * without a monitor.
 *
 * Besides the samples, the session publishes its stage (opening, warm-up,
 * arming checks, ready to fire, firing, closing) and, once, the real-time
 * thread's note (why SCHED_FIFO was refused), both through atomics, for
 * the front end to read at any time.
 *
 * Threads: one producer at a time (the writer thread while it runs, then
 * the session's thread for the final sample, after joining the writer),
 * one consumer (the front end).
 */
#ifndef FS_MONITOR_H
#define FS_MONITOR_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "live/livelog.h"
#include "base/status.h"

/* The wake-latency histogram's bin edges, us: bin k holds latencies in
 * [edge[k-1], edge[k]) (bin 0 from 0, the last one up from its edge). */
#define FS_MONITOR_LAT_EDGES_US {1, 2, 5, 10, 20, 50, 100, 500}
#define FS_MONITOR_LAT_BINS 9

#define FS_MONITOR_HZ 20.0 /* the front end's rate (about)              */

/* X-macro: the session's stage, name shown to the operator. */
#define FS_MONITOR_STAGE_LIST(X) \
	X(FS_MON_IDLE, "idle") \
	X(FS_MON_OPENING, "opening the rig") \
	X(FS_MON_WARMUP, "warm-up") \
	X(FS_MON_CHECKS, "arming checks") \
	X(FS_MON_READY, "armed: waiting to fire") \
	X(FS_MON_FIRING, "firing") \
	X(FS_MON_CLOSING, "closing") \
	X(FS_MON_ENDED, "ended")

typedef enum {
#define FS_MON_STAGE_ENUM(e, name) e,
	FS_MONITOR_STAGE_LIST(FS_MON_STAGE_ENUM)
#undef FS_MON_STAGE_ENUM
	FS_MON_STAGE_COUNT
} fs_monitor_stage;

const char *fs_monitor_stage_name(fs_monitor_stage s);

/* One decimated sample: the newest record's values and the running
 * counts of the session up to it. */
typedef struct {
	uint64_t cycle;         /* loop cycle of the newest record           */
	double t_s;             /* its firing time (NaN before ignition)     */
	double x0_cmd;          /* the command written, length               */
	double F;               /* strut force, tared once armed, force      */
	double T_ind;           /* indicated thrust (NaN when not stepped)   */
	/* the range of each over the records since the last sample (what a
	   20 Hz sample alone would alias away): NaN when none was finite */
	double x0_lo, x0_hi, F_lo, F_hi, T_lo, T_hi;
	uint8_t state, trip;    /* fs_live_state, fs_trip                    */
	uint16_t flags;         /* FS_REC_F_* of the records since the last
				   sample, or'ed                             */
	uint32_t latency_ns;    /* the newest record's wake latency          */
	uint32_t latency_max_ns;/* the largest since the session started    */
	uint64_t records;       /* cycle records seen                        */
	uint64_t lost;          /* cycles missing from the log ring (full)   */
	uint64_t late;          /* cycles without a new rig sample (held)    */
	uint64_t overruns;      /* cycles that overran their period          */
	uint64_t dropped;       /* monitor samples dropped (its ring full)   */
	double F_abs_max;       /* largest |F| (tared) of the firing's steps */
	double cmd_dev_max;     /* largest |x0_cmd - hold|                    */
	double cmd_step_max;    /* largest |x0_cmd change| in one cycle       */
	uint64_t lat_bin[FS_MONITOR_LAT_BINS]; /* wake latency counts         */
} fs_monitor_sample;

typedef struct fs_monitor fs_monitor;

/* A monitor whose ring holds at least capacity samples (rounded up to a
 * power of two), pushing about rate_hz samples per second of loop time.
 * All memory is allocated (and touched) here. */
fs_status fs_monitor_create(double rate_hz, size_t capacity,
			    fs_monitor **out /* OUT */, fs_error *err);
void fs_monitor_free(fs_monitor **m);

/* Producer, before the session's threads start: the loop's period (s)
 * and the hold position; clears the running counts. */
void fs_monitor_begin(fs_monitor *m, double period_s, double hold);

/* Producer: one record as the writer takes it from the log ring.  Pushes
 * a sample when rate_hz's interval of loop time has passed since the last
 * one, when the state or trip changed, or on an arm record. */
void fs_monitor_feed(fs_monitor *m, const fs_live_rec *rec);

/* Producer: pushes the newest record's sample now (the end of a session). */
void fs_monitor_flush(fs_monitor *m);

/* Consumer: the oldest sample; false when none is waiting. */
bool fs_monitor_pop(fs_monitor *m, fs_monitor_sample *out /* OUT */);

/* Samples dropped so far because the consumer was behind. */
uint64_t fs_monitor_dropped(const fs_monitor *m);

/* The session's stage (any thread).  fs_monitor_set_note publishes the
 * real-time thread's note once, before the stage that follows it. */
void fs_monitor_set_stage(fs_monitor *m, fs_monitor_stage s);
fs_monitor_stage fs_monitor_get_stage(const fs_monitor *m);
void fs_monitor_set_note(fs_monitor *m, bool fifo, const char *note);
/* The note ("" until published) and whether SCHED_FIFO was granted;
 * false until it was published. */
bool fs_monitor_get_note(const fs_monitor *m, bool *fifo /* OUT */,
			 char *buf, size_t n);

#endif
