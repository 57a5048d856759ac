/*
 * thrust.c - thrust curves T(t), their exact impulse I(t), and motor mass
 * depletion M_m(t) (contract in thrust.h).
 *
 * Implements:
 *  - the thrust shapes of Kroeger (1964) Chapter VII, Figure 7-4: step, pulse
 *    and trapezoid (linear rise, plateau, linear fall), each with a closed-form
 *    impulse integral and its breakpoints;
 *  - tables of (time, thrust) points, linear (own exact code, cumulative
 *    trapezoid impulse at the knots) or monotone cubic (GSL Steffen, cumulative
 *    gsl_interp_eval_integ at the knots), zero outside the first/last knot;
 *    every evaluation is a binary search, without allocation;
 *  - readers for CSV "time,thrust" files and RASP .eng motor files (';'
 *    comments, 7-field header "name diameter_mm length_mm delays prop_mass_kg
 *    total_mass_kg manufacturer", "time thrust" points with an implicit (0, 0)
 *    start and a zero-thrust last point, several motors per file);
 *  - motor mass depletion: eq. 7.14 M_m = M_m0 - I(t) / (I_sp g), an explicit
 *    burn rate, or a propellant mass spread over the impulse.
 *
 * The library never prints and never exits; errors are one line in fs_error.
 */
#include "model/thrust.h"

#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/types.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_interp.h>

#include "files/curvefile.h"

struct fs_thrust {
	fs_thrust_shape shape;
	double start;   /* ignition (shapes) or first knot (tables)           */
	double end;     /* end of the burn, +INFINITY for a step              */
	double peak;    /* maximum thrust                                     */
	double rise, plateau, fall; /* trapezoid                              */
	double total;   /* total impulse                                      */
	fs_interp interp;
	size_t n;       /* table: knots                                       */
	double *t, *f;  /* table: times and thrust (one block with cum)       */
	double *cum;    /* table: impulse from t[0] to t[i]                   */
	gsl_interp *gi; /* table, Steffen only                                */
	double bp[4];
	size_t nbp;
	const double *bpp; /* bp, or t for a linear table                     */
	fs_thrust_source src; /* table: the file and its units                */
};

/* ------------------------------------------------------------------------ */
/* Construction of shapes                                                   */

static fs_thrust *thrust_new(fs_thrust_shape shape)
{
	fs_thrust *th = calloc(1, sizeof *th);
	if (th) {
		th->shape = shape;
		th->bpp = th->bp;
	}
	return th;
}

static void bp_add(fs_thrust *th, double x)
{
	if (th->nbp == 0 || x > th->bp[th->nbp - 1])
		th->bp[th->nbp++] = x;
}

static fs_status need_pos(double v, const char *field, const char *unit,
			  fs_error *err)
{
	if (isfinite(v) && v > 0)
		return FS_OK;
	char key[32];
	snprintf(key, sizeof key, "thrust.%s", field);
	return fs_error_at(err, FS_ERR_INPUT, key, 0, 0, "thrust.%s: must be > 0%s (got %g)",
			    field, unit, v);
}

static fs_status make_step(const fs_thrust_spec *s, fs_thrust **out,
			   fs_error *err)
{
	fs_status st = need_pos(s->peak, "peak", "", err);
	if (st)
		return st;
	fs_thrust *th = thrust_new(FS_THRUST_STEP);
	if (!th)
		return fs_error_at(err, FS_ERR_NOMEM, "thrust", 0, 0, "thrust: out of memory");
	th->start = s->start_s;
	th->end = INFINITY;
	th->peak = s->peak;
	th->total = INFINITY;
	bp_add(th, th->start);
	*out = th;
	return FS_OK;
}

static fs_status make_pulse(const fs_thrust_spec *s, fs_thrust **out,
			    fs_error *err)
{
	fs_status st = need_pos(s->peak, "peak", "", err);
	if (!st)
		st = need_pos(s->duration_s, "duration", " s", err);
	if (st)
		return st;
	fs_thrust *th = thrust_new(FS_THRUST_PULSE);
	if (!th)
		return fs_error_at(err, FS_ERR_NOMEM, "thrust", 0, 0, "thrust: out of memory");
	th->start = s->start_s;
	th->end = s->start_s + s->duration_s;
	th->peak = s->peak;
	th->total = s->peak * (th->end - th->start);
	bp_add(th, th->start);
	bp_add(th, th->end);
	*out = th;
	return FS_OK;
}

