/*
 * thrust.h - thrust curves T(t) and motor mass depletion M_m(t).
 *
 * Shapes of Kroeger's Figure 7-4 (step, pulse, trapezoid of rise/plateau/fall),
 * tables from CSV (time, thrust) and RASP .eng files, evaluated with linear or
 * monotone-cubic (GSL Steffen) interpolation.  Every curve knows its exact
 * impulse integral I(t) = ∫0^t T dt (closed form for shapes, gsl_spline
 * integral for tables) and its breakpoints (times where T or dT/dt jumps), so
 * that an integrator can stop on them instead of smearing them.
 *
 * Motor mass (Chapter VII, eq. 7.14):  M_m(t) = M_m0 − I(t) / (I_sp g), or an
 * explicit burn rate, or a propellant mass spread over the impulse.
 */
#ifndef FS_THRUST_H
#define FS_THRUST_H

#include <stddef.h>

#include "files/curvefile.h"
#include "files/format.h"
#include "base/status.h"
#include "base/units.h"

typedef enum {
	FS_THRUST_STEP,      /* T = peak for t >= start                      */
	FS_THRUST_PULSE,     /* T = peak for start <= t < start + duration   */
	FS_THRUST_TRAPEZOID, /* linear rise, plateau, linear fall            */
	FS_THRUST_TABLE      /* CSV or RASP .eng points                      */
} fs_thrust_shape;

typedef enum { FS_INTERP_LINEAR, FS_INTERP_STEFFEN } fs_interp;

/* A table file as parsed once (fs_thrust_spec_load): shared by every
 * configuration that copies the spec, immutable, alive until the process
 * ends; units are converted when a curve is built from it. */
typedef struct fs_thrust_table fs_thrust_table;

#define FS_THRUST_UNIT_MAX 16

/* The burn time is the span where T exceeds this fraction of its peak
 * (Kroeger and the motor industry use 5 %); fs_thrust_burn_time. */
#define FS_BURN_FRACTION 0.05

/* What a preset says about the thrust (units of the preset's model; a
 * table file is converted to them on load). */
typedef struct {
	fs_thrust_shape shape;
	double start_s;     /* ignition time                                   */
	double peak;        /* force: step, pulse, trapezoid plateau           */
	double rise_s;      /* trapezoid rise time (> 0)                       */
	double fall_s;      /* trapezoid fall time (> 0)                       */
	double impulse;     /* trapezoid total impulse, force*s (0 = unset)    */
	double burn_time_s; /* trapezoid rise+plateau+fall (0 = unset)         */
	double duration_s;  /* pulse length                                    */
	char file[FS_PATH_MAX]; /* table: .csv or .eng path (absolute or as given) */
	char motor[FS_NAME_MAX]; /* table, .eng: motor name ("" = first)       */
	fs_interp interp;   /* table interpolation                             */
	double scale;       /* table: multiply the file's thrust by this (1)   */
	double time_scale;  /* table: multiply the file's times by this (1)    */
	char units[FS_THRUST_UNIT_MAX]; /* table: the CSV's force unit (N, kN,
				   lbf) when its header says none; "" unknown  */
	fs_units system;    /* the model's unit system and gravity, which the  */
	double g;           /* table is converted to (fs_preset_finish copies  */
			    /* them from the model; default lbf-in-s, 386.09)  */
	const fs_thrust_table *table; /* table: the file's points as read at
				 load; NULL or another file: the newest read
				 of file (and motor), read once if none      */
} fs_thrust_spec;

typedef struct fs_thrust fs_thrust;

/* Fills spec with defaults: step of peak 0 at t = 0, linear, scale 1. */
void fs_thrust_spec_default(fs_thrust_spec *spec);

/* Reads spec's table file now (shape table; anything else: nothing to do)
 * into a new shared table and points spec->table at it: preset loading
 * calls it, so that a run, a sweep point or the live loop never opens a
 * file and an edit of the file after loading changes nothing until the
 * next load.  Thread-safe. */
fs_status fs_thrust_spec_load(fs_thrust_spec *spec, fs_error *err);

/* Builds a curve from spec.  Trapezoid: exactly one of impulse and
 * burn_time_s must be set, and the plateau they imply must be >= 0.
 * A table comes from spec->table (or the newest table read of its file;
 * the file is read only when there is none).
 * On failure *out is NULL and err says which field is wrong. */
fs_status fs_thrust_create(const fs_thrust_spec *spec, fs_thrust **out /* OUT */,
			   fs_error *err);

/* Builds a table curve from n >= 2 points with strictly increasing times and
 * finite, non-negative thrust.  Arrays are copied. */
fs_status fs_thrust_create_table(const double *t_s, const double *thrust,
				 size_t n, fs_interp interp,
				 fs_thrust **out /* OUT */, fs_error *err);

