/*
 * margins.c - all crossings, margins, stability and Nichols locus of an open
 * loop (margins.h; SADSAP, seed 001 §3.2).
 *
 * The scan: a logarithmic grid (plus the natural frequencies of lightly
 * damped poles and zeros), refined by bisection in log w wherever the
 * phase of L moves more than max_step_deg between neighbours, so that the
 * unwrapped phase is continuous and no passage through -180 deg mod 360 is
 * skipped even with a transport lag.  Each bracket is then solved with
 * Brent's method on log|L| (gain crossover) or on sin(arg L + 180 deg)
 * (phase crossover) of the exact response.
 *
 * Stability: from the closed-loop poles (loop.h) when they are finite in
 * number; a continuous loop with a transport lag has infinitely many, so
 * the Nyquist criterion decides: Z = P - W with W the counter-clockwise
 * turns of 1 + L(jw) over -inf < w < inf, taken as twice the turn over
 * 0 < w < inf, an indentation to the right around q poles at s = 0
 * contributing -q pi.
 */
#include "analysis/margins.h"

#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define DEG (180.0 / M_PI)
#define FS_MARGINS_INTEGRATOR_TOL 1e-8 /* |p| (or |z - 1|) below: at the origin */
#define FS_MARGINS_RHP_TOL 1e-9        /* Re p > tol |p| (|z| > 1 + tol): RHP  */
#define FS_MARGINS_CL_TOL 1e-10        /* closed-loop stability margin         */
#define FS_MARGINS_DUP_REL 1e-7        /* crossings closer than this: one      */
#define FS_MARGINS_LO_DECADES 3.0      /* grid below the smallest |p|, |z|     */
#define FS_MARGINS_HI_DECADES 2.0      /* grid above the largest               */
#define FS_MARGINS_MAX_DEPTH 60        /* bisections of one base interval      */
#define FS_MARGINS_NYQ_BIG 1e4         /* |L| where the indentation starts     */
#define FS_MARGINS_BRENT_ITER 200
#define FS_MARGINS_SNR 1e3             /* |L| / rounding noise for a phase    */
#define FS_MARGINS_FAR 1e6             /* x w_hi: "infinite" frequency         */
/* |L| below this fraction of the median |L| scanned is rounding noise
 * (1e3 x the double epsilon of the terms that make up L): its phase means
 * nothing, and a "gain margin" of 300 dB there is an artefact. */
#define FS_MARGINS_REL_FLOOR (1e3 * DBL_EPSILON)
/* A phase "crossover" this close (relative) to an undamped open-loop pole
 * is the 180 deg jump of the phase at the pole, not a crossing. */
#define FS_MARGINS_AXIS_REL 1e-6
#define FS_MARGINS_MAX_LAG_RAD 1e12    /* w D past this: the lag's phase has   */
				       /* lost its digits (error w D eps)     */
#define FS_MARGINS_MAX_MAG 1e150       /* |L| past this: refused (|L|^2 ~ inf) */
#define FS_MARGINS_BYTES_PER_POINT 64  /* grid + sweep (w, L, ok) + phase      */

void fs_margins_opts_default(fs_margins_opts *o)
{
	*o = (fs_margins_opts){ .n_points = 2000, .max_step_deg = 30.0,
				.max_refine = 200000, .xtol_rel = 1e-12,
				.dc_tol = 1e-12, .max_memory_mb = 512 };
}

void fs_margins_clear(fs_margins *m)
{
	if (!m)
		return;
	free(m->gm);
	free(m->pm);
	memset(m, 0, sizeof *m);
}

/* ---- the loop as seen by the scan ------------------------------------ */

typedef struct {
	const fs_loop *l;
	double ts, w_nyq;    /* 0 for a continuous loop                        */
	size_t evals;
	int q;               /* poles at s = 0 (z = 1)                          */
	int z0;              /* zeros of G at s = 0 (within rounding)           */
	int p_rhp;           /* open-loop poles with Re s > 0 (|z| > 1)         */
	int p_axis;          /* poles on the imaginary axis away from 0        */
	double f_lo, f_hi;   /* smallest nonzero and largest |p|, |z|           */
	double max_dw;       /* grid spacing the lag allows (0: no lag), rad/s  */
	double *res;         /* natural frequencies of light damping            */
	size_t n_res;
	double *axis;        /* frequencies of undamped poles (on the axis or   */
	size_t n_axis;       /* the unit circle, away from s = 0 / z = 1)       */
} scan_loop;

/* L(w); *ok (may be NULL) says whether |L| is well above its rounding
 * noise, so that its phase means something. */
static double complex eval_ok(scan_loop *s, double w, bool *ok)
{
	double re, im, noise;
	fs_loop_response_noise(s->l, w, &re, &im, &noise);
	s->evals++;
	if (s->ts > 0 && w == s->w_nyq)
		im = 0; /* z = -1: real by symmetry, rounding removed */
	if (ok)
		*ok = hypot(re, im) > FS_MARGINS_SNR * noise;
	return re + I * im;
}

static double complex eval(scan_loop *s, double w)
{
	return eval_ok(s, w, NULL);
}

/* Frequencies of a pole or zero p (s plane): magnitude and, for a complex
 * one with damping below 0.707 (|Im| > |Re|), the imaginary part. */
static void note_freq(scan_loop *s, double re, double im)
{
	double mag = hypot(re, im);
	if (!(mag > 0) || !isfinite(mag))
		return;
	s->f_lo = fmin(s->f_lo, mag);
	s->f_hi = fmax(s->f_hi, mag);
	if (fabs(im) > fabs(re))
		s->res[s->n_res++] = fabs(im);
}

