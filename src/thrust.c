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
#include "thrust.h"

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

#define ENG_HEADER_HINT                                                       \
	"expected 7 fields: name diameter length delays propellant_mass "     \
	"total_mass manufacturer"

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
	return fs_error_set(err, FS_ERR_INPUT, "thrust.%s: must be > 0%s (got %g)",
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
		return fs_error_set(err, FS_ERR_NOMEM, "thrust: out of memory");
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
		return fs_error_set(err, FS_ERR_NOMEM, "thrust: out of memory");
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
	return fs_error_set(err, FS_ERR_INPUT,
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
	return fs_error_set(err, FS_ERR_INPUT,
			    "thrust.burn_time: %g s is shorter than rise + fall = %g s "
			    "(plateau would be %g s)",
			    s->burn_time_s, s->rise_s + s->fall_s, *p);
}

static fs_status trapezoid_plateau(const fs_thrust_spec *s, double *p,
				   fs_error *err)
{
	int has_i = s->impulse != 0, has_b = s->burn_time_s != 0;
	if (has_i == has_b)
		return fs_error_set(err, FS_ERR_INPUT,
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
		return fs_error_set(err, FS_ERR_NOMEM, "thrust: out of memory");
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
		return fs_error_set(err, FS_ERR_INPUT,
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
		return fs_error_set(err, FS_ERR_INPUT, "thrust: no output pointer");
	*out = NULL;
	return build_table(t_s, thrust, n, interp, "thrust table", out, err);
}

/* ------------------------------------------------------------------------ */
/* Points and lines                                                         */

typedef struct {
	double *t, *f;
	size_t n, cap;
} pts;

static void pts_free(pts *p)
{
	free(p->t);
	free(p->f);
	*p = (pts){0};
}

static fs_status pts_push(pts *p, double t, double f)
{
	if (p->n == p->cap) {
		size_t cap = p->cap ? 2 * p->cap : 64;
		double *nt = realloc(p->t, cap * sizeof *nt);
		if (!nt)
			return FS_ERR_NOMEM;
		p->t = nt;
		double *nf = realloc(p->f, cap * sizeof *nf);
		if (!nf)
			return FS_ERR_NOMEM;
		p->f = nf;
		p->cap = cap;
	}
	p->t[p->n] = t;
	p->f[p->n++] = f;
	return FS_OK;
}

typedef struct {
	FILE *fp;
	const char *path;
	char *buf;
	size_t cap;
	long line;
} lreader;

static fs_status lr_open(lreader *r, const char *path, fs_error *err)
{
	*r = (lreader){0};
	r->path = path ? path : "";
	r->fp = path ? fopen(path, "r") : NULL;
	if (!r->fp)
		return fs_error_set(err, FS_ERR_IO, "%s: cannot open (%s)", r->path,
				    path ? strerror(errno) : "no path given");
	return FS_OK;
}

/* Next line without its end-of-line, comment from `comment` on removed.
 * Returns NULL at end of file (*st = FS_ERR_IO on a read error). */
static char *lr_next(lreader *r, char comment, fs_status *st, fs_error *err)
{
	errno = 0;
	ssize_t len = getline(&r->buf, &r->cap, r->fp);
	if (len < 0) {
		if (ferror(r->fp))
			*st = fs_error_set(err, FS_ERR_IO, "%s:%ld: read error (%s)",
					   r->path, r->line + 1, strerror(errno));
		return NULL;
	}
	r->line++;
	char *c = strchr(r->buf, comment);
	if (c)
		*c = '\0';
	r->buf[strcspn(r->buf, "\r\n")] = '\0';
	return r->buf;
}

static void lr_close(lreader *r)
{
	if (r->fp)
		fclose(r->fp);
	free(r->buf);
	*r = (lreader){0};
}

static char *skip_ws(char *s)
{
	while (*s == ' ' || *s == '\t' || *s == '\v' || *s == '\f')
		s++;
	return s;
}

/* Parses a whole token ending at a separator in seps (or the end). */
static int parse_num(char **p, double *v, const char *seps)
{
	char *end;
	if (**p == '\0' || strchr(seps, **p))
		return -1;
	*v = strtod(*p, &end);
	if (end == *p || (*end && !strchr(seps, *end)))
		return -1;
	*p = end;
	return 0;
}

/* Copies the token at s (up to a separator) into out for messages. */
static const char *token(const char *s, const char *seps, char *out,
			 size_t size)
{
	size_t n = strcspn(s, seps);
	if (n >= size)
		n = size - 1;
	memcpy(out, s, n);
	out[n] = '\0';
	return out;
}

/* Checks a new point against the previous one (if have_prev). */
static fs_status check_point(int have_prev, double prev_t, double t, double f,
			     const char *path, long line, fs_error *err)
{
	if (!isfinite(t))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: time %g is not finite (expected seconds)",
				    path, line, t);
	if (t < 0)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: time %g s is negative (times start at 0 s)",
				    path, line, t);
	if (have_prev && t == prev_t)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: duplicate time %g s (times must strictly "
				    "increase)", path, line, t);
	if (have_prev && t < prev_t)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: time %g s is before the previous time %g s "
				    "(times must strictly increase)", path, line, t, prev_t);
	if (!(isfinite(f) && f >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: thrust %g must be finite and >= 0", path, line,
				    f);
	return FS_OK;
}

static fs_status finish_load(pts *p, fs_interp interp, const char *path,
			     long line, fs_thrust **out, fs_error *err)
{
	char where[FS_PATH_MAX + 32];
	snprintf(where, sizeof where, "%s:%ld", path, line > 0 ? line : 1);
	fs_status st = build_table(p->t, p->f, p->n, interp, where, out, err);
	pts_free(p);
	return st;
}

/* ------------------------------------------------------------------------ */
/* CSV                                                                      */

#define CSV_SEPS ",; \t\v\f"

typedef enum { CSV_OK, CSV_BAD_TIME, CSV_NO_THRUST, CSV_BAD_THRUST, CSV_EXTRA } csv_res;

static char *skip_sep(char *p)
{
	p = skip_ws(p);
	if (*p == ',' || *p == ';')
		p = skip_ws(p + 1);
	return p;
}

static csv_res csv_split(char *s, double *t, double *f, char **bad)
{
	char *p = skip_ws(s);
	*bad = p;
	if (parse_num(&p, t, CSV_SEPS))
		return CSV_BAD_TIME;
	p = skip_sep(p);
	*bad = p;
	if (*p == '\0' || *p == ',' || *p == ';')
		return CSV_NO_THRUST;
	if (parse_num(&p, f, CSV_SEPS))
		return CSV_BAD_THRUST;
	p = skip_sep(p);
	*bad = p;
	return *p ? CSV_EXTRA : CSV_OK;
}

static fs_status csv_error(csv_res r, const char *bad, const char *path,
			   long line, fs_error *err)
{
	char tok[48];
	token(bad, CSV_SEPS, tok, sizeof tok);
	switch (r) {
	case CSV_BAD_TIME:
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: time: cannot parse '%s' as a number (expected "
				    "two columns \"time,thrust\")", path, line, tok);
	case CSV_NO_THRUST:
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: missing thrust column (expected two columns "
				    "\"time,thrust\")", path, line);
	case CSV_BAD_THRUST:
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: thrust: cannot parse '%s' as a number", path,
				    line, tok);
	default:
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: unexpected third column '%s' (expected two "
				    "columns \"time,thrust\")", path, line, tok);
	}
}