static fs_status plateau_from_impulse(const fs_thrust_spec *s, double *p,
				      fs_error *err)
{
	fs_status st = need_pos(s->impulse, "impulse", " force*s", err);
	if (st)
		return st;
	double edges = 0.5 * s->peak * (s->rise_s + s->fall_s);
	*p = s->impulse / s->peak - 0.5 * (s->rise_s + s->fall_s);
	if (*p < 0 && *p > -1e-12 * (s->rise_s + s->fall_s))
		*p = 0;
	if (*p >= 0)
		return FS_OK;
	return fs_error_at(err, FS_ERR_INPUT, "thrust.impulse", 0, 0,
			    "thrust.impulse: %g is less than the %g of rise and fall alone "
			    "(plateau would be %g s); need impulse >= peak*(rise+fall)/2",
			    s->impulse, edges, *p);
}

static fs_status plateau_from_burn_time(const fs_thrust_spec *s, double *p,
					fs_error *err)
{
	fs_status st = need_pos(s->burn_time_s, "burn_time", " s", err);
	if (st)
		return st;
	*p = s->burn_time_s - s->rise_s - s->fall_s;
	if (*p < 0 && *p > -1e-12 * s->burn_time_s)
		*p = 0;
	if (*p >= 0)
		return FS_OK;
	return fs_error_at(err, FS_ERR_INPUT, "thrust.burn_time", 0, 0,
			    "thrust.burn_time: %g s is shorter than rise + fall = %g s "
			    "(plateau would be %g s)",
			    s->burn_time_s, s->rise_s + s->fall_s, *p);
}

static fs_status trapezoid_plateau(const fs_thrust_spec *s, double *p,
				   fs_error *err)
{
	int has_i = s->impulse != 0, has_b = s->burn_time_s != 0;
	if (has_i == has_b)
		return fs_error_at(err, FS_ERR_INPUT, "thrust", 0, 0,
				    "thrust: trapezoid needs exactly one of impulse and "
				    "burn_time (got %s)", has_i ? "both" : "neither");
	return has_i ? plateau_from_impulse(s, p, err)
		     : plateau_from_burn_time(s, p, err);
}

static fs_status make_trapezoid(const fs_thrust_spec *s, fs_thrust **out,
				fs_error *err)
{
	double p = 0;
	fs_status st = need_pos(s->peak, "peak", "", err);
	if (!st)
		st = need_pos(s->rise_s, "rise", " s", err);
	if (!st)
		st = need_pos(s->fall_s, "fall", " s", err);
	if (!st)
		st = trapezoid_plateau(s, &p, err);
	if (st)
		return st;
	fs_thrust *th = thrust_new(FS_THRUST_TRAPEZOID);
	if (!th)
		return fs_error_at(err, FS_ERR_NOMEM, "thrust", 0, 0, "thrust: out of memory");
	th->start = s->start_s;
	th->peak = s->peak;
	th->rise = s->rise_s;
	th->plateau = p;
	th->fall = s->fall_s;
	th->end = th->start + th->rise + p + th->fall;
	th->total = th->peak * (0.5 * th->rise + p + 0.5 * th->fall);
	bp_add(th, th->start);
	bp_add(th, th->start + th->rise);
	bp_add(th, th->start + th->rise + p);
	bp_add(th, th->end);
	*out = th;
	return FS_OK;
}

/* ------------------------------------------------------------------------ */
/* Construction of tables                                                   */

static fs_status check_interp(fs_interp interp, size_t n, const char *where,
			      fs_error *err)
{
	if (interp != FS_INTERP_LINEAR && interp != FS_INTERP_STEFFEN)
		return fs_error_at(err, FS_ERR_INPUT, "thrust.interp", 0, 0,
				    "thrust.interp: unknown interpolation %d (expected "
				    "linear or steffen)", (int)interp);
	if (n < 2)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: a thrust table needs at least 2 points (got %zu)",
				    where, n);
	if (interp == FS_INTERP_STEFFEN && n < 3)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: steffen interpolation needs at least 3 points "
				    "(got %zu); use linear", where, n);
	return FS_OK;
}

static fs_status check_knot(const double *t, const double *f, size_t i,
			    const char *where, fs_error *err)
{
	if (!isfinite(t[i]))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: t[%zu] = %g is not a finite time", where, i, t[i]);
	if (i == 0 && t[0] < 0)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: t[0] = %g s must be >= 0 (impulse counts from t = 0)",
				    where, t[0]);
	if (i > 0 && t[i] == t[i - 1])
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: duplicate time t[%zu] = %g s (times must strictly "
				    "increase)", where, i, t[i]);
	if (i > 0 && t[i] < t[i - 1])
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: t[%zu] = %g s is before t[%zu] = %g s (times must "
				    "strictly increase)", where, i, t[i], i - 1, t[i - 1]);
	if (!(isfinite(f[i]) && f[i] >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s: thrust[%zu] = %g must be finite and >= 0", where, i,
				    f[i]);
	return FS_OK;
}

