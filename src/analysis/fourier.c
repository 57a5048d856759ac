/*
 * fourier.c - Fourier series of unequally spaced points, integrated exactly
 * over their piecewise-linear interpolant (seed 002, Appendix A, eqs. 1-6;
 * docs/design.md §4.8).
 *
 * What the 1965 program does, read from its listing (OCR of seed 002):
 *  - PTT = T(M) - T(1), PT = .5*PTT: the period is the span, the integrals
 *    run from the first to the last point, and the sinusoids take the
 *    absolute abscissa (SINF(Z*XPI*T(I)/PT+Y) in the fit loop).
 *  - AL(K+1) = ATANF(A(K)/AA(K)); IF (AA(K)) 1038 ... 1038 CDAMP = -CDAMP:
 *    the phase is the principal arctangent of a/b and the amplitude takes
 *    the sign of b.  Term 1 of the test listing shows it: A = -2.614571,
 *    B = -0.3611200, ANGLE (RAD) = +1.433546 = atan(a/b), amplitude punched
 *    as -0.2639392E+01.  We keep docs/physics.md's c >= 0, alpha = atan2(a, b) (the
 *    same series) and also return the program's pair.
 *  - Angles are printed in radians ("ANGLE (RAD)").
 *  - PCDIF = |DIFF/AI(I)|, 0 when AI(I) = 0; the "full scale error" is the
 *    maximum |error| over the maximum |f(x)|.
 *  - After the amplitudes are formed the program sets AA(NMAX) = 0 (the
 *    listing prints B(25) = 0 although c_25, alpha_25 imply b_25 ≈ -1.8e-3);
 *    that is an output quirk of the punch format and is not reproduced.
 *  - The program has no user period: a longer one was had by appending a
 *    point ("test site 15/2 reversed with extended flat", x up to 600, back
 *    at the first level).  A user period P > span here appends that point,
 *    (x0 + P, y0), closing the profile continuously as the seed's ¶9 and
 *    user note 1 ask.
 *
 * Exact integration.  On a segment [x_k, x_k+1] of slope m_k, integration by
 * parts gives, with w = 2 pi i / P,
 *   ∫ f cos wt = [f sin wt / w] - (m_k / w) ∫ sin wt,
 *   ∫ f sin wt = [-f cos wt / w] + (m_k / w) ∫ cos wt.
 * Summed over the segments the bracket telescopes to the jump y_end - y_0 of
 * the periodic extension, and with c_k the segment's middle and h_k its width
 *   (m_k/w) ∫ sin wt = (dy_k / w) sinc(w h_k / 2) sin(w c_k),
 *   (m_k/w) ∫ cos wt = (dy_k / w) sinc(w h_k / 2) cos(w c_k),
 * which has no cancellation for short segments (the program's form
 * C*PT/XF^2*(COS - COS) loses digits as w h -> 0).  The sums are formed in
 * tau = t - x0 and rotated to absolute t once per term.  sin/cos of i w c_k
 * and sin(i w h_k/2) come from angle-addition recurrences over i, re-seeded
 * with direct sin/cos every FOURIER_RESEED terms so that rounding grows at
 * most over that many steps.
 */
#include "analysis/fourier.h"
#include "base/lines.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.283185307179586476925286766559

/* Terms between direct evaluations of the angle-addition recurrences. */
#define FOURIER_RESEED 32

/* Relative slack when deciding whether t1 is a whole number of steps. */
#define SAMPLE_REL_SLACK 1e-9

struct fs_fourier {
	int terms;
	double period, x0, a0;
	double *al, *bl;        /* coefficients in tau = t - x0, [1..terms]    */
	double *a, *b;          /* the same rotated to absolute t              */
	size_t npts;
	fs_fourier_point *pts;
	double max_err, rel_height, rel_full_scale;
};

/* cos/sin(i theta) for i = 1, 2, … by angle addition, re-seeded. */
typedef struct {
	double theta, c1, s1, c, s;
	int i;
} rotor;

static inline void rotor_init(rotor *r, double theta)
{
	r->theta = theta;
	r->c1 = r->c = cos(theta);
	r->s1 = r->s = sin(theta);
	r->i = 1;
}