static fs_status csv_line(char *s, pts *p, int *seen, const char *path,
			  long line, fs_error *err)
{
	double t = 0, f = 0;
	char *bad;
	csv_res r = csv_split(s, &t, &f, &bad);
	int was_seen = *seen;
	*seen = 1;
	if (r == CSV_BAD_TIME || r == CSV_BAD_THRUST) {
		if (!was_seen)
			return FS_OK; /* the header line */
	}
	if (r != CSV_OK)
		return csv_error(r, bad, path, line, err);
	fs_status st = check_point(p->n > 0, p->n ? p->t[p->n - 1] : 0, t, f,
				   path, line, err);
	if (!st && pts_push(p, t, f))
		st = fs_error_set(err, FS_ERR_NOMEM, "%s:%ld: out of memory", path,
				  line);
	return st;
}

static fs_status read_csv(const char *path, pts *p, long *last, fs_error *err)
{
	lreader r;
	fs_status st = lr_open(&r, path, err);
	int seen = 0;
	char *s;
	while (!st && (s = lr_next(&r, '#', &st, err)) != NULL) {
		if (*skip_ws(s) == '\0')
			continue;
		st = csv_line(s, p, &seen, path, r.line, err);
	}
	*last = r.line;
	lr_close(&r);
	return st;
}

fs_status fs_thrust_load_csv(const char *path, fs_interp interp,
			     fs_thrust **out, fs_error *err)
{
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "thrust: no output pointer");
	*out = NULL;
	pts p = {0};
	long last = 0;
	fs_status st = read_csv(path, &p, &last, err);
	if (st) {
		pts_free(&p);
		return st;
	}
	return finish_load(&p, interp, path, last, out, err);
}