static fs_status check_table(const double *t, const double *f, size_t n,
			     fs_interp interp, const char *where, fs_error *err)
{
	if (n > 0 && (!t || !f))
		return fs_error_set(err, FS_ERR_INPUT, "%s: no time or thrust array",
				    where);
	fs_status st = check_interp(interp, n, where, err);
	for (size_t i = 0; !st && i < n; i++)
		st = check_knot(t, f, i, where, err);
	/* every figure of the curve (impulse, burn time, averages) must stay
	   a finite double: 1.8e308 s of thrust is not a curve (docs/robustness.md) */
	double impulse = 0;
	for (size_t i = 1; !st && i < n; i++) {
		impulse += 0.5 * (t[i] - t[i - 1]) * (f[i] + f[i - 1]);
		if (!isfinite(t[i] - t[i - 1]) || !isfinite(impulse))
			st = fs_error_set(err, FS_ERR_INPUT, "%s: point %zu (t = %g s, "
					  "thrust %g): the curve's span or impulse "
					  "overflows double precision; expected times "
					  "in seconds and thrusts in force units of a "
					  "real motor", where, i + 1, t[i], f[i]);
	}
	return st;
}

static double seg_linear(const fs_thrust *th, size_t i, double x)
{
	double w = (x - th->t[i]) / (th->t[i + 1] - th->t[i]);
	return th->f[i] + w * (th->f[i + 1] - th->f[i]);
}

/* Impulse from t[i] to x, t[i] <= x <= t[i+1]. */
static double seg_integral(const fs_thrust *th, size_t i, double x)
{
	if (th->gi)
		return gsl_interp_eval_integ(th->gi, th->t, th->f, th->t[i], x,
					     NULL);
	double fx = x >= th->t[i + 1] ? th->f[i + 1] : seg_linear(th, i, x);
	return 0.5 * (x - th->t[i]) * (th->f[i] + fx);
}

static fs_status table_alloc(fs_thrust *th, size_t n)
{
	th->t = malloc(3 * n * sizeof *th->t);
	if (!th->t)
		return FS_ERR_NOMEM;
	th->f = th->t + n;
	th->cum = th->f + n;
	th->n = n;
	return FS_OK;
}

/* Computes interpolant, cumulative impulse, peak, span and breakpoints from
 * th->t, th->f (validated). */
static fs_status table_init(fs_thrust *th)
{
	fs_gsl_errors_off();
	size_t n = th->n;
	if (th->interp == FS_INTERP_STEFFEN) {
		th->gi = gsl_interp_alloc(gsl_interp_steffen, n);
		if (!th->gi)
			return FS_ERR_NOMEM;
		if (gsl_interp_init(th->gi, th->t, th->f, n) != GSL_SUCCESS)
			return FS_ERR_INPUT;
	}
	th->cum[0] = 0;
	th->peak = th->f[0];
	for (size_t i = 0; i + 1 < n; i++) {
		th->cum[i + 1] = th->cum[i] + seg_integral(th, i, th->t[i + 1]);
		th->peak = fmax(th->peak, th->f[i + 1]);
	}
	th->start = th->t[0];
	th->end = th->t[n - 1];
	th->total = th->cum[n - 1];
	th->nbp = 0;
	th->bpp = th->bp;
	if (th->interp == FS_INTERP_LINEAR) {
		th->bpp = th->t;
		th->nbp = n;
	} else {
		bp_add(th, th->t[0]);
		bp_add(th, th->t[n - 1]);
	}
	return FS_OK;
}

static fs_status build_table(const double *t, const double *f, size_t n,
			     fs_interp interp, const char *where,
			     fs_thrust **out, fs_error *err)
{
	fs_status st = check_table(t, f, n, interp, where, err);
	if (st)
		return st;
	fs_thrust *th = thrust_new(FS_THRUST_TABLE);
	if (!th || table_alloc(th, n)) {
		fs_thrust_free(&th);
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", where);
	}
	th->interp = interp;
	memcpy(th->t, t, n * sizeof *t);
	memcpy(th->f, f, n * sizeof *f);
	st = table_init(th);
	if (st) {
		fs_thrust_free(&th);
		return fs_error_set(err, st, "%s: cannot build the %s interpolant",
				    where, "steffen");
	}
	*out = th;
	return FS_OK;
}

fs_status fs_thrust_create_table(const double *t_s, const double *thrust,
				 size_t n, fs_interp interp, fs_thrust **out,
				 fs_error *err)
{
	if (!out)
		return fs_error_at(err, FS_ERR_INPUT, "thrust", 0, 0, "thrust: no output pointer");
	*out = NULL;
	return build_table(t_s, thrust, n, interp, "thrust table", out, err);
}

/* ------------------------------------------------------------------------ */
/* Files: one parser (curvefile.c), converted to the model's units          */

void fs_thrust_file_opts_default(fs_thrust_file_opts *o)
{
	if (!o)
		return;
	memset(o, 0, sizeof *o);
	o->interp = FS_INTERP_LINEAR;
	o->system = FS_UNITS_LBF_IN_S;
	o->g = FS_G_IN_PER_S2;
}