static fs_status scan_init(scan_loop *s, const fs_loop *l, fs_error *err)
{
	memset(s, 0, sizeof *s);
	s->l = l;
	s->ts = fs_loop_sample_period(l);
	s->w_nyq = s->ts > 0 ? M_PI / s->ts : 0;
	s->f_lo = INFINITY;
	double *p = NULL, *z = NULL;
	size_t np = 0, nz = 0;
	fs_status st = fs_loop_open_loop_poles(l, &p, &np, err);
	if (!st)
		st = fs_loop_zeros(l, &z, &nz, err);
	s->res = st ? NULL : malloc((np + nz + 1) * sizeof *s->res);
	s->axis = st ? NULL : malloc((np + 1) * sizeof *s->axis);
	if (!st && (!s->res || !s->axis))
		st = fs_error_set(err, FS_ERR_NOMEM, "margins: out of memory");
	double pmax = 0;
	for (size_t i = 0; !st && i < np; i++)
		pmax = fmax(pmax, hypot(p[2 * i], p[2 * i + 1]));
	for (size_t i = 0; !st && i < np; i++) {
		double re = p[2 * i], im = p[2 * i + 1], mag = hypot(re, im);
		if (s->ts > 0) {
			double dz = hypot(re - 1, im);
			if (dz <= FS_MARGINS_INTEGRATOR_TOL)
				s->q++;
			else if (mag > 1 + FS_MARGINS_RHP_TOL)
				s->p_rhp++;
			if (mag > 0 && dz > FS_MARGINS_INTEGRATOR_TOL) {
				double complex sp = clog(re + I * im) / s->ts;
				note_freq(s, creal(sp), cimag(sp));
				if (fabs(mag - 1) <= FS_MARGINS_RHP_TOL)
					s->axis[s->n_axis++] = fabs(cimag(sp));
			}
			continue;
		}
		if (mag <= FS_MARGINS_INTEGRATOR_TOL * fmax(1, pmax))
			s->q++;
		else if (re > FS_MARGINS_RHP_TOL * mag)
			s->p_rhp++;
		else if (fabs(re) <= FS_MARGINS_RHP_TOL * mag) {
			s->p_axis++;
			s->axis[s->n_axis++] = fabs(im);
		}
		if (mag > FS_MARGINS_INTEGRATOR_TOL * fmax(1, pmax))
			note_freq(s, re, im);
	}
	for (size_t i = 0; !st && i < nz; i++) {
		/* a zero within rounding of s = 0 is at the origin: it must
		   neither stretch the grid fifteen decades down nor leave a
		   DC "crossing" of a rounding residue L(0) */
		if (hypot(z[2 * i], z[2 * i + 1]) <=
		    FS_MARGINS_INTEGRATOR_TOL * fmax(1, pmax)) {
			s->z0++;
			continue;
		}
		note_freq(s, z[2 * i], z[2 * i + 1]);
	}
	free(p);
	free(z);
	if (!st && !isfinite(s->f_lo))
		s->f_lo = s->f_hi = s->ts > 0 ? s->w_nyq / 10 : 1.0;
	return st;
}

/* The grid spacing for a lag of delay_s: max_step_deg of lag phase. */
static void scan_lag(scan_loop *s, double max_step_deg)
{
	double d = fs_loop_delay(s->l);
	s->max_dw = d > 0 ? max_step_deg / DEG / d : 0;
}

/* ---- sweeps: frequencies with responses, refined --------------------- */

typedef struct {
	double *w;
	double complex *L;
	bool *ok;            /* |L| above its rounding noise                     */
	size_t n, cap, n_noisy;
	long budget;         /* refinement points left                          */
	bool exhausted;
} sweep;

static int sw_push(sweep *sw, double w, double complex L, bool ok)
{
	if (sw->n == sw->cap) {
		size_t cap = sw->cap ? 2 * sw->cap : 1024;
		double *nw = realloc(sw->w, cap * sizeof *nw);
		if (!nw)
			return -1;
		sw->w = nw;
		double complex *nl = realloc(sw->L, cap * sizeof *nl);
		if (!nl)
			return -1;
		sw->L = nl;
		bool *no = realloc(sw->ok, cap * sizeof *no);
		if (!no)
			return -1;
		sw->ok = no;
		sw->cap = cap;
	}
	sw->w[sw->n] = w;
	sw->ok[sw->n] = ok;
	sw->n_noisy += !ok;
	sw->L[sw->n++] = L;
	return 0;
}

static void sw_clear(sweep *sw)
{
	free(sw->w);
	free(sw->L);
	free(sw->ok);
	memset(sw, 0, sizeof *sw);
}

/* Phase step from a to b (rad, (-pi, pi]); 0 if either is 0 or not
 * finite. */
static double arg_step(double complex a, double complex b)
{
	if (!isfinite(creal(a)) || !isfinite(cimag(a)) || !isfinite(creal(b)) ||
	    !isfinite(cimag(b)) || a == 0 || b == 0)
		return 0;
	return carg(b * conj(a));
}

/* Pushes the points strictly inside (w0, w1) that bisection (geometric)
 * needs to keep every step of arg(off + L) at most max_step; with off = 0,
 * only where L is above its rounding noise at both ends. */
static int refine(scan_loop *s, sweep *sw, double w0, double complex L0,
		  bool ok0, double w1, double complex L1, bool ok1, double off,
		  double max_step, int depth)
{
	if ((off == 0 && !(ok0 && ok1)) ||
	    fabs(arg_step(off + L0, off + L1)) <= max_step ||
	    depth >= FS_MARGINS_MAX_DEPTH || w1 - w0 <= 1e-13 * w1)
		return 0;
	if (sw->budget <= 0) {
		sw->exhausted = true;
		return 0;
	}
	sw->budget--;
	double wm = w0 > 0 ? sqrt(w0 * w1) : 0.5 * (w0 + w1);
	bool okm;
	double complex Lm = eval_ok(s, wm, &okm);
	if (refine(s, sw, w0, L0, ok0, wm, Lm, okm, off, max_step, depth + 1) ||
	    sw_push(sw, wm, Lm, okm))
		return -1;
	return refine(s, sw, wm, Lm, okm, w1, L1, ok1, off, max_step,
		      depth + 1);
}

