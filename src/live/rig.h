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
 * The backends are one table, the registry (rig.c): a row names the
 * backend, the argument its spec takes, its flags (FS_RIG_* below) and its
 * spec parser and operations.  A front end or the session turns a spec
 * such as "udp:127.0.0.1:9750" into a row and an argument with
 * fs_rig_from_spec and reads the row's flags; nothing outside rig.c
 * compares a backend's name.  The rows today: "sim" (rig_sim.c, the
 * simulated stand with fault injection), "replay:FILE" (rig_replay.c, a
 * recorded firing from a flightstand log or a CSV of t, F, xdd_m) and
 * "udp:HOST:PORT" (rig_udp.c, a rig on the wire protocol of
 * docs/live-protocol.md).  docs/hacking.md, "Adding a rig backend", gives
 * the recipe: the backend's file, one row and its test.
 */
#ifndef FS_RIG_H
#define FS_RIG_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "model/config.h"
#include "base/status.h"

/* One sample of the sensors, as the rig reports it. */
typedef struct {
	uint64_t seq;    /* the rig's sequence number: +1 per new sample      */
	double t_rig_s;  /* the rig's own timestamp, s                        */
	double F;        /* strut force, force units                          */
	double xdd_m;    /* motor acceleration, length/s^2                    */
	double T_true;   /* the thrust, when the rig knows it (sim), else NaN */
	double x_m_true; /* the motor position, likewise                      */
	double x_a;      /* the actuator's measured position (LVDT), length,
			    the command's frame; NaN when the rig has none  */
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
	const char *path;       /* the spec's argument (fs_rig_spec.arg): the
				   recording of a replay, the address of udp */
	fs_rig_faults faults;   /* backends with FS_RIG_FAULTS only           */
	bool untimed;           /* the loop runs free or paced, not on the
				   clock: a lock-step backend may wait longer
				   for its rig's answer                      */
} fs_rig_params;

/* The version of fs_rig_ops below: a backend sets .version to it, and the
 * registry refuses a row whose operations carry another. */
#define FS_RIG_OPS_VERSION 2

/* A backend's operations, set with designated initialisers
 * (.version = FS_RIG_OPS_VERSION, .open = ..., ...); every member but the
 * two marked optional must be set. */
typedef struct {
	int version;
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
	/* Optional: after open, whether this rig runs in lock-step (for a
	   backend without FS_RIG_LOCKSTEP whose rig says so when asked). */
	bool (*is_lockstep)(void *self);
	/* Optional: the backend's own counters as one line, for the report. */
	void (*report)(void *self, char *buf, size_t n);
} fs_rig_ops;

/* A backend's flags, in its registry row. */
enum {
	/* the rig's time advances one period per read whatever the wall clock
	   does (sim, replay): the loop's latency does not enter the rig's
	   dynamics, and --free-run / --paced are open to it */
	FS_RIG_LOCKSTEP = 1u << 0,
	/* the rig fires the preset's own thrust curve (the sim, the udp
	   emulator), so the run summary takes the curve's peak */
	FS_RIG_RUNS_CURVE = 1u << 1,
	/* the argument takes ",KEY=VALUE" options (fs_rig_spec_option) */
	FS_RIG_OPTIONS = 1u << 2,
	/* the backend injects fs_rig_params.faults (--inject) */
	FS_RIG_FAULTS = 1u << 3,
};

/* One row of the registry. */
typedef struct {
	const char *name;   /* the spec's word before ':'                     */
	const char *arg;    /* the argument after "NAME:", for messages
			       ("FILE"); NULL when it takes none            */
	const char *what;   /* one line for help texts                       */
	unsigned flags;     /* FS_RIG_*                                      */
	/* Checks an argument (the text after "NAME:", "" when there is
	   none) without opening anything: FS_ERR_INPUT with what would be
	   right. */
	fs_status (*parse)(const char *arg, fs_error *err);
	const fs_rig_ops *ops;
} fs_rig_backend;

#define FS_RIG_SPEC_MAX 512

/* A spec resolved: the backend's row and its argument. */
typedef struct {
	const fs_rig_backend *backend;
	char arg[FS_RIG_SPEC_MAX]; /* the text after "NAME:", "" when none   */
} fs_rig_spec;

/* The registry's rows, *n of them, in the order help texts list them. */
const fs_rig_backend *fs_rig_backends(size_t *n /* OUT */);

/* The row of a backend's name ("sim"), or NULL. */
const fs_rig_backend *fs_rig_find(const char *name);

/* "NAME" or "NAME:ARG" into *out: the row of NAME and its argument,
 * checked by the row's parser.  FS_ERR_INPUT with a one-line message (an
 * unknown name lists the registry's specs); *out is then unchanged. */
fs_status fs_rig_from_spec(const char *text, fs_rig_spec *out /* OUT */,
			   fs_error *err);

/* Appends ",KEY=VALUE" to the argument of a backend with FS_RIG_OPTIONS
 * and checks the result with its parser; FS_ERR_INPUT (and *s unchanged)
 * when the backend takes no options, the text is too long or the parser
 * refuses it. */
fs_status fs_rig_spec_option(fs_rig_spec *s, const char *key, const char *value,
			     fs_error *err);

/* The spec as text, "NAME" or "NAME:ARG" (what fs_rig_from_spec reads). */
void fs_rig_spec_text(const fs_rig_spec *s, char *buf, size_t n);

/* The registry's specs for messages: "sim, replay:FILE or udp:HOST:PORT"
 * (static storage). */
const char *fs_rig_spec_list(void);

/* The built-in backends' operations (their rows are in rig.c). */
extern const fs_rig_ops fs_rig_sim_ops;
extern const fs_rig_ops fs_rig_replay_ops;
extern const fs_rig_ops fs_rig_udp_ops; /* rig_udp.c */

/* All faults off. */
void fs_rig_faults_none(fs_rig_faults *f /* OUT */);
/* Whether any fault is set (for a backend without FS_RIG_FAULTS, an
 * error). */
bool fs_rig_faults_any(const fs_rig_faults *f);

#endif