static inline void rotor_next(rotor *r)
{
	r->i++;
	if (r->i % FOURIER_RESEED == 0) {
		r->c = cos(r->i * r->theta);
		r->s = sin(r->i * r->theta);
		return;
	}
	double c = r->c * r->c1 - r->s * r->s1;
	r->s = r->s * r->c1 + r->c * r->s1;
	r->c = c;
}

/* The polyline actually integrated: the points on [x0, x0 + P] (see the
 * header), in tau = x - x0. */
typedef struct {
	double *tau, *y;
	size_t m;
} polyline;

/* Builds the polyline for period P; *n_eval = input points inside it. */
static fs_status make_polyline(const double *x, const double *y, size_t n,
			       double P, polyline *pl, size_t *n_eval)
{
	pl->tau = malloc(sizeof *pl->tau * (n + 1));
	pl->y = malloc(sizeof *pl->y * (n + 1));
	if (!pl->tau || !pl->y)
		return FS_ERR_NOMEM;
	double x0 = x[0];
	size_t m = 1;
	pl->tau[0] = 0;
	pl->y[0] = y[0];
	for (size_t k = 1; k < n && x[k] - x0 <= P; k++) {
		pl->tau[m] = x[k] - x0;
		pl->y[m++] = y[k];
	}
	*n_eval = m;
	if (pl->tau[m - 1] < P) {
		double yend = y[0]; /* P > span: close back to the first value */
		if (m < n) {        /* P < span: cut at x0 + P, interpolated   */
			double ta = pl->tau[m - 1], tb = x[m] - x0;
			yend = y[m - 1] + (P - ta) / (tb - ta) * (y[m] - y[m - 1]);
		}
		pl->tau[m] = P;
		pl->y[m++] = yend;
	}
	pl->m = m;
	return FS_OK;
}

/* Coefficients of the polyline in tau (A eqs. 1-3, closed form). */
static void euler_coefficients(const polyline *pl, double P, int N,
			       double *a0, double *al, double *bl)
{
	double s = 0, w1 = TWO_PI / P;
	double jump = pl->y[pl->m - 1] - pl->y[0];
	for (size_t k = 0; k + 1 < pl->m; k++)
		s += (pl->tau[k + 1] - pl->tau[k]) * (pl->y[k] + pl->y[k + 1]);
	*a0 = s / P; /* (2/P) ∫ f: trapezoids are exact on a polyline */
	/* al, bl first collect sum_k (dy_k / z_k) sin(i z_k) {-sin, cos}(i w c_k)
	 * = i × the segment sums: the 1/i of sinc(i z) is applied at the end */
	for (int i = 1; i <= N; i++)
		al[i] = bl[i] = 0;
	for (size_t k = 0; k + 1 < pl->m; k++) {
		double dy = pl->y[k + 1] - pl->y[k];
		if (dy == 0)
			continue; /* a flat segment only feeds the bracket */
		double h = pl->tau[k + 1] - pl->tau[k];
		double z = 0.5 * w1 * h;
		double g = z > 0 ? dy / z : 0; /* z = 0: underflow, sinc = 1 */
		rotor mid, half;
		rotor_init(&mid, w1 * (pl->tau[k] + 0.5 * h));
		rotor_init(&half, z);
		for (int i = 1; i <= N; i++) {
			/* the recurrence keeps sin(i z) to relative precision
			 * for small i z as well */
			double gs = z > 0 ? g * half.s : dy * i;
			al[i] -= gs * mid.s;
			bl[i] += gs * mid.c;
			rotor_next(&mid);
			rotor_next(&half);
		}
	}
	for (int i = 1; i <= N; i++) { /* (2/P)/w_i = 1/(pi i); bracket: jump */
		double k = 0.5 * TWO_PI * i;
		al[i] = al[i] / i / k;
		bl[i] = (bl[i] / i - jump) / k;
	}
}

/* The series in tau = t - x0. */
static double eval_tau(const fs_fourier *f, double tau)
{
	tau = fmod(tau, f->period);
	rotor r;
	rotor_init(&r, TWO_PI * tau / f->period);
	double s = 0;
	for (int i = 1; i <= f->terms; i++) {
		s += f->al[i] * r.c + f->bl[i] * r.s;
		rotor_next(&r);
	}
	return 0.5 * f->a0 + s;
}