static fs_status finding_error(const char *path, const fs_curve_finding *f,
			       fs_error *err)
{
	/* a finding about a whole line (a header, a motor) points at its
	   start: every file error names line:col (docs/robustness.md) */
	long line = f->line > 0 ? f->line : 1;
	int col = f->col > 0 ? f->col : 1;
	return fs_error_at(err, FS_ERR_INPUT, NULL, (int)line, col, "%s:%ld:%d: %s",
			   path, line, col, f->msg);
}

/* The motor named want ("" or NULL = the first) of a parsed .eng file. */
static fs_status pick_motor(const fs_curvefile *cf, const char *path,
			    const char *want, const fs_curve_motor **out,
			    fs_error *err)
{
	char names[320] = "";
	for (int i = 0; i < cf->n_motors; i++) {
		const fs_curve_motor *m = &cf->motor[i];
		if (!want || !want[0] || !strcmp(want, m->info.name)) {
			*out = m;
			return FS_OK;
		}
		size_t len = strlen(names);
		if (len + strlen(m->info.name) + 8 < sizeof names)
			snprintf(names + len, sizeof names - len, "%s%s",
				 len ? ", " : "", m->info.name);
		else if (!strstr(names, "..."))
			snprintf(names + len, sizeof names - len, ", ...");
	}
	return fs_error_at(err, FS_ERR_INPUT, NULL, (int)cf->lines, 0,
			    "%s:%ld: no motor named %s (thrust.motor, --motor) up "
			    "to the end of the file (available: %s)", path, cf->lines,
			    want, names);
}

/* The size of the file's force unit in newtons, from the header, the
 * option, or the format; 0 when nothing says (then the model's unit is
 * assumed, which only an lbf model allows). */
static fs_status file_force(const fs_curvefile *cf, const char *path,
			    const fs_thrust_file_opts *o, fs_thrust_source *src,
			    fs_error *err)
{
	const char *opt = o->units && o->units[0] ? o->units : NULL;
	const fs_format_info *fi = fs_format_get(cf->format);
	const char *decl = fi && fi->force_unit ? fi->force_unit
			   : cf->thrust_unit[0] ? cf->thrust_unit : opt;
	double n_opt = 0;
	char list[64];
	fs_units_force_list(list, sizeof list);
	if (opt && !fs_units_force_parse(opt, &n_opt))
		return fs_error_at(err, FS_ERR_INPUT, "thrust.units", 0, 0, "thrust.units: unknown force "
				    "unit '%s' (expected %s)", opt, list);
	if (opt && decl != opt) {
		double n_decl = 0;
		fs_units_force_parse(decl, &n_decl);
		if (n_decl != n_opt)
			return fs_error_at(err, FS_ERR_INPUT, "thrust.units", 0, 0, "thrust.units: '%s' "
					    "contradicts %s, whose thrust is in %s",
					    opt, path, decl);
	}
	if (!decl) {
		if (o->system != FS_UNITS_LBF_IN_S)
			return fs_error_at(err, FS_ERR_INPUT, NULL, 1, 0, "%s:1: the table does "
					    "not say its units and the model's are "
					    "%s: add a header such as time_s,thrust_N "
					    "or set thrust.units (%s)", path,
					    fs_units_system_name(o->system), list);
		src->file_force[0] = '\0';
		src->newtons = fs_units_newtons_per_force(o->system);
		return FS_OK;
	}
	snprintf(src->file_force, sizeof src->file_force, "%s", decl);
	fs_units_force_parse(decl, &src->newtons);
	return FS_OK;
}

static fs_status load_parsed(const fs_curvefile *cf, const char *path,
			     const fs_thrust_file_opts *o, double t_scale,
			     double f_scale, double t0, fs_thrust **out,
			     fs_thrust_source *src, fs_error *err)
{
	const fs_curve_finding *bad = fs_curvefile_first_error(cf);
	if (bad)
		return finding_error(path, bad, err);
	const fs_curve_motor *m = cf->motor;
	fs_status st = FS_OK;
	const fs_format_info *fi = fs_format_get(cf->format);
	bool motors = fi && fi->named_motors;
	if (motors)
		st = pick_motor(cf, path, o->motor, &m, err);
	memset(src, 0, sizeof *src);
	src->format = cf->format;
	if (!st)
		st = file_force(cf, path, o, src, err);
	if (st)
		return st;
	double ts = 1;
	if (cf->time_unit[0])
		fs_units_time_parse(cf->time_unit, &ts);
	src->factor = src->newtons / fs_units_newtons_per_force(o->system);
	if (motors) {
		src->n_motors = cf->n_motors;
		src->motor_index = (int)(m - cf->motor);
		src->eng = m->info;
		src->prop_mass = fs_units_mass_from_kg(o->system, m->info.prop_mass_kg, o->g);
		src->total_mass = fs_units_mass_from_kg(o->system, m->info.total_mass_kg, o->g);
	}
	double *t = malloc(2 * (m->n ? m->n : 1) * sizeof *t);
	if (!t)
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	double *f = t + m->n;
	for (size_t i = 0; i < m->n; i++) {
		t[i] = m->t[i] * ts * t_scale + t0;
		f[i] = m->f[i] * src->factor * f_scale;
	}
	char where[FS_PATH_MAX + 32];
	snprintf(where, sizeof where, "%s:%ld:1", path,
		 m->last_line > 0 ? m->last_line : 1);
	st = build_table(t, f, m->n, o->interp, where, out, err);
	free(t);
	if (!st)
		(*out)->src = *src;
	return st;
}