/* How to read a thrust file. */
typedef struct {
	const char *motor;  /* .eng: the motor's name ("" or NULL = the first) */
	fs_interp interp;
	fs_units system;    /* the model's units: the curve is converted to    */
	double g;           /* them; g in its length/s^2 (for .eng masses)      */
	const char *units;  /* a CSV's force unit when its header says none    */
			    /* ("" or NULL: unknown, allowed for lbf only)      */
} fs_thrust_file_opts;

/* Where a table curve came from. */
typedef struct {
	fs_format format;
	char file_force[FS_THRUST_UNIT_MAX]; /* the file's force unit ("":
					 unknown, taken as the model's)  */
	double newtons;     /* N per file force unit                          */
	double factor;      /* model force units per file unit (1/4.448 N->lbf) */
	fs_eng_info eng;    /* .eng header, in the file's units              */
	int n_motors;       /* motors the file holds (0: a format without
			       named motors); eng.name is the one read      */
	int motor_index;    /* which of them, from 0                         */
	double prop_mass, total_mass; /* .eng masses in the model's units    */
} fs_thrust_source;

/* Linear, lbf-in-s with standard gravity, first motor, units unknown. */
void fs_thrust_file_opts_default(fs_thrust_file_opts *o /* OUT */);

/* Reads a thrust file, CSV or RASP .eng by its extension (format.h; any
 * other is refused), with curvefile.h's parser, and converts it to o's
 * unit system: .eng thrust is in N, a CSV's force unit is the one its
 * header declares ("time_s,thrust_N", "thrust [lbf]"), else o->units,
 * else unknown (refused unless the model is lbf-in-s); a header's time
 * unit (s, ms) is converted to s.  o NULL = defaults.  Errors name
 * path:line:col and the problem (the first one; lint.h lists them all).
 * src (may be NULL) receives the file's units and .eng header. */
fs_status fs_thrust_load_file(const char *path, const fs_thrust_file_opts *o,
			      fs_thrust **out /* OUT */,
			      fs_thrust_source *src /* OUT */, fs_error *err);

/* The source of a table curve (valid while th lives), NULL for a shape. */
const fs_thrust_source *fs_thrust_source_of(const fs_thrust *th);

/* Thrust at time t (force units).  Right-continuous at jumps. */
double fs_thrust_eval(const fs_thrust *th, double t);

/* Exact impulse ∫0^t T dt (force*s). */
double fs_thrust_impulse(const fs_thrust *th, double t);

double fs_thrust_total_impulse(const fs_thrust *th); /* force*s (model) */
double fs_thrust_peak(const fs_thrust *th);          /* max T          */
double fs_thrust_burn_start(const fs_thrust *th);    /* s              */
/* End of the burn (s); +INFINITY for a step. */
double fs_thrust_burn_end(const fs_thrust *th);
/* The burn time (s): from the first to the last time T exceeds
 * FS_BURN_FRACTION of its peak, exact for every curve (the crossings are
 * solved on each linear or monotone Steffen piece); +INFINITY for a
 * step.  The one definition every front end shows. */
double fs_thrust_burn_time(const fs_thrust *th);

/* Times where T or dT/dt is discontinuous, ascending.  *bp points into th. */
size_t fs_thrust_breakpoints(const fs_thrust *th, const double **bp /* OUT */);

/* The knots of a table curve (for analyses that need its exact pieces, such
 * as tsti.c): returns n and points *t_s and *thrust (may be NULL) into th
 * (times and thrust after scaling, valid while th lives); *interp (may be
 * NULL) receives the interpolation.  Returns 0 for a shape (step, pulse,
 * trapezoid), which is linear between its breakpoints. */
size_t fs_thrust_knots(const fs_thrust *th, const double **t_s /* OUT */,
		       const double **thrust /* OUT */,
		       fs_interp *interp /* OUT */);

/* Returns a deep copy of th, or NULL when out of memory. */
fs_thrust *fs_thrust_clone(const fs_thrust *th);

void fs_thrust_free(fs_thrust **th);

/* --- motor mass depletion ----------------------------------------------- */

typedef enum {
	FS_DEPLETE_NONE,      /* constant mass                                  */
	FS_DEPLETE_ISP,       /* M = M0 − I(t) / (isp g)           (eq. 7.14)   */
	FS_DEPLETE_BURN_RATE, /* M = M0 − rate * (time burning)                 */
	FS_DEPLETE_PROPELLANT /* M = M0 − m_prop * I(t) / I_total  (RASP data)  */
} fs_deplete_kind;

typedef struct {
	fs_deplete_kind kind;
	double m0;        /* initial motor mass                                */
	double isp_s;     /* specific impulse, s                               */
	double g;         /* gravity in the preset's length units per s^2      */
	double burn_rate; /* mass per second while burning                     */
	double m_prop;    /* propellant mass                                   */
} fs_deplete;

/* Motor mass at t for curve th. */
double fs_motor_mass(const fs_deplete *d, const fs_thrust *th, double t);

/* Checks that the mass stays positive over the whole burn; returns
 * FS_ERR_INPUT with a message naming the final mass otherwise. */
fs_status fs_motor_mass_check(const fs_deplete *d, const fs_thrust *th,
			      fs_error *err);

#endif