static fs_status check_points(const double *x, const double *y, size_t n,
			      int terms, double period, fs_error *err)
{
	if (!x || !y)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: no points given");
	if (n < 2)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: %zu point%s, need "
				    "at least 2", n, n == 1 ? "" : "s");
	if (terms < 1 || terms > FS_FOURIER_MAX_TERMS)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: %d terms, need "
				    "1 to %d", terms, FS_FOURIER_MAX_TERMS);
	if (!isfinite(period) || period < 0)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: period %g must "
				    "be a finite number > 0 (or 0 for the span)",
				    period);
	for (size_t k = 0; k < n; k++) {
		if (!isfinite(x[k]) || !isfinite(y[k]))
			return fs_error_set(err, FS_ERR_INPUT, "fourier: point %zu "
					    "(%g, %g) is not finite", k + 1,
					    x[k], y[k]);
		if (k && x[k] == x[k - 1])
			return fs_error_set(err, FS_ERR_INPUT, "fourier: points %zu "
					    "and %zu have the same x = %g; x must "
					    "increase strictly", k, k + 1, x[k]);
		if (k && x[k] < x[k - 1])
			return fs_error_set(err, FS_ERR_INPUT, "fourier: point %zu "
					    "x = %g is below the previous x = %g; "
					    "x must increase strictly", k + 1,
					    x[k], x[k - 1]);
	}
	if (!isfinite(x[n - 1] - x[0]))
		return fs_error_set(err, FS_ERR_INPUT, "fourier: span %g to %g "
				    "overflows", x[0], x[n - 1]);
	return FS_OK;
}

/* Tabulation (fit, error, percent) and the two error ratios. */
static void tabulate(fs_fourier *f, const double *x, const double *y)
{
	double ymin = INFINITY, ymax = -INFINITY, yabs = 0;
	f->max_err = 0;
	for (size_t k = 0; k < f->npts; k++) {
		fs_fourier_point *p = &f->pts[k];
		p->x = x[k];
		p->y = y[k];
		p->fit = eval_tau(f, x[k] - f->x0);
		p->error = p->fit - y[k];
		p->error_pct = y[k] == 0 ? NAN : 100 * fabs(p->error / y[k]);
		f->max_err = fmax(f->max_err, fabs(p->error));
		ymin = fmin(ymin, y[k]);
		ymax = fmax(ymax, y[k]);
		yabs = fmax(yabs, fabs(y[k]));
	}
	f->rel_height = ymax > ymin ? f->max_err / (ymax - ymin) : NAN;
	f->rel_full_scale = yabs > 0 ? f->max_err / yabs : NAN;
}

fs_status fs_fourier_create(const double *x, const double *y, size_t n,
			    int terms, double period, fs_fourier **out,
			    fs_error *err)
{
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: no output pointer");
	*out = NULL;
	fs_status st = check_points(x, y, n, terms, period, err);
	if (st)
		return st;
	double span = x[n - 1] - x[0];
	if (period == 0 ||
	    fabs(period - span) <= FS_FOURIER_PERIOD_REL_TOL * span)
		period = span;
	fs_fourier *f = calloc(1, sizeof *f);
	polyline pl = { 0 };
	size_t nt = (size_t)terms + 1;
	if (f) {
		f->al = malloc(sizeof *f->al * nt);
		f->bl = malloc(sizeof *f->bl * nt);
		f->a = malloc(sizeof *f->a * nt);
		f->b = malloc(sizeof *f->b * nt);
	}
	if (!f || !f->al || !f->bl || !f->a || !f->b ||
	    make_polyline(x, y, n, period, &pl, &f->npts) ||
	    !(f->pts = malloc(sizeof *f->pts * f->npts))) {
		free(pl.tau);
		free(pl.y);
		fs_fourier_free(&f);
		return fs_error_set(err, FS_ERR_NOMEM, "fourier: out of memory "
				    "for %zu points and %d terms", n, terms);
	}
	f->terms = terms;
	f->period = period;
	f->x0 = x[0];
	euler_coefficients(&pl, period, terms, &f->a0, f->al, f->bl);
	free(pl.tau);
	free(pl.y);
	for (int i = 1; i <= terms; i++) { /* tau = t - x0: rotate by i w x0 */
		double ph = TWO_PI * fmod(i * (f->x0 / period), 1.0);
		double c = cos(ph), s = sin(ph);
		f->a[i] = f->al[i] * c - f->bl[i] * s;
		f->b[i] = f->al[i] * s + f->bl[i] * c;
	}
	tabulate(f, x, y);
	*out = f;
	fs_error_clear(err);
	return FS_OK;
}