static fs_status load_file(const char *path, const fs_thrust_file_opts *o,
			   double t_scale, double f_scale, double t0,
			   fs_thrust **out, fs_thrust_source *src, fs_error *err)
{
	fs_format fmt;
	fs_thrust_source tmp;
	fs_status st = fs_format_require(path, 0, "thrust file", &fmt, err);
	if (st)
		return st;
	fs_curvefile *cf = malloc(sizeof *cf);
	if (!cf)
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	st = fs_curvefile_read(path, fmt, cf, err);
	if (!st)
		st = load_parsed(cf, path, o, t_scale, f_scale, t0, out,
				 src ? src : &tmp, err);
	fs_curvefile_clear(cf);
	free(cf);
	return st;
}

fs_status fs_thrust_load_file(const char *path, const fs_thrust_file_opts *o,
			      fs_thrust **out, fs_thrust_source *src,
			      fs_error *err)
{
	if (!out)
		return fs_error_at(err, FS_ERR_INPUT, "thrust", 0, 0, "thrust: no output pointer");
	*out = NULL;
	fs_thrust_file_opts def;
	fs_thrust_file_opts_default(&def);
	return load_file(path, o ? o : &def, 1, 1, 0, out, src, err);
}

const fs_thrust_source *fs_thrust_source_of(const fs_thrust *th)
{
	return th && th->shape == FS_THRUST_TABLE ? &th->src : NULL;
}

/* ------------------------------------------------------------------------ */
/* Spec                                                                     */

void fs_thrust_spec_default(fs_thrust_spec *spec)
{
	if (!spec)
		return;
	memset(spec, 0, sizeof *spec);
	spec->shape = FS_THRUST_STEP;
	spec->interp = FS_INTERP_LINEAR;
	spec->scale = 1;
	spec->time_scale = 1;
	spec->system = FS_UNITS_LBF_IN_S;
	spec->g = FS_G_IN_PER_S2;
}

/* Tables read once (docs/discrete.md): each file as parsed (curvefile.h), newest
 * first, never changed and never freed (configurations share them; a
 * reload makes a new one).  The motor, the units and the scales are
 * applied when a curve is built, so one parse serves every spec of the
 * file.  The lock covers the list only. */
struct fs_thrust_table {
	char path[FS_PATH_MAX];
	fs_curvefile *cf;
	struct fs_thrust_table *next;
};

static pthread_mutex_t table_lock = PTHREAD_MUTEX_INITIALIZER;
static struct fs_thrust_table *tables;

static bool table_is(const fs_thrust_table *tb, const fs_thrust_spec *s)
{
	return tb && strcmp(tb->path, s->file) == 0;
}

/* Parses s's file into a new table at the head of the list. */
static fs_status table_read(const fs_thrust_spec *s, const fs_thrust_table **out,
			    fs_error *err)
{
	fs_format fmt;
	fs_status st = fs_format_require(s->file, 0, "thrust file", &fmt, err);
	if (st)
		return st;
	fs_thrust_table *tb = calloc(1, sizeof *tb);
	fs_curvefile *cf = malloc(sizeof *cf);
	if (!tb || !cf) {
		free(tb), free(cf);
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", s->file);
	}
	st = fs_curvefile_read(s->file, fmt, cf, err);
	if (st) {
		fs_curvefile_clear(cf);
		free(cf), free(tb);
		return st;
	}
	snprintf(tb->path, sizeof tb->path, "%s", s->file);
	tb->cf = cf;
	pthread_mutex_lock(&table_lock);
	tb->next = tables;
	tables = tb;
	pthread_mutex_unlock(&table_lock);
	*out = tb;
	return FS_OK;
}

/* The table of s: its own, else the newest of its file, else read now. */
static fs_status table_of(const fs_thrust_spec *s, const fs_thrust_table **out,
			  fs_error *err)
{
	if (table_is(s->table, s)) {
		*out = s->table;
		return FS_OK;
	}
	pthread_mutex_lock(&table_lock);
	const fs_thrust_table *tb = tables;
	while (tb && !table_is(tb, s))
		tb = tb->next;
	pthread_mutex_unlock(&table_lock);
	if (tb) {
		*out = tb;
		return FS_OK;
	}
	return table_read(s, out, err);
}