/* ------------------------------------------------------------------------ */
/* RASP .eng                                                                */

#define ENG_MAX_TOK 8

typedef struct {
	const char *path, *want;
	int in_motor, selected, found, nmotors, names_full;
	size_t cur_n;        /* points of the current motor                */
	double prev_t, prev_f;
	long prev_line, header_line, sel_last;
	char cur[FS_NAME_MAX];
	char names[320];
	pts p;               /* points of the selected motor               */
	fs_eng_info info;
} eng_state;

static size_t split_ws(char *s, char **tok, size_t max)
{
	size_t n = 0;
	for (;;) {
		s += strspn(s, " \t\v\f");
		if (!*s)
			return n;
		if (n < max)
			tok[n] = s;
		n++;
		s += strcspn(s, " \t\v\f");
		if (*s)
			*s++ = '\0';
	}
}

static fs_status eng_num(const eng_state *e, char *s, const char *field,
			 long line, double *v, fs_error *err)
{
	char *p = s;
	if (!parse_num(&p, v, "") && isfinite(*v))
		return FS_OK;
	return fs_error_set(err, FS_ERR_INPUT,
			    "%s:%ld: %s: cannot parse '%.40s' as a finite number",
			    e->path, line, field, s);
}

static fs_status eng_str(const eng_state *e, const char *s, const char *field,
			 long line, char *dst, fs_error *err)
{
	if (strlen(s) >= FS_NAME_MAX)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: %s '%.24s...' is longer than %d characters",
				    e->path, line, field, s, FS_NAME_MAX - 1);
	strcpy(dst, s);
	return FS_OK;
}

static fs_status eng_masses(const eng_state *e, const fs_eng_info *in,
			    long line, fs_error *err)
{
	if (!(in->prop_mass_kg > 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: propellant_mass must be > 0 kg (got %g)",
				    e->path, line, in->prop_mass_kg);
	if (!(in->total_mass_kg > 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: total_mass must be > 0 kg (got %g)", e->path,
				    line, in->total_mass_kg);
	if (in->prop_mass_kg > in->total_mass_kg)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: propellant_mass %g kg exceeds total_mass %g kg "
				    "(the propellant is part of the total)", e->path, line,
				    in->prop_mass_kg, in->total_mass_kg);
	return FS_OK;
}

static fs_status eng_parse_header(const eng_state *e, char **tok, long line,
				  fs_eng_info *in, fs_error *err)
{
	fs_status st = eng_str(e, tok[0], "name", line, in->name, err);
	if (!st)
		st = eng_num(e, tok[1], "diameter", line, &in->diameter_mm, err);
	if (!st)
		st = eng_num(e, tok[2], "length", line, &in->length_mm, err);
	if (!st)
		st = eng_str(e, tok[3], "delays", line, in->delays, err);
	if (!st)
		st = eng_num(e, tok[4], "propellant_mass", line, &in->prop_mass_kg,
			     err);
	if (!st)
		st = eng_num(e, tok[5], "total_mass", line, &in->total_mass_kg, err);
	if (!st)
		st = eng_str(e, tok[6], "manufacturer", line, in->manufacturer, err);
	if (!st)
		st = eng_masses(e, in, line, err);
	return st;
}

static void eng_add_name(eng_state *e, const char *name)
{
	size_t len = strlen(e->names);
	if (e->names_full)
		return;
	if (len + strlen(name) + 8 >= sizeof e->names) {
		strcat(e->names, len ? ", ..." : "...");
		e->names_full = 1;
		return;
	}
	if (len)
		strcat(e->names, ", ");
	strcat(e->names, name);
}

static fs_status eng_header(eng_state *e, char **tok, size_t nt, long line,
			    fs_error *err)
{
	if (nt != 7)
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld: motor header: "
				    ENG_HEADER_HINT " (got %zu)", e->path, line, nt);
	fs_eng_info in = {0};
	fs_status st = eng_parse_header(e, tok, line, &in, err);
	if (st)
		return st;
	eng_add_name(e, in.name);
	e->selected = !e->found && (!e->want || !e->want[0] ||
				    strcmp(e->want, in.name) == 0);
	if (e->selected) {
		e->found = 1;
		e->info = in;
	}
	strcpy(e->cur, in.name);
	e->nmotors++;
	e->in_motor = 1;
	e->cur_n = 0;
	e->header_line = line;
	return FS_OK;
}