void fs_fourier_free(fs_fourier **f)
{
	if (!f || !*f)
		return;
	free((*f)->al);
	free((*f)->bl);
	free((*f)->a);
	free((*f)->b);
	free((*f)->pts);
	free(*f);
	*f = NULL;
}

int fs_fourier_terms(const fs_fourier *f) { return f->terms; }

int fs_fourier_term_limit(const fs_fourier *f)
{
	return (int)(fs_fourier_point_count(f) / 2);
}
double fs_fourier_period(const fs_fourier *f) { return f->period; }
double fs_fourier_origin(const fs_fourier *f) { return f->x0; }
double fs_fourier_a0(const fs_fourier *f) { return f->a0; }
size_t fs_fourier_point_count(const fs_fourier *f) { return f->npts; }
double fs_fourier_max_error(const fs_fourier *f) { return f->max_err; }

double fs_fourier_max_error_rel_height(const fs_fourier *f)
{
	return f->rel_height;
}

double fs_fourier_max_error_rel_full_scale(const fs_fourier *f)
{
	return f->rel_full_scale;
}

fs_status fs_fourier_term_get(const fs_fourier *f, int n, fs_fourier_term *out)
{
	if (!f || !out || n < 1 || n > f->terms)
		return FS_ERR_RANGE;
	double a = f->a[n], b = f->b[n];
	out->n = n;
	out->a = a;
	out->b = b;
	out->c = hypot(a, b);
	out->alpha = atan2(a, b);
	/* ATANF(A/AA) with CDAMP negated for AA < 0 (AA = 0: a/b = ±inf) */
	out->alpha_1965 = b == 0 ? (a == 0 ? 0 : copysign(0.25 * TWO_PI, a))
				 : atan(a / b);
	out->c_1965 = b < 0 ? -out->c : out->c;
	return FS_OK;
}

double fs_fourier_eval(const fs_fourier *f, double t)
{
	return eval_tau(f, t - f->x0);
}

fs_status fs_fourier_point_get(const fs_fourier *f, size_t k,
			       fs_fourier_point *out)
{
	if (!f || !out || k >= f->npts)
		return FS_ERR_RANGE;
	*out = f->pts[k];
	return FS_OK;
}

fs_status fs_fourier_sample(const fs_fourier *f, double t0, double t1,
			    double step, size_t max_samples, double **t,
			    double **y, size_t *n, fs_error *err)
{
	if (!t || !y || !n)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: no output pointer");
	*t = *y = NULL;
	*n = 0;
	if (!f || !isfinite(t0) || !isfinite(t1) || !(t0 < t1) ||
	    !isfinite(step) || !(step > 0))
		return fs_error_set(err, FS_ERR_INPUT, "fourier: sample needs "
				    "finite t0 < t1 and step > 0 (got %g, %g, %g)",
				    t0, t1, step);
	double steps = (t1 - t0) / step;
	size_t whole = 0, m = 0;
	if (steps < (double)max_samples) { /* also keeps the cast in range */
		whole = (size_t)floor(steps + SAMPLE_REL_SLACK);
		m = whole + 1;
		if (t0 + (double)whole * step < t1 - SAMPLE_REL_SLACK * step)
			m++; /* t1 is not on the grid: end on it */
	}
	if (m == 0 || m > max_samples)
		return fs_error_set(err, FS_ERR_RANGE, "fourier: sampling %g to %g "
				    "every %g needs more than %zu samples", t0,
				    t1, step, max_samples);
	*t = malloc(sizeof **t * m);
	*y = malloc(sizeof **y * m);
	if (!*t || !*y) {
		free(*t);
		free(*y);
		*t = *y = NULL;
		return fs_error_set(err, FS_ERR_NOMEM, "fourier: out of memory "
				    "for %zu samples", m);
	}
	for (size_t k = 0; k < m; k++) {
		(*t)[k] = k + 1 == m ? t1 : t0 + (double)k * step;
		(*y)[k] = fs_fourier_eval(f, (*t)[k]);
	}
	*n = m;
	return FS_OK;
}

/* ------------------------------------------------------------------------ */
/* CSV of x,y                                                               */

typedef struct {
	double *x, *y;
	size_t n, cap;
} xy_buf;