fs_status fs_thrust_spec_load(fs_thrust_spec *spec, fs_error *err)
{
	if (spec->shape != FS_THRUST_TABLE || !spec->file[0])
		return FS_OK;
	const fs_thrust_table *tb;
	fs_status st = table_read(spec, &tb, err);
	if (!st)
		spec->table = tb;
	return st;
}

static fs_status spec_table(const fs_thrust_spec *s, fs_thrust **out,
			    fs_error *err)
{
	double sc = s->scale == 0 ? 1 : s->scale;
	double ts = s->time_scale == 0 ? 1 : s->time_scale;
	fs_status st = need_pos(sc, "scale", "", err);
	if (!st)
		st = need_pos(ts, "time_scale", "", err);
	if (!st && !s->file[0])
		st = fs_error_at(err, FS_ERR_INPUT, "thrust.file", 0, 0,
				  "thrust.file: a table needs a .csv or .eng file");
	const fs_thrust_table *tb = NULL;
	if (!st)
		st = table_of(s, &tb, err);
	if (st)
		return st;
	fs_thrust_file_opts o = {.motor = s->motor, .interp = s->interp,
				 .system = s->system, .g = s->g,
				 .units = s->units};
	fs_thrust_source src;
	return load_parsed(tb->cf, s->file, &o, ts, sc, s->start_s, out, &src, err);
}
fs_status fs_thrust_create(const fs_thrust_spec *spec, fs_thrust **out,
			   fs_error *err)
{
	if (!out)
		return fs_error_at(err, FS_ERR_INPUT, "thrust", 0, 0, "thrust: no output pointer");
	*out = NULL;
	if (!spec)
		return fs_error_at(err, FS_ERR_INPUT, "thrust", 0, 0, "thrust: no spec given");
	if (!(isfinite(spec->start_s) && spec->start_s >= 0))
		return fs_error_at(err, FS_ERR_INPUT, "thrust.start", 0, 0,
				    "thrust.start: must be >= 0 s (got %g)", spec->start_s);
	switch (spec->shape) {
	case FS_THRUST_STEP:
		return make_step(spec, out, err);
	case FS_THRUST_PULSE:
		return make_pulse(spec, out, err);
	case FS_THRUST_TRAPEZOID:
		return make_trapezoid(spec, out, err);
	case FS_THRUST_TABLE:
		return spec_table(spec, out, err);
	}
	return fs_error_at(err, FS_ERR_INPUT, "thrust.shape", 0, 0,
			    "thrust.shape: unknown shape %d (expected step, pulse, "
			    "trapezoid or table)", (int)spec->shape);
}

/* ------------------------------------------------------------------------ */
/* Evaluation                                                               */

