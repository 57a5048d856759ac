/*
 * rig.h - the interface between the live loop and a test rig, as a table of
 * operations in the manner of ncdu's output backends (struct dir_output):
 * open, start, read one sample of the sensors (with the rig's own timestamp
 * and sequence number), write one command, stop, close.  A read says
 * whether a new sample came, none came, the rig reports a fault, or the
 * rig has no more data (a replay at its end).
 *
 * read and write are called on the real-time thread: an implementation
 * must not allocate, lock, print or block there (the sim rig computes; a
 * hardware rig would read a DMA buffer or a non-blocking socket).  open and
 * close run on the calling thread and may allocate.
 *
 * Backends: "sim" (rig_sim.c, a simulated stand with fault injection) and
 * "replay" (rig_replay.c, a recorded firing from a flightstand log or a
 * CSV of t, F, xdd_m).
 */
#ifndef FS_RIG_H
#define FS_RIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "config.h"
#include "status.h"

/* One sample of the sensors, as the rig reports it. */
typedef struct {
	uint64_t seq;    /* the rig's sequence number: +1 per new sample      */
	double t_rig_s;  /* the rig's own timestamp, s                        */
	double F;        /* strut force, force units                          */
	double xdd_m;    /* motor acceleration, length/s^2                    */
	double T_true;   /* the thrust, when the rig knows it (sim), else NaN */
	double x_m_true; /* the motor position, likewise                      */
	uint32_t flags;  /* FS_RIG_F_* below                                  */
} fs_rig_sample;

enum {
	FS_RIG_F_F_CLIPPED = 1u << 0, /* the force ADC is at full scale      */
	FS_RIG_F_A_CLIPPED = 1u << 1  /* the accel ADC is at full scale      */
};

typedef enum {
	FS_RIG_NEW,   /* *out holds a sample (check seq: a stuck rig repeats) */
	FS_RIG_NONE,  /* no new sample this period                          */
	FS_RIG_FAULT, /* the rig reports a fault (fault_text says which)    */
	FS_RIG_END    /* no more data (a replay at its end)                 */
} fs_rig_read;

/* Faults a simulated rig injects, by firing sample (0 = the sample at
 * ignition; -1 = never):
 * the hooks the interlock tests use (SQLite's SQLITE_TEST I/O error
 * counters in the same spirit). */
typedef struct {
	long nan_at;        /* F reads NaN from this sample on               */
	long stuck_at;      /* the sequence number stops advancing           */
	long fault_at;      /* the rig reports a fault                       */
	long stall_at;      /* reads from here on busy-wait stall_us          */
	long stall_count;   /* ... for this many samples                    */
	double stall_us;
	long force_at;      /* from here on the force reads force_add more    */
	double force_add;
} fs_rig_faults;

/* What a backend is opened with. */
typedef struct {
	const fs_config *cfg;   /* the preset (the sim models it)            */
	double period_s;        /* the loop period                            */
	const char *path;       /* replay: the recording                      */
	fs_rig_faults faults;   /* sim only                                   */
} fs_rig_params;

typedef struct {
	const char *name;
	/* Allocates the backend's state into *self; err says why not. */
	fs_status (*open)(void **self, const fs_rig_params *p, fs_error *err);
	/* Starts sampling: the next read returns the sample at rig time 0. */
	fs_status (*start)(void *self, fs_error *err);
	/* One sample; real-time safe. */
	fs_rig_read (*read)(void *self, fs_rig_sample *out /* OUT */);
	/* One actuator command x0 (length); real-time safe.  false = the rig
	   refused it (it then reports a fault on the next read). */
	bool (*write)(void *self, double x0_cmd);
	fs_status (*stop)(void *self, fs_error *err);
	void (*close)(void *self);
	/* The rig's own words for its last fault (static storage). */
	const char *(*fault_text)(void *self);
	/* The loop period the recording was made at, 0 if it has none. */
	double (*native_period)(void *self);
	/* Transport delay of the command, in samples (for the margins). */
	long (*delay_samples)(void *self);
	/* Fires the motor (or starts the recorded firing): the next sample is
	   the firing's time 0.  Real-time safe. */
	void (*ignite)(void *self);
	/* A recording's own tare offsets (a replayed log): true and *F0, *a0;
	   false when the loop is to tare from its warm-up. */
	bool (*recorded_tare)(void *self, double *F0 /* OUT */, double *a0 /* OUT */);
	/* true when the rig's time advances one period per read whatever the
	   wall clock does (sim, replay): the loop's latency then does not
	   enter the rig's dynamics. */
	bool lockstep;
	/* Optional (NULL in sim and replay; issue 14's udp backend): */
	/* after open, whether this rig runs in lock-step (overrides
	   lockstep, for a rig that says so only when asked) */
	bool (*is_lockstep)(void *self);
	/* the backend's own counters as one line of text, for the report */
	void (*report)(void *self, char *buf, size_t n);
} fs_rig_ops;

extern const fs_rig_ops fs_rig_sim_ops;
extern const fs_rig_ops fs_rig_replay_ops;
extern const fs_rig_ops fs_rig_udp_ops; /* rig_udp.c */

/* The backend of a name ("sim", "replay", "udp"), or NULL. */
const fs_rig_ops *fs_rig_find(const char *name);

/* All faults off. */
void fs_rig_faults_none(fs_rig_faults *f /* OUT */);

#endif