static fs_status xy_push(xy_buf *b, double x, double y)
{
	if (b->n == b->cap) {
		size_t cap = b->cap ? 2 * b->cap : 64;
		double *nx = realloc(b->x, sizeof *nx * cap);
		if (!nx)
			return FS_ERR_NOMEM;
		b->x = nx;
		double *ny = realloc(b->y, sizeof *ny * cap);
		if (!ny)
			return FS_ERR_NOMEM;
		b->y = ny;
		b->cap = cap;
	}
	b->x[b->n] = x;
	b->y[b->n++] = y;
	return FS_OK;
}

/* Strips a '#' comment, then leading and trailing blanks. */
static char *trim(char *s)
{
	char *h = strchr(s, '#');
	if (h)
		*h = '\0';
	s += strspn(s, " \t\r\n");
	size_t len = strlen(s);
	while (len && strchr(" \t\r\n", s[len - 1]))
		s[--len] = '\0';
	return s;
}

/* Parses a whole field (blanks around it allowed) as a number. */
static int field_num(char *s, double *v)
{
	s = trim(s);
	char *end;
	*v = strtod(s, &end);
	return end != s && *end == '\0';
}

/* One data line "x,y"; the first one may be a header (skipped). */
static fs_status csv_row(char *s, const char *bol, const char *path,
			 long line, int first, xy_buf *b, fs_error *err)
{
	/* 1-based columns of the fields, for messages */
	int cs = (int)(s - bol) + 1, cx = cs, cy = cs;
	char *comma = strchr(s, ',');
	if (!comma) {
		double v;
		if (first && !field_num(s, &v))
			return FS_OK; /* one-word header */
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: expected two "
				    "fields x,y, got '%.40s'", path, line, cs, s);
	}
	*comma = '\0';
	char *fx = s, *fy = comma + 1;
	cy = (int)(fy + strspn(fy, " \t") - bol) + 1;
	if (strchr(fy, ','))
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: more than two "
				    "fields; expected x,y", path, line,
				    (int)(strchr(fy, ',') - bol) + 1);
	double x, y;
	if (!field_num(fx, &x)) {
		if (first)
			return FS_OK; /* header line */
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: x: cannot parse "
				    "'%.40s' as a number", path, line, cx, trim(fx));
	}
	if (!field_num(fy, &y))
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: y: cannot parse "
				    "'%.40s' as a number", path, line, cy, trim(fy));
	if (!isfinite(x) || !isfinite(y))
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: %s = %g is not "
				    "finite; points must be finite numbers",
				    path, line, isfinite(x) ? cy : cx, isfinite(x) ? "y" : "x",
				    isfinite(x) ? y : x);
	if (b->n && x == b->x[b->n - 1])
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: duplicate x = %g "
				    "(same as the previous point); x must "
				    "increase strictly", path, line, cx, x);
	if (b->n && x < b->x[b->n - 1])
		return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%d: x = %g is below "
				    "the previous x = %g; x must increase "
				    "strictly", path, line, cx, x, b->x[b->n - 1]);
	if (xy_push(b, x, y))
		return fs_error_set(err, FS_ERR_NOMEM, "%s:%ld: out of memory",
				    path, line);
	return FS_OK;
}

fs_status fs_fourier_load_csv(const char *path, double **x, double **y,
			      size_t *n, fs_error *err)
{
	if (!path || !x || !y || !n)
		return fs_error_set(err, FS_ERR_INPUT, "fourier: no path or output");
	*x = *y = NULL;
	*n = 0;
	fs_lines fp;
	fs_status st = fs_lines_open(&fp, path, err);
	if (st)
		return st;
	xy_buf b = { 0 };
	char *buf;
	long line = 0;
	int first = 1;
	while (!st && (buf = fs_lines_next(&fp, 0, &st, err))) {
		char *s = trim(buf);
		line = fp.line;
		if (!*s)
			continue;
		st = csv_row(s, buf, path, line, first, &b, err);
		first = 0;
	}
	if (!st && b.n < 2)
		st = fs_error_set(err, FS_ERR_INPUT, "%s:%ld:1: %zu point%s, need at "
				  "least 2 x,y rows", path, line, b.n,
				  b.n == 1 ? "" : "s");
	fs_lines_close(&fp);
	if (st) {
		free(b.x);
		free(b.y);
		return st;
	}
	*x = b.x;
	*y = b.y;
	*n = b.n;
	fs_error_clear(err);
	return FS_OK;
}