/* The sweep over the sorted base frequencies wb[0..nb). */
static int sweep_run(scan_loop *s, const double *wb, size_t nb, double off,
		     double max_step_deg, long budget, sweep *sw)
{
	memset(sw, 0, sizeof *sw);
	sw->budget = budget;
	double complex Lp = 0;
	bool okp = false;
	for (size_t i = 0; i < nb; i++) {
		bool ok;
		double complex L = eval_ok(s, wb[i], &ok);
		if (i > 0 && refine(s, sw, wb[i - 1], Lp, okp, wb[i], L, ok, off,
				    max_step_deg / DEG, 0))
			return -1;
		if (sw_push(sw, wb[i], L, ok))
			return -1;
		Lp = L;
		okp = ok;
	}
	return 0;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* n log-spaced points lo ... hi, then the extras inside (lo, hi), sorted
 * and without duplicates, then (max_dw > 0) evenly spaced points wherever
 * neighbours are more than max_dw apart: a transport lag D turns the phase
 * by D dw, which the refinement cannot see once it reaches 360 deg
 * between neighbours.  *nb receives the count. */
static double *base_grid(double lo, double hi, int n, const double *extra,
			 size_t n_extra, double max_dw, size_t *nb)
{
	size_t n_lin = 0;
	if (max_dw > 0) {
		double r = pow(hi / lo, 1.0 / (n - 1));
		/* the log grid is coarser than max_dw above w = max_dw/(r-1) */
		double w0 = fmax(lo, max_dw / (r - 1));
		n_lin = hi > w0 ? (size_t)ceil((hi - w0) / max_dw) + 1 : 0;
	}
	double *g = malloc(((size_t)n + n_extra + n_lin) * sizeof *g);
	if (!g)
		return NULL;
	size_t k = 0;
	double r = log(hi / lo);
	for (int i = 0; i < n; i++)
		g[k++] = i == n - 1 ? hi : lo * exp(r * i / (n - 1));
	for (size_t i = 0; i < n_extra; i++)
		if (extra[i] > lo && extra[i] < hi)
			g[k++] = extra[i];
	for (size_t i = 0; i < n_lin; i++)
		g[k++] = fmax(lo, hi - (double)i * max_dw);
	qsort(g, k, sizeof *g, cmp_double);
	size_t u = 0;
	for (size_t i = 0; i < k; i++)
		if (u == 0 || g[i] > g[u - 1] * (1 + 1e-14))
			g[u++] = g[i];
	g[u - 1] = hi; /* exactly: pi/T is then recognised */
	*nb = u;
	return g;
}

/* Refuses (FS_ERR_RANGE, with the figures) a scan over lo ... hi whose
 * grid would not fit in o->max_memory_mb, or whose lag phase w D at hi is
 * past the digits a double keeps.  Counted in double, so that no size_t
 * conversion can overflow. */
static fs_status grid_check(const scan_loop *s, const fs_margins_opts *o,
			    double lo, double hi, int n, fs_error *err)
{
	double d = fs_loop_delay(s->l);
	if (d > 0 && hi * d > FS_MARGINS_MAX_LAG_RAD)
		return fs_error_set(err, FS_ERR_RANGE, "margins: a lag of %g s "
				    "turns the phase by %.3g rad at %g rad/s, past "
				    "the %g rad where double precision keeps the "
				    "phase; give a shorter --delay or a lower --wmax",
				    d, hi * d, hi, FS_MARGINS_MAX_LAG_RAD);
	double pts = (double)n + (double)s->n_res + o->max_refine;
	if (s->max_dw > 0) {
		double r = pow(hi / lo, 1.0 / (n - 1));
		double w0 = fmax(lo, s->max_dw / (r - 1));
		if (hi > w0)
			pts += (hi - w0) / s->max_dw + 1;
	}
	double mb = pts * FS_MARGINS_BYTES_PER_POINT / 1e6;
	if (!(mb <= o->max_memory_mb))
		return fs_error_set(err, FS_ERR_RANGE, "margins: the frequency grid "
				    "needs %.3g points (about %.3g MB) up to %g rad/s "
				    "for a lag of %g s, over the limit of %g MB; give a "
				    "shorter --delay or a lower --wmax, or raise "
				    "--max-memory (MB)", pts, mb, hi, d, o->max_memory_mb);
	return FS_OK;
}

/* Branch of arg(L) (deg) nearest -90 q. */
static double start_phase(double complex L, int q)
{
	double ph = carg(L) * DEG, want = -90.0 * q;
	return ph + 360.0 * round((want - ph) / 360.0);
}

/* ---- crossings ------------------------------------------------------- */

typedef struct {
	scan_loop *s;
	int kind;            /* 0: log|L|, 1: sin(arg L - level)             */
	double level_rad;
} root_fn;

static double root_f(double w, void *p)
{
	root_fn *r = p;
	double complex L = eval(r->s, w);
	if (r->kind == 0)
		return log(cabs(L));
	double a = cabs(L);
	return a > 0 ? cimag(L * cexp(-I * r->level_rad)) / a : 0;
}

/* Root of the kind in [a, b] (sign change assumed). */
static double brent(scan_loop *s, int kind, double level_rad, double a,
		    double b, double xtol_rel)
{
	root_fn r = { s, kind, level_rad };
	gsl_function F = { root_f, &r };
	fs_gsl_errors_off();
	gsl_root_fsolver *solver = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	double x = 0.5 * (a + b);
	if (!solver || gsl_root_fsolver_set(solver, &F, a, b)) {
		gsl_root_fsolver_free(solver);
		return x;
	}
	for (int it = 0; it < FS_MARGINS_BRENT_ITER; it++) {
		if (gsl_root_fsolver_iterate(solver))
			break;
		x = gsl_root_fsolver_root(solver);
		double lo = gsl_root_fsolver_x_lower(solver);
		double hi = gsl_root_fsolver_x_upper(solver);
		if (gsl_root_test_interval(lo, hi, 0, xtol_rel) == GSL_SUCCESS)
			break;
	}
	gsl_root_fsolver_free(solver);
	return x;
}

typedef struct {
	double *w;
	size_t n, cap;
} wlist;

static int wl_add(wlist *l, double w)
{
	if (l->n == l->cap) {
		size_t cap = l->cap ? 2 * l->cap : 16;
		double *nw = realloc(l->w, cap * sizeof *nw);
		if (!nw)
			return -1;
		l->w = nw;
		l->cap = cap;
	}
	l->w[l->n++] = w;
	return 0;
}

/* Sorts and merges crossings closer than FS_MARGINS_DUP_REL. */
static void wl_unique(wlist *l)
{
	if (l->n < 2)
		return;
	qsort(l->w, l->n, sizeof *l->w, cmp_double);
	size_t u = 0;
	for (size_t i = 0; i < l->n; i++)
		if (u == 0 || l->w[i] - l->w[u - 1] >
				      FS_MARGINS_DUP_REL * fabs(l->w[i]))
			l->w[u++] = l->w[i];
	l->n = u;
}

static int gain_crossings(scan_loop *s, const sweep *sw, double xtol,
			  wlist *out)
{
	for (size_t i = 1; i < sw->n; i++) {
		double f0 = log(cabs(sw->L[i - 1])), f1 = log(cabs(sw->L[i]));
		/* landing exactly on |L| = 1 counts once, staying there never */
		if (f1 == 0 && f0 != 0 && wl_add(out, sw->w[i]))
			return -1;
		if (isfinite(f0) && isfinite(f1) && f0 * f1 < 0 &&
		    wl_add(out, brent(s, 0, 0, sw->w[i - 1], sw->w[i], xtol)))
			return -1;
	}
	return 0;
}

/* Odd multiples of pi crossed by the unwrapped phase (rad) from p0 to p1;
 * a point exactly on a level counts for the interval ending there. */
static int phase_crossings(scan_loop *s, const sweep *sw, const double *ph,
			   double xtol, wlist *out)
{
	for (size_t i = 1; i < sw->n; i++) {
		if (!sw->ok[i - 1] || !sw->ok[i])
			continue; /* phase lost in rounding */
		double p0 = ph[i - 1], p1 = ph[i];
		if (!isfinite(p0) || !isfinite(p1) || fabs(p1 - p0) > 64 * M_PI)
			continue; /* no trustworthy phase: refused by the caller */
		double lo = fmin(p0, p1), hi = fmax(p0, p1);
		/* levels (2j + 1) pi in (lo, hi] or at p1 */
		long j0 = (long)ceil((lo / M_PI - 1) / 2);
		for (long j = j0; (2 * j + 1) * M_PI <= hi; j++) {
			double lev = (2 * j + 1) * M_PI;
			double w;
			if (lev == p1 && lev != p0)
				w = sw->w[i];
			else if (lev == p0 || lev == p1 || lev < lo)
				continue;
			else {
				root_fn r = { s, 1, lev };
				double fa = root_f(sw->w[i - 1], &r);
				double fb = root_f(sw->w[i], &r);
				w = fa * fb < 0 ? brent(s, 1, lev, sw->w[i - 1],
							sw->w[i], xtol)
						: sw->w[i - 1] + (sw->w[i] - sw->w[i - 1]) *
							(lev - p0) / (p1 - p0);
			}
			if (wl_add(out, w))
				return -1;
		}
	}
	return 0;
}

/* Unwrapped phase (rad) along the sweep; a sampled loop's pi/T point is set
 * exactly on its level when L(-1) < 0. */
static double *unwrap(const scan_loop *s, const sweep *sw)
{
	double *ph = malloc((sw->n ? sw->n : 1) * sizeof *ph);
	if (!ph)
		return NULL;
	for (size_t i = 0; i < sw->n; i++)
		ph[i] = i == 0 ? start_phase(sw->L[0], s->q) / DEG
			       : ph[i - 1] + arg_step(sw->L[i - 1], sw->L[i]);
	size_t e = sw->n - 1;
	if (s->ts > 0 && sw->w[e] == s->w_nyq && creal(sw->L[e]) < 0)
		ph[e] = M_PI * (2 * round((ph[e] / M_PI - 1) / 2) + 1);
	return ph;
}

/* ---- Nyquist count (continuous loops) -------------------------------- */

static double wrap_pi(double a)
{
	return a - 2 * M_PI * round(a / (2 * M_PI));
}

/* Z = P - W for a continuous loop, from w_lo ... w_hi extended down until
 * |L| >= FS_MARGINS_NYQ_BIG when there are poles at 0.  *z_real is the
 * unrounded count. */
static int nyquist(scan_loop *s, const fs_margins_opts *o, double w_lo,
		   double w_hi, double *z_real, bool *exhausted)
{
	double start = w_lo;
	for (int k = 0; s->q > 0 && k < 40 &&
			cabs(eval(s, start)) < FS_MARGINS_NYQ_BIG; k++)
		start /= 10;
	int n = o->n_points + (int)(50 * log10(w_lo / start));
	size_t nb;
	double *g = base_grid(start, w_hi, n, s->res, s->n_res, s->max_dw, &nb);
	sweep sw;
	if (!g || sweep_run(s, g, nb, 1.0, o->max_step_deg, o->max_refine, &sw)) {
		free(g);
		sw_clear(&sw);
		return -1;
	}
	double total = 0;
	for (size_t i = 1; i < sw.n; i++)
		total += arg_step(1 + sw.L[i - 1], 1 + sw.L[i]);
	if (s->q == 0) { /* from w = 0, where 1 + L is real */
		double complex L0 = eval(s, 0);
		total += wrap_pi(carg(1 + sw.L[0]) - carg(1 + creal(L0)));
	}
	double complex Le = sw.L[sw.n - 1]; /* on to w = inf: L real there */
	total += wrap_pi(carg(1 + creal(Le)) - carg(1 + Le));
	total = 2 * total - s->q * M_PI;
	*z_real = s->p_rhp - total / (2 * M_PI);
	*exhausted = sw.exhausted;
	free(g);
	sw_clear(&sw);
	return 0;
}

/* ---- margins --------------------------------------------------------- */

static void scan_range(const scan_loop *s, const fs_margins_opts *o,
		       double *lo, double *hi)
{
	*lo = o->w_min_rad_s > 0 ? o->w_min_rad_s
				 : s->f_lo * pow(10, -FS_MARGINS_LO_DECADES);
	if (s->ts > 0) {
		*hi = o->w_max_rad_s > 0 ? fmin(o->w_max_rad_s, s->w_nyq)
					 : s->w_nyq;
		if (!(o->w_min_rad_s > 0))
			*lo = fmin(*lo, s->w_nyq * 1e-4);
	} else {
		*hi = o->w_max_rad_s > 0 ? o->w_max_rad_s
					 : s->f_hi * pow(10, FS_MARGINS_HI_DECADES);
	}
}

/* The undamped pole w is at, or NaN. */
static double at_axis_pole(const scan_loop *s, double w)
{
	for (size_t k = 0; k < s->n_axis; k++)
		if (fabs(w - s->axis[k]) <= FS_MARGINS_AXIS_REL * fmax(w, s->axis[k]))
			return s->axis[k];
	return NAN;
}

static void fill_gm(scan_loop *s, const wlist *wl, fs_margins *m,
		    double *w_jump)
{
	m->gm_ratio = m->gm_db = INFINITY;
	m->gm_w_rad_s = NAN;
	*w_jump = NAN;
	for (size_t i = 0; i < wl->n; i++) {
		double wp = at_axis_pole(s, wl->w[i]);
		if (!isnan(wp)) {
			*w_jump = wp; /* the phase jumps here: no crossing */
			continue;
		}
		double a = cabs(eval(s, wl->w[i]));
		fs_margins_gm *g = &m->gm[m->n_gm++];
		g->w_rad_s = wl->w[i];
		g->ratio = 1 / a;
		g->db = -20 * log10(a);
		if (fabs(g->db) < fabs(m->gm_db) || isinf(m->gm_db)) {
			m->gm_ratio = g->ratio;
			m->gm_db = g->db;
			m->gm_w_rad_s = g->w_rad_s;
		}
	}
}

static void fill_pm(scan_loop *s, const wlist *wl, fs_margins *m)
{
	m->pm_deg = m->pm_w_rad_s = NAN;
	m->delay_margin_s = INFINITY;
	for (size_t i = 0; i < wl->n; i++) {
		double w = wl->w[i];
		double pm = 180 + carg(eval(s, w)) * DEG;
		if (pm > 180)
			pm -= 360;
		fs_margins_pm *p = &m->pm[m->n_pm++];
		p->w_rad_s = w;
		p->deg = pm;
		double lag = pm < 0 ? pm + 360 : pm;
		p->delay_s = w > 0 ? lag / DEG / w : INFINITY;
		m->delay_margin_s = fmin(m->delay_margin_s, p->delay_s);
		if (isnan(m->pm_deg) || fabs(pm) < fabs(m->pm_deg)) {
			m->pm_deg = pm;
			m->pm_w_rad_s = w;
		}
	}
	m->delay_margin_samples = s->ts > 0 ? m->delay_margin_s / s->ts : NAN;
}

/* Closed-loop stability from the poles, or (continuous with a lag) from
 * the Nyquist count; the count is kept as a cross-check either way. */
static fs_status stability(scan_loop *s, const fs_margins_opts *o,
			   double lo, double hi, fs_margins *m, fs_error *err)
{
	double *p = NULL;
	size_t np = 0;
	fs_error e2;
	fs_status st = fs_loop_closed_loop_poles(s->l, &p, &np, &e2);
	if (st && st != FS_ERR_INPUT)
		return fs_error_set(err, st, "margins: %s", e2.msg);
	m->nyquist_unstable = -1;
	double zr = NAN;
	bool exh = false;
	if (s->ts <= 0 && nyquist(s, o, lo, hi, &zr, &exh))
		return fs_error_set(err, FS_ERR_NOMEM, "margins: out of memory");
	if (isfinite(zr))
		m->nyquist_unstable = (int)lround(zr);
	if (!st) {
		int bad = 0;
		for (size_t i = 0; i < np; i++) {
			double re = p[2 * i], im = p[2 * i + 1], mag = hypot(re, im);
			if (s->ts > 0 ? mag >= 1 - FS_MARGINS_CL_TOL
				      : re >= -FS_MARGINS_CL_TOL * fmax(mag, 1e-300))
				bad++;
		}
		m->stability_from_poles = true;
		m->closed_loop_unstable_poles = bad;
	} else {
		m->closed_loop_unstable_poles = m->nyquist_unstable;
	}
	free(p);
	m->closed_loop_stable = m->closed_loop_unstable_poles == 0;
	size_t len = strlen(m->note);
	double l_inf = cabs(eval(s, hi * FS_MARGINS_FAR));
	if (s->ts <= 0 && fs_loop_delay(s->l) > 0 && l_inf >= 1) {
		/* 1 + L(inf) e^{-sD}: a neutral delay equation, a chain of
		 * closed-loop poles towards Re s = ln|L(inf)| / D >= 0 */
		m->closed_loop_stable = false;
		snprintf(m->note + len, sizeof m->note - len, "%s|L(inf)| = %.4g "
			 ">= 1 with a transport lag: infinitely many closed-loop "
			 "poles at Re s >= %.4g; the Nyquist count is meaningless.",
			 len ? " " : "", l_inf, log(l_inf) / fs_loop_delay(s->l));
		return FS_OK;
	}
	if (s->ts <= 0 && (exh || fabs(zr - round(zr)) > 0.1 || s->p_axis))
		snprintf(m->note + len, sizeof m->note - len, "%sthe Nyquist count "
			 "(%.2f) is not reliable%s.", len ? " " : "", zr,
			 s->p_axis ? ": open-loop poles on the imaginary axis"
				   : "");
	return FS_OK;
}

static void unstable_note(const scan_loop *s, fs_margins *m)
{
	m->open_loop_unstable_poles = s->p_rhp;
	m->open_loop_unstable = s->p_rhp > 0;
	if (!m->open_loop_unstable)
		return;
	snprintf(m->note, sizeof m->note, "open loop unstable (%d pole%s %s): "
		 "a gain margin below 0 dB is a lower limit - the gain may not be "
		 "reduced below it any more than raised above the upper one; "
		 "the closed loop is stable only within that band.", s->p_rhp,
		 s->p_rhp == 1 ? "" : "s",
		 s->ts > 0 ? "outside the unit circle" : "in the right half plane");
}

/* Crossings at w = 0: |L(0)| = 1 (gain) and L(0) < 0 (phase). */
static int dc_crossings(scan_loop *s, const fs_margins_opts *o,
			double floor_l, wlist *gw, wlist *pw)
{
	double complex L0 = eval(s, 0);
	double a = cabs(L0);
	if (!isfinite(a) || a > 1e300 || s->q > 0 || s->z0 > 0 || a < floor_l)
		return 0;
	if (fabs(a - 1) <= o->dc_tol && wl_add(gw, 0))
		return -1;
	if (creal(L0) < 0 && wl_add(pw, 0))
		return -1;
	return 0;
}

static fs_status check_opts(const fs_margins_opts *o, fs_error *err)
{
	if (o->n_points < 2 || o->n_points > 10000000)
		return fs_error_set(err, FS_ERR_INPUT, "margins: %d grid points: "
				    "give 2 ... 1e7", o->n_points);
	if (!(o->max_step_deg > 0 && o->max_step_deg <= 90))
		return fs_error_set(err, FS_ERR_INPUT, "margins: max_step_deg %g: "
				    "give (0, 90]", o->max_step_deg);
	if (!(o->w_min_rad_s >= 0) || !(o->w_max_rad_s >= 0) ||
	    (o->w_min_rad_s > 0 && o->w_max_rad_s > 0 &&
	     o->w_max_rad_s <= o->w_min_rad_s))
		return fs_error_set(err, FS_ERR_INPUT, "margins: frequency range "
				    "%g ... %g rad/s: give 0 < w_min < w_max (0 = "
				    "automatic)", o->w_min_rad_s, o->w_max_rad_s);
	if (!(o->max_memory_mb > 0))
		return fs_error_set(err, FS_ERR_INPUT, "margins: max_memory_mb %g: "
				    "give a positive size in MB", o->max_memory_mb);
	if (!(o->xtol_rel > 0) || !(o->dc_tol >= 0) || o->max_refine < 0)
		return fs_error_set(err, FS_ERR_INPUT, "margins: xtol_rel, dc_tol "
				    "and max_refine must be positive");
	return FS_OK;
}

/* Marks as noise every |L| below FS_MARGINS_REL_FLOOR of its median over
 * the sweep (the median, not the largest: a pole on the axis makes the
 * largest anything); returns that floor. */
static double noise_floor(sweep *sw)
{
	double *a = malloc((sw->n ? sw->n : 1) * sizeof *a);
	size_t n = 0;
	if (!a)
		return 0;
	for (size_t i = 0; i < sw->n; i++)
		if (isfinite(cabs(sw->L[i])))
			a[n++] = cabs(sw->L[i]);
	qsort(a, n, sizeof *a, cmp_double);
	double floor_l = n ? FS_MARGINS_REL_FLOOR * a[n / 2] : 0;
	free(a);
	for (size_t i = 0; i < sw->n; i++)
		if (sw->ok[i] && cabs(sw->L[i]) < floor_l) {
			sw->ok[i] = false;
			sw->n_noisy++;
		}
	return floor_l;
}

/* Appends to note the bands of the sweep where |L| is noise (at most
 * three, then "..."). */
static void noisy_bands(const sweep *sw, char *note, size_t cap)
{
	size_t len = strlen(note);
	int bands = 0;
	for (size_t i = 0; i < sw->n; i++) {
		if (sw->ok[i])
			continue;
		size_t j = i;
		while (j + 1 < sw->n && !sw->ok[j + 1])
			j++;
		if (bands == 0)
			len += (size_t)snprintf(note + len, cap - len, "%s|L| is within "
						"rounding noise at", len ? " " : "");
		if (len >= cap)
			return;
		if (bands++ == 3) {
			len += (size_t)snprintf(note + len, cap - len, ", ...");
			break;
		}
		len += (size_t)snprintf(note + len, cap - len, "%s %.4g ... %.4g",
					bands > 1 ? "," : "", sw->w[i], sw->w[j]);
		if (len >= cap)
			return;
		i = j;
	}
	if (bands && len < cap)
		snprintf(note + len, cap - len, " rad/s: no phase crossover is "
			 "reported there.");
}

/* The largest |L| on the sweep, where it exceeds FS_MARGINS_MAX_MAG (the
 * scan squares |L| and loses crossings past about 1e154), else 0. */
static size_t too_big(const sweep *sw)
{
	for (size_t i = 0; i < sw->n; i++)
		if (!(cabs(sw->L[i]) <= FS_MARGINS_MAX_MAG))
			return i + 1;
	return 0;
}

static fs_status crossings(scan_loop *s, const fs_margins_opts *o, double lo,
			   double hi, wlist *gw, wlist *pw, bool *exhausted,
			   char *note, size_t note_cap, fs_error *err)
{
	size_t nb;
	double *g = base_grid(lo, hi, o->n_points, s->res, s->n_res, s->max_dw,
			      &nb);
	sweep sw = { 0 };
	double *ph = NULL;
	int rc = !g || sweep_run(s, g, nb, 0.0, o->max_step_deg, o->max_refine,
				 &sw);
	size_t big = rc ? 0 : too_big(&sw);
	if (big) {
		double w_big = sw.w[big - 1], a = cabs(sw.L[big - 1]);
		free(g);
		sw_clear(&sw);
		return fs_error_set(err, FS_ERR_RANGE, "margins: |L| = %.3g at %.4g "
				    "rad/s is past %g, where the scan keeps its "
				    "digits; scale the gain or the coefficients down "
				    "(the margins scale with the gain: GM(K) = GM(1)/K)",
				    a, w_big, FS_MARGINS_MAX_MAG);
	}
	if (!rc)
		rc = !(ph = unwrap(s, &sw));
	double floor_l = 0;
	if (!rc)
		floor_l = noise_floor(&sw);
	if (!rc)
		noisy_bands(&sw, note, note_cap);
	if (!rc)
		rc = dc_crossings(s, o, floor_l, gw, pw) ||
		     gain_crossings(s, &sw, o->xtol_rel, gw) ||
		     phase_crossings(s, &sw, ph, o->xtol_rel, pw);
	*exhausted = sw.exhausted;
	free(g);
	free(ph);
	sw_clear(&sw);
	if (rc)
		return fs_error_set(err, FS_ERR_NOMEM, "margins: out of memory");
	wl_unique(gw);
	wl_unique(pw);
	return FS_OK;
}

/* An unstable closed loop has no delay margin: a delay is not what it
 * takes to destabilise it.  The per-crossing lags stay, as MATLAB lists
 * them. */
static void no_delay_margin(fs_margins *m)
{
	m->delay_margin_s = NAN;
	m->delay_margin_samples = NAN;
	size_t len = strlen(m->note);
	snprintf(m->note + len, sizeof m->note - len, "%sthe closed loop is "
		 "unstable: no delay margin.", len ? " " : "");
}

fs_status fs_margins_compute(const fs_loop *l, const fs_margins_opts *o,
			     fs_margins *m, fs_error *err)
{
	fs_error_clear(err);
	if (!m)
		return fs_error_set(err, FS_ERR_INPUT, "margins: m is NULL");
	memset(m, 0, sizeof *m);
	if (!l)
		return fs_error_set(err, FS_ERR_INPUT, "margins: NULL loop");
	fs_margins_opts def;
	fs_margins_opts_default(&def);
	if (!o)
		o = &def;
	fs_status st = check_opts(o, err);
	scan_loop s;
	if (st || (st = scan_init(&s, l, err)))
		return st;
	scan_lag(&s, o->max_step_deg);
	double lo, hi;
	scan_range(&s, o, &lo, &hi);
	if (!(lo > 0 && hi > lo && isfinite(hi))) {
		free(s.res);
		free(s.axis);
		return fs_error_set(err, FS_ERR_INPUT, "margins: empty frequency "
				    "range %g ... %g rad/s", lo, hi);
	}
	if ((st = grid_check(&s, o, lo, hi, o->n_points, err))) {
		free(s.res);
		free(s.axis);
		return st;
	}
	m->w_lo_rad_s = lo;
	m->w_hi_rad_s = hi;
	wlist gw = { 0 }, pw = { 0 };
	bool exh = false;
	double w_jump = NAN;
	char noisy[200] = "";
	st = crossings(&s, o, lo, hi, &gw, &pw, &exh, noisy, sizeof noisy, err);
	if (!st) {
		m->gm = malloc((pw.n + 1) * sizeof *m->gm);
		m->pm = malloc((gw.n + 1) * sizeof *m->pm);
		if (!m->gm || !m->pm)
			st = fs_error_set(err, FS_ERR_NOMEM, "margins: out of memory");
	}
	if (!st) {
		fill_gm(&s, &pw, m, &w_jump);
		fill_pm(&s, &gw, m);
		unstable_note(&s, m);
		if (noisy[0]) {
			size_t len = strlen(m->note);
			snprintf(m->note + len, sizeof m->note - len, "%s%s",
				 len ? " " : "", noisy);
		}
		if (!isnan(w_jump)) {
			size_t len = strlen(m->note);
			snprintf(m->note + len, sizeof m->note - len, "%sthe phase "
				 "jumps 180 deg at the undamped open-loop pole at "
				 "%.4g rad/s: no gain margin there.",
				 len ? " " : "", w_jump);
		}
		if (exh) {
			size_t len = strlen(m->note);
			snprintf(m->note + len, sizeof m->note - len, "%sthe "
				 "refinement budget ran out: crossings may be "
				 "missing.", len ? " " : "");
		}
		st = stability(&s, o, lo, hi, m, err);
	}
	if (!st && !m->closed_loop_stable)
		no_delay_margin(m);
	m->n_evaluated = s.evals;
	free(gw.w);
	free(pw.w);
	free(s.res);
	free(s.axis);
	if (st)
		fs_margins_clear(m);
	return st;
}

/* ---- Nichols --------------------------------------------------------- */

fs_status fs_margins_nichols(const fs_loop *l, double w_lo, double w_hi,
			     int n, double *w, double *gain_db,
			     double *phase_deg, fs_error *err)
{
	return fs_margins_nichols_opts(l, NULL, w_lo, w_hi, n, w, gain_db,
				       phase_deg, err);
}

fs_status fs_margins_nichols_opts(const fs_loop *l, const fs_margins_opts *oo,
				  double w_lo, double w_hi, int n, double *w,
				  double *gain_db, double *phase_deg,
				  fs_error *err)
{
	fs_error_clear(err);
	if (!l || !w || !gain_db || !phase_deg)
		return fs_error_set(err, FS_ERR_INPUT, "nichols: NULL argument");
	double ts = fs_loop_sample_period(l);
	if (ts > 0)
		w_hi = fmin(w_hi, M_PI / ts);
	if (n < 2 || !(w_lo > 0) || !(w_hi > w_lo) || !isfinite(w_hi))
		return fs_error_set(err, FS_ERR_INPUT, "nichols: %d points over "
				    "%g ... %g rad/s: need n >= 2 and 0 < w_lo < "
				    "w_hi%s", n, w_lo, w_hi,
				    ts > 0 ? " <= pi/T" : "");
	scan_loop s;
	fs_status st = scan_init(&s, l, err);
	free(s.res);
	free(s.axis);
	s.res = NULL;
	s.axis = NULL;
	if (st)
		return st;
	fs_margins_opts o;
	fs_margins_opts_default(&o);
	if (oo)
		o = *oo;
	if ((st = check_opts(&o, err)))
		return st;
	scan_lag(&s, o.max_step_deg);
	if ((st = grid_check(&s, &o, w_lo, w_hi, n, err)))
		return st;
	size_t nb = 0, nw = 0;
	double *g = base_grid(w_lo, w_hi, n, NULL, 0, s.max_dw, &nb);
	double *wo = base_grid(w_lo, w_hi, n, NULL, 0, 0, &nw);
	sweep sw = { 0 };
	if (!g || !wo || nw != (size_t)n ||
	    sweep_run(&s, g, nb, 0.0, o.max_step_deg,
			    o.max_refine, &sw)) {
		free(g);
		free(wo);
		sw_clear(&sw);
		return fs_error_set(err, FS_ERR_NOMEM, "nichols: out of memory");
	}
	double ph = start_phase(sw.L[0], s.q);
	int k = 0;
	for (size_t i = 0; i < sw.n; i++) {
		if (i > 0)
			ph += arg_step(sw.L[i - 1], sw.L[i]) * DEG;
		if (k < n && sw.w[i] == wo[k]) {
			w[k] = wo[k];
			gain_db[k] = 20 * log10(cabs(sw.L[i]));
			phase_deg[k++] = ph;
		}
	}
	free(g);
	free(wo);
	sw_clear(&sw);
	return k == n ? FS_OK : fs_error_set(err, FS_ERR_SOLVER, "nichols: "
					     "lost %d of the %d points", n - k, n);
}

/* ---- the adaptive Nichols locus (figures) ---------------------------- */

typedef struct {
	double *w, *g, *p;
	size_t n, cap, max_n;
} locus;

static int locus_push(locus *c, double w, double g, double p)
{
	if (c->n == c->cap) {
		size_t cap = c->cap ? 2 * c->cap : 512;
		double *nw = realloc(c->w, cap * sizeof *nw);
		if (!nw)
			return -1;
		c->w = nw;
		double *ng = realloc(c->g, cap * sizeof *ng);
		if (!ng)
			return -1;
		c->g = ng;
		double *np = realloc(c->p, cap * sizeof *np);
		if (!np)
			return -1;
		c->p = np;
		c->cap = cap;
	}
	c->w[c->n] = w;
	c->g[c->n] = g;
	c->p[c->n++] = p;
	return 0;
}

/* Whether the step from (g0, p0) to (g1, p1) is short enough: at most
 * r->max_db in gain and r->max_deg in phase, and, with r->max_chord, at
 * most that long in the complex plane where either end is within
 * r->chord_radius of the origin (a Nyquist plot's view). */
static bool step_ok(const fs_margins_refine *r, double g0, double p0, double g1,
		    double p1)
{
	if (fabs(g1 - g0) > r->max_db || fabs(p1 - p0) > r->max_deg)
		return false;
	if (!(r->max_chord > 0))
		return true;
	double m0 = pow(10, g0 / 20), m1 = pow(10, g1 / 20);
	if (r->chord_radius > 0 && m0 > r->chord_radius && m1 > r->chord_radius)
		return true;
	double complex a = m0 * cexp(I * p0 / DEG), b = m1 * cexp(I * p1 / DEG);
	return cabs(b - a) <= r->max_chord;
}

/* Pushes the points strictly inside (w0, w1) that geometric bisection
 * needs so that every step of the locus passes step_ok; the phase follows
 * the curve by small steps (arg_step). */
static int locus_refine(scan_loop *s, locus *c, double w0, double complex L0,
			double g0, double p0, double w1, double g1, double p1,
			const fs_margins_refine *r, int depth)
{
	if (step_ok(r, g0, p0, g1, p1) ||
	    !isfinite(g0) || !isfinite(g1) || depth >= FS_MARGINS_MAX_DEPTH ||
	    w1 - w0 <= 1e-13 * w1 || c->n >= c->max_n)
		return 0;
	double wm = sqrt(w0 * w1);
	double complex Lm = eval(s, wm);
	double gm = 20 * log10(cabs(Lm)), pm = p0 + arg_step(L0, Lm) * DEG;
	if (locus_refine(s, c, w0, L0, g0, p0, wm, gm, pm, r, depth + 1) ||
	    locus_push(c, wm, gm, pm))
		return -1;
	return locus_refine(s, c, wm, Lm, gm, pm, w1, g1, p1, r, depth + 1);
}

fs_status fs_margins_nichols_adaptive(const fs_loop *l, const fs_margins_opts *o,
				      double w_lo, double w_hi, int n,
				      double max_db, double max_deg, size_t max_n,
				      double **w, double **gain_db,
				      double **phase_deg, size_t *n_out,
				      fs_error *err)
{
	fs_margins_refine r = { .max_db = max_db, .max_deg = max_deg, .max_n = max_n };
	return fs_margins_response_adaptive(l, o, w_lo, w_hi, n, &r, w, gain_db,
					    phase_deg, n_out, err);
}

fs_status fs_margins_response_adaptive(const fs_loop *l, const fs_margins_opts *o,
				       double w_lo, double w_hi, int n,
				       const fs_margins_refine *r,
				       double **w, double **gain_db,
				       double **phase_deg, size_t *n_out,
				       fs_error *err)
{
	if (!w || !gain_db || !phase_deg || !n_out || !r)
		return fs_error_set(err, FS_ERR_INPUT, "nichols: NULL argument");
	*w = *gain_db = *phase_deg = NULL;
	*n_out = 0;
	size_t max_n = r->max_n;
	if (!(r->max_db > 0) || !(r->max_deg > 0) || r->max_chord < 0 ||
	    !(r->chord_radius >= 0) || max_n < (size_t)(n > 2 ? n : 2))
		return fs_error_set(err, FS_ERR_INPUT, "nichols: refinement steps "
				    "%g dB, %g deg, chord %g within %g and at most %zu "
				    "points: need steps > 0, a chord and radius >= 0 "
				    "and room for the %d base points", r->max_db,
				    r->max_deg, r->max_chord, r->chord_radius, max_n, n);
	double *base = malloc(3 * (size_t)(n > 0 ? n : 1) * sizeof *base);
	if (!base)
		return fs_error_set(err, FS_ERR_NOMEM, "nichols: out of memory");
	fs_status st = fs_margins_nichols_opts(l, o, w_lo, w_hi, n, base, base + n,
					       base + 2 * n, err);
	scan_loop s;
	if (!st)
		st = scan_init(&s, l, err);
	if (st) {
		free(base);
		return st;
	}
	free(s.res);
	free(s.axis);
	locus c = { .max_n = max_n };
	int rc = locus_push(&c, base[0], base[n], base[2 * n]);
	for (int i = 1; !rc && i < n; i++) {
		double complex L0 = eval(&s, base[i - 1]);
		rc = locus_refine(&s, &c, base[i - 1], L0, base[n + i - 1],
				  base[2 * n + i - 1], base[i], base[n + i],
				  base[2 * n + i], r, 0) ||
		     locus_push(&c, base[i], base[n + i], base[2 * n + i]);
	}
	free(base);
	double *out = rc ? NULL : malloc(3 * c.n * sizeof *out);
	if (out) {
		memcpy(out, c.w, c.n * sizeof *out);
		memcpy(out + c.n, c.g, c.n * sizeof *out);
		memcpy(out + 2 * c.n, c.p, c.n * sizeof *out);
		*w = out;
		*gain_db = out + c.n;
		*phase_deg = out + 2 * c.n;
		*n_out = c.n;
	}
	free(c.w);
	free(c.g);
	free(c.p);
	return out ? FS_OK : fs_error_set(err, FS_ERR_NOMEM, "nichols: out of memory");
}