static fs_status eng_point(eng_state *e, char **tok, long line, fs_error *err)
{
	double t, f;
	fs_status st = eng_num(e, tok[0], "time", line, &t, err);
	if (!st)
		st = eng_num(e, tok[1], "thrust", line, &f, err);
	if (!st)
		st = check_point(e->cur_n > 0, e->prev_t, t, f, e->path, line, err);
	if (!st && e->selected && e->cur_n == 0 && t > 0)
		st = pts_push(&e->p, 0, 0);
	if (!st && e->selected)
		st = pts_push(&e->p, t, f);
	if (st == FS_ERR_NOMEM)
		return fs_error_set(err, st, "%s:%ld: out of memory", e->path, line);
	if (st)
		return st;
	e->cur_n++;
	e->prev_t = t;
	e->prev_f = f;
	e->prev_line = line;
	if (e->selected)
		e->sel_last = line;
	return FS_OK;
}

/* Ends the current motor; errors when it has no points or a non-zero end. */
static fs_status eng_finish(eng_state *e, fs_error *err)
{
	if (e->cur_n == 0)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: motor '%s' has no data points (expected "
				    "\"time thrust\" lines after its header)", e->path,
				    e->header_line, e->cur);
	if (e->prev_f != 0)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: last point of motor '%s' has thrust %g (a RASP "
				    "curve must end with zero thrust)", e->path,
				    e->prev_line, e->cur, e->prev_f);
	e->in_motor = 0;
	e->selected = 0;
	return FS_OK;
}

static fs_status eng_line(eng_state *e, char *s, long line, fs_error *err)
{
	char *tok[ENG_MAX_TOK];
	size_t nt = split_ws(s, tok, ENG_MAX_TOK);
	if (nt == 0)
		return FS_OK;
	if (e->in_motor && nt == 2)
		return eng_point(e, tok, line, err);
	if (e->in_motor && e->cur_n > 0 && e->prev_f != 0 && nt != 7)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: expected 2 fields \"time thrust\" (got %zu)",
				    e->path, line, nt);
	if (e->in_motor) {
		fs_status st = eng_finish(e, err);
		if (st)
			return st;
	}
	return eng_header(e, tok, nt, line, err);
}

static fs_status eng_end(eng_state *e, long last, fs_error *err)
{
	if (e->in_motor) {
		fs_status st = eng_finish(e, err);
		if (st)
			return st;
	}
	if (e->nmotors == 0)
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld: no motor found ("
				    ENG_HEADER_HINT ")", e->path, last > 0 ? last : 1);
	if (!e->found)
		return fs_error_set(err, FS_ERR_INPUT,
				    "%s:%ld: no motor named '%s' up to the end of the file "
				    "(available: %s)", e->path, last, e->want, e->names);
	return FS_OK;
}

static fs_status read_eng(const char *path, const char *motor, pts *p,
			  fs_eng_info *info, long *last, fs_error *err)
{
	eng_state e = {.path = path ? path : "", .want = motor};
	lreader r;
	fs_status st = lr_open(&r, path, err);
	char *s;
	while (!st && (s = lr_next(&r, ';', &st, err)) != NULL)
		st = eng_line(&e, s, r.line, err);
	if (!st)
		st = eng_end(&e, r.line, err);
	lr_close(&r);
	*p = e.p;
	*last = e.sel_last;
	if (!st && info)
		*info = e.info;
	return st;
}

fs_status fs_thrust_load_eng(const char *path, const char *motor,
			     fs_interp interp, fs_thrust **out,
			     fs_eng_info *info, fs_error *err)
{
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "thrust: no output pointer");
	*out = NULL;
	pts p = {0};
	long last = 0;
	fs_status st = read_eng(path, motor, &p, info, &last, err);
	if (st) {
		pts_free(&p);
		return st;
	}
	return finish_load(&p, interp, path, last, out, err);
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
}

static int is_eng_path(const char *path)
{
	size_t n = strlen(path);
	return n >= 4 && strcasecmp(path + n - 4, ".eng") == 0;
}

/* Tables read once (issue 12): the points of each (file, motor) as read,
 * newest first, never changed and never freed (configurations share
 * them; a reload makes a new one).  The lock covers the list only. */
struct fs_thrust_table {
	char path[FS_PATH_MAX], motor[FS_NAME_MAX];
	double *t, *f;
	size_t n;
	long last;                  /* last line read, for messages          */
	struct fs_thrust_table *next;
};

static pthread_mutex_t table_lock = PTHREAD_MUTEX_INITIALIZER;
static struct fs_thrust_table *tables;