/* i with t[i] <= x < t[i+1], for t[0] <= x < t[n-1]. */
static size_t knot_index(const fs_thrust *th, double x)
{
	size_t lo = 0, hi = th->n - 1;
	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;
		if (th->t[mid] <= x)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

static double table_eval(const fs_thrust *th, double x)
{
	if (x < th->t[0] || x >= th->t[th->n - 1])
		return 0.0;
	if (th->gi)
		return gsl_interp_eval(th->gi, th->t, th->f, x, NULL);
	return seg_linear(th, knot_index(th, x), x);
}

static double trapezoid_eval(const fs_thrust *th, double t)
{
	double u = t - th->start;
	if (u <= 0)
		return 0.0;
	if (u < th->rise)
		return th->peak * u / th->rise;
	u -= th->rise;
	if (u < th->plateau)
		return th->peak;
	u -= th->plateau;
	if (u < th->fall)
		return th->peak * (th->fall - u) / th->fall;
	return 0.0;
}

double fs_thrust_eval(const fs_thrust *th, double t)
{
	if (!th || isnan(t))
		return NAN;
	switch (th->shape) {
	case FS_THRUST_STEP:
		return t >= th->start ? th->peak : 0.0;
	case FS_THRUST_PULSE:
		return t >= th->start && t < th->end ? th->peak : 0.0;
	case FS_THRUST_TRAPEZOID:
		return trapezoid_eval(th, t);
	case FS_THRUST_TABLE:
		return table_eval(th, t);
	}
	return NAN;
}

static double table_impulse(const fs_thrust *th, double x)
{
	if (x <= th->t[0])
		return 0.0;
	if (x >= th->t[th->n - 1])
		return th->total;
	size_t i = knot_index(th, x);
	return th->cum[i] + seg_integral(th, i, x);
}

static double trapezoid_impulse(const fs_thrust *th, double t)
{
	double u = t - th->start, r = th->rise, p = th->plateau, f = th->fall;
	if (u <= 0)
		return 0.0;
	if (u < r)
		return th->peak * u * u / (2 * r);
	if (u < r + p)
		return th->peak * (0.5 * r + (u - r));
	if (u < r + p + f) {
		double w = r + p + f - u;
		return th->total - th->peak * w * w / (2 * f);
	}
	return th->total;
}

double fs_thrust_impulse(const fs_thrust *th, double t)
{
	if (!th || isnan(t))
		return NAN;
	switch (th->shape) {
	case FS_THRUST_STEP:
		return t > th->start ? th->peak * (t - th->start) : 0.0;
	case FS_THRUST_PULSE:
		return t > th->start ? th->peak * (fmin(t, th->end) - th->start)
				     : 0.0;
	case FS_THRUST_TRAPEZOID:
		return trapezoid_impulse(th, t);
	case FS_THRUST_TABLE:
		return table_impulse(th, t);
	}
	return NAN;
}

double fs_thrust_total_impulse(const fs_thrust *th)
{
	return th ? th->total : NAN;
}

double fs_thrust_peak(const fs_thrust *th)
{
	return th ? th->peak : NAN;
}

double fs_thrust_burn_start(const fs_thrust *th)
{
	return th ? th->start : NAN;
}

double fs_thrust_burn_end(const fs_thrust *th)
{
	return th ? th->end : NAN;
}

/* The time in [a, b] where the monotone piece of th crosses lvl (the
 * values at a and b on either side of it): linear in closed form, Steffen
 * by bisection on the exact interpolant. */
static double piece_crossing(const fs_thrust *th, size_t i, double lvl)
{
	double a = th->t[i], b = th->t[i + 1], fa = th->f[i], fb = th->f[i + 1];
	if (!th->gi)
		return a + (b - a) * (lvl - fa) / (fb - fa);
	for (int k = 0; k < 200 && b - a > 1e-15 * fabs(b); k++) {
		double m = 0.5 * (a + b);
		double fm = gsl_interp_eval(th->gi, th->t, th->f, m, NULL);
		if ((fm > lvl) == (fb > lvl))
			b = m, fb = fm;
		else
			a = m, fa = fm;
	}
	return 0.5 * (a + b);
}

static double table_burn_time(const fs_thrust *th, double lvl)
{
	size_t n = th->n, i = 0, j = n - 1;
	while (i < n && !(th->f[i] > lvl))
		i++;
	if (i == n)
		return 0.0;
	while (j > i && !(th->f[j] > lvl))
		j--;
	double on = i == 0 ? th->t[0] : piece_crossing(th, i - 1, lvl);
	double off = j == n - 1 ? th->t[n - 1] : piece_crossing(th, j, lvl);
	return off - on;
}

double fs_thrust_burn_time(const fs_thrust *th)
{
	if (!th)
		return NAN;
	double fr = FS_BURN_FRACTION;
	switch (th->shape) {
	case FS_THRUST_STEP:
		return INFINITY;
	case FS_THRUST_PULSE:
		return th->end - th->start;
	case FS_THRUST_TRAPEZOID:
		return (1 - fr) * (th->rise + th->fall) + th->plateau;
	case FS_THRUST_TABLE:
		return table_burn_time(th, fr * th->peak);
	}
	return NAN;
}

size_t fs_thrust_breakpoints(const fs_thrust *th, const double **bp)
{
	if (bp)
		*bp = th ? th->bpp : NULL;
	return th ? th->nbp : 0;
}

size_t fs_thrust_knots(const fs_thrust *th, const double **t_s,
		       const double **thrust, fs_interp *interp)
{
	int table = th && th->shape == FS_THRUST_TABLE;
	if (t_s)
		*t_s = table ? th->t : NULL;
	if (thrust)
		*thrust = table ? th->f : NULL;
	if (interp)
		*interp = table ? th->interp : FS_INTERP_LINEAR;
	return table ? th->n : 0;
}

fs_thrust *fs_thrust_clone(const fs_thrust *th)
{
	if (!th)
		return NULL;
	fs_thrust *c = malloc(sizeof *c);
	if (!c)
		return NULL;
	*c = *th;
	c->t = c->f = c->cum = NULL;
	c->gi = NULL;
	c->bpp = c->bp;
	if (th->shape != FS_THRUST_TABLE)
		return c;
	if (table_alloc(c, th->n)) {
		fs_thrust_free(&c);
		return NULL;
	}
	memcpy(c->t, th->t, th->n * sizeof *c->t);
	memcpy(c->f, th->f, th->n * sizeof *c->f);
	if (table_init(c))
		fs_thrust_free(&c);
	return c;
}

void fs_thrust_free(fs_thrust **th)
{
	if (!th || !*th)
		return;
	if ((*th)->gi)
		gsl_interp_free((*th)->gi);
	free((*th)->t); /* one block with f and cum */
	free(*th);
	*th = NULL;
}

/* ------------------------------------------------------------------------ */
/* Motor mass depletion                                                     */

static double burning_time(const fs_thrust *th, double t)
{
	double bs = fs_thrust_burn_start(th);
	if (!(t > bs))
		return 0.0;
	return fmin(t, fs_thrust_burn_end(th)) - bs;
}

static double impulse_fraction(const fs_thrust *th, double t)
{
	double total = fs_thrust_total_impulse(th);
	if (!(isfinite(total) && total > 0))
		return 0.0;
	return fs_thrust_impulse(th, t) / total;
}

double fs_motor_mass(const fs_deplete *d, const fs_thrust *th, double t)
{
	if (!d)
		return NAN;
	if (!th || d->kind == FS_DEPLETE_NONE)
		return d->m0;
	switch (d->kind) {
	case FS_DEPLETE_ISP:
		return d->m0 - fs_thrust_impulse(th, t) / (d->isp_s * d->g);
	case FS_DEPLETE_BURN_RATE:
		return d->m0 - d->burn_rate * burning_time(th, t);
	case FS_DEPLETE_PROPELLANT:
		return d->m0 - d->m_prop * impulse_fraction(th, t);
	default:
		return d->m0;
	}
}

static fs_status mass_pos(double v, const char *field, fs_error *err)
{
	if (isfinite(v) && v > 0)
		return FS_OK;
	char key[32];
	snprintf(key, sizeof key, "motor.%s", field);
	return fs_error_at(err, FS_ERR_INPUT, key, 0, 0, "motor.%s: must be > 0 (got %g)",
			    field, v);
}

static fs_status check_end_mass(const fs_deplete *d, const fs_thrust *th,
				const char *field, fs_error *err)
{
	double te = fs_thrust_burn_end(th);
	if (!isfinite(te))
		return FS_OK; /* a step never ends: nothing to check */
	double m = fs_motor_mass(d, th, te);
	if (m > 0)
		return FS_OK;
	char key[32];
	snprintf(key, sizeof key, "motor.%s", field);
	return fs_error_at(err, FS_ERR_INPUT, key, 0, 0,
			    "motor.%s: motor mass would reach %.4g at the end of the "
			    "burn (t = %.4g s); propellant exceeds the motor mass "
			    "m0 = %g", field, m, te, d->m0);
}

static fs_status check_propellant(const fs_deplete *d, const fs_thrust *th,
				  fs_error *err)
{
	if (!(isfinite(d->m_prop) && d->m_prop >= 0 && d->m_prop < d->m0))
		return fs_error_at(err, FS_ERR_INPUT, "motor.m_prop", 0, 0,
				    "motor.m_prop: must be >= 0 and < m0 = %g (got %g)",
				    d->m0, d->m_prop);
	double total = fs_thrust_total_impulse(th);
	if (d->m_prop > 0 && !(isfinite(total) && total > 0))
		return fs_error_at(err, FS_ERR_INPUT, "motor.m_prop", 0, 0,
				    "motor.m_prop: propellant depletion needs a thrust "
				    "curve of finite, positive total impulse (got %g)",
				    total);
	return FS_OK;
}

fs_status fs_motor_mass_check(const fs_deplete *d, const fs_thrust *th,
			      fs_error *err)
{
	if (!d)
		return fs_error_at(err, FS_ERR_INPUT, "motor", 0, 0, "motor: no mass parameters");
	fs_status st = mass_pos(d->m0, "m0", err);
	if (st || d->kind == FS_DEPLETE_NONE)
		return st;
	if (!th)
		return fs_error_at(err, FS_ERR_INPUT, "motor", 0, 0,
				    "motor: mass depletion needs a thrust curve");
	switch (d->kind) {
	case FS_DEPLETE_ISP:
		st = mass_pos(d->isp_s, "isp", err);
		if (!st)
			st = mass_pos(d->g, "g", err);
		return st ? st : check_end_mass(d, th, "isp", err);
	case FS_DEPLETE_BURN_RATE:
		if (!(isfinite(d->burn_rate) && d->burn_rate >= 0))
			return fs_error_at(err, FS_ERR_INPUT, "motor.burn_rate", 0, 0,
					    "motor.burn_rate: must be >= 0 (got %g)",
					    d->burn_rate);
		return check_end_mass(d, th, "burn_rate", err);
	case FS_DEPLETE_PROPELLANT:
		return check_propellant(d, th, err);
	default:
		return fs_error_at(err, FS_ERR_INPUT, "motor.kind", 0, 0,
				    "motor.kind: unknown depletion kind %d (expected none, "
				    "isp, burn_rate or propellant)", (int)d->kind);
	}
}