static bool table_is(const fs_thrust_table *tb, const fs_thrust_spec *s)
{
	return tb && strcmp(tb->path, s->file) == 0 && strcmp(tb->motor, s->motor) == 0;
}

/* Reads s's file into a new table at the head of the list. */
static fs_status table_read(const fs_thrust_spec *s, const fs_thrust_table **out,
			    fs_error *err)
{
	pts p = {0};
	long last = 0;
	fs_status st = is_eng_path(s->file)
		     ? read_eng(s->file, s->motor, &p, NULL, &last, err)
		     : read_csv(s->file, &p, &last, err);
	if (st) {
		pts_free(&p);
		return st;
	}
	fs_thrust_table *tb = calloc(1, sizeof *tb);
	if (!tb) {
		pts_free(&p);
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", s->file);
	}
	snprintf(tb->path, sizeof tb->path, "%s", s->file);
	snprintf(tb->motor, sizeof tb->motor, "%s", s->motor);
	tb->t = p.t;
	tb->f = p.f;
	tb->n = p.n;
	tb->last = last;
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
		st = fs_error_set(err, FS_ERR_INPUT,
				  "thrust.file: a table needs a .csv or .eng file");
	const fs_thrust_table *tb = NULL;
	if (!st)
		st = table_of(s, &tb, err);
	if (st)
		return st;
	pts p = {0};
	for (size_t i = 0; !st && i < tb->n; i++)
		st = pts_push(&p, tb->t[i] * ts + s->start_s, tb->f[i] * sc);
	if (st) {
		pts_free(&p);
		return fs_error_set(err, st, "%s: out of memory", s->file);
	}
	return finish_load(&p, s->interp, s->file, tb->last, out, err);
}

fs_status fs_thrust_create(const fs_thrust_spec *spec, fs_thrust **out,
			   fs_error *err)
{
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "thrust: no output pointer");
	*out = NULL;
	if (!spec)
		return fs_error_set(err, FS_ERR_INPUT, "thrust: no spec given");
	if (!(isfinite(spec->start_s) && spec->start_s >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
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
	return fs_error_set(err, FS_ERR_INPUT,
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
	return fs_error_set(err, FS_ERR_INPUT, "motor.%s: must be > 0 (got %g)",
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
	return fs_error_set(err, FS_ERR_INPUT,
			    "motor.%s: motor mass would reach %.4g at the end of the "
			    "burn (t = %.4g s); propellant exceeds the motor mass "
			    "m0 = %g", field, m, te, d->m0);
}

static fs_status check_propellant(const fs_deplete *d, const fs_thrust *th,
				  fs_error *err)
{
	if (!(isfinite(d->m_prop) && d->m_prop >= 0 && d->m_prop < d->m0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "motor.m_prop: must be >= 0 and < m0 = %g (got %g)",
				    d->m0, d->m_prop);
	double total = fs_thrust_total_impulse(th);
	if (d->m_prop > 0 && !(isfinite(total) && total > 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "motor.m_prop: propellant depletion needs a thrust "
				    "curve of finite, positive total impulse (got %g)",
				    total);
	return FS_OK;
}

fs_status fs_motor_mass_check(const fs_deplete *d, const fs_thrust *th,
			      fs_error *err)
{
	if (!d)
		return fs_error_set(err, FS_ERR_INPUT, "motor: no mass parameters");
	fs_status st = mass_pos(d->m0, "m0", err);
	if (st || d->kind == FS_DEPLETE_NONE)
		return st;
	if (!th)
		return fs_error_set(err, FS_ERR_INPUT,
				    "motor: mass depletion needs a thrust curve");
	switch (d->kind) {
	case FS_DEPLETE_ISP:
		st = mass_pos(d->isp_s, "isp", err);
		if (!st)
			st = mass_pos(d->g, "g", err);
		return st ? st : check_end_mass(d, th, "isp", err);
	case FS_DEPLETE_BURN_RATE:
		if (!(isfinite(d->burn_rate) && d->burn_rate >= 0))
			return fs_error_set(err, FS_ERR_INPUT,
					    "motor.burn_rate: must be >= 0 (got %g)",
					    d->burn_rate);
		return check_end_mass(d, th, "burn_rate", err);
	case FS_DEPLETE_PROPELLANT:
		return check_propellant(d, th, err);
	default:
		return fs_error_set(err, FS_ERR_INPUT,
				    "motor.kind: unknown depletion kind %d (expected none, "
				    "isp, burn_rate or propellant)", (int)d->kind);
	}
}
