/*
 * tsti.c - Thrust Spectral Transient Intensity, exactly, piece by piece
 * (Kroeger 1964, Chapter X eqs. 10.5, 10.9-10.11, 10.13; Appendix C eqs.
 * C.1-C.7) and the error budget of eq. 8.5.  Contract in tsti.h.
 *
 * Pieces.  A thrust curve is cut at its breakpoints (shapes: linear between
 * them, so two evaluations give the line) or at its knots (tables, via
 * fs_thrust_knots).  On a Steffen piece the cubic is recovered exactly from
 * four values at s = 0, h/3, 2h/3, h (Newton forward differences; the two
 * knot values are taken as stored, the interior ones from fs_thrust_eval):
 * the interpolant is one cubic per interval, so this is exact to rounding.
 * Each piece is T(t0 + s) = p0 + p1 s + p2 s^2 + p3 s^3, 0 <= s < h.
 *
 * Solution on a piece (eq. 10.5 with P = T / T_rated):
 *   particular  q(s) = q0 + q1 s + q2 s^2 + q3 s^3 with (c = 2 zeta / w)
 *     q3 = P3,  q2 = P2 - 3c q3,  q1 = P1 - 2c q2 - 6 q3 / w^2,
 *     q0 = P0 - c q1 - 2 q2 / w^2         (eq. C.3 for zeta = 0; the seed's
 *                                           C.3 drops the "t" of its 3rd term)
 *   homogeneous u = y - q, u(0) = u0, u'(0) = v0 (eqs. C.4, C.6, C.7):
 *     u(s)  = u0 EC(s) + (v0 + sig u0) ES(s)
 *     u'(s) = v0 (EC - sig ES) - w^2 u0 ES,          sig = zeta w,
 *   with EC = e^{-sig s} C, ES = e^{-sig s} S and C, S = cos(wd s),
 *   sin(wd s)/wd (zeta < 1, wd = w sqrt(1 - zeta^2)); 1, s (zeta = 1);
 *   cosh(b s), sinh(b s)/b (zeta > 1, b = w sqrt(zeta^2 - 1), evaluated as
 *   e^{r1 s} (1 + e^{-2bs})/2 and e^{r1 s} (-expm1(-2bs))/(2b), r1 =
 *   -w^2/(sig + b), so that neither large zeta nor zeta -> 1 cancels).
 * The state (y, y') is continuous across pieces, also across jumps of T.
 *
 * Peak.  Pass 1 carries the state through all pieces and takes |y| at
 * their ends and the exact extrema of the free response after the curve:
 * zeta < 1: u = e^{-sig s} R cos(wd s - phi) has extrema at wd s - phi =
 * k pi - asin(zeta), half a damped period apart and decaying, so the first
 * two after the end hold the largest |y| (one of them has u of the sign of
 * the final level); zeta >= 1: at most one zero of u', in closed form
 * (s = 1/kappa, resp. atanh(b/kappa)/b, kappa = sig + w^2 u0 / v0), and
 * |y| -> |level| (reported at t = +inf when it is the supremum).  Pass 2
 * visits the pieces whose upper bound max|q| + max|u| still exceeds the best
 * peak (max|u| by the phase of u for zeta < 1, exactly for zeta >= 1) and
 * finds their interior extrema: y' is scanned at scan_per_period points per
 * natural period (eq. 10.14 asks for 10; at least 8 per piece), each sign
 * change is refined with gsl_root_fsolver_brent and y is evaluated there
 * (Appendix C's "zero velocity iteration").  The scan points themselves
 * are candidates too, so a pair of zeros inside one scan step can only lose
 * an extremum lower than the true one by O((w ds)^3).
 *
 * Conditioning: a cubic piece much shorter than the natural period loses
 * about log10(1/(w h)^2) digits to the cancellation of q and u.
 */
#include "analysis/tsti.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#define TSTI_PI 3.14159265358979323846
#define BISECT_REL 1e-10 /* fs_tsti_crossing: relative width in w_n      */
#define BISECT_MAX 200
#define CHUNK_PERIODS 2  /* long pieces are refined in chunks this long    */
#define MIN_SCAN 8       /* scan points per piece at the least           */
#define JUMP_REL 1e-9    /* T steps up by more than this x peak: a jump   */
#define TIE_REL 4e-16    /* peaks this close count as equal (best_take)  */

typedef struct {
	double t0, h;
	double p[4]; /* force units, local time s */
} piece;

struct fs_tsti {
	piece *pc;
	size_t n;
	double t_end;     /* T = level_end for t >= t_end                  */
	double level_end;
	double peak, slope_max;
	double zeta, rated; /* rated 0: the peak                          */
	fs_tsti_options opt;
	double *y0, *v0;  /* state at each piece's start (per evaluation)  */
	gsl_root_fsolver *rs;
};

enum { OSC_UNDER, OSC_CRIT, OSC_OVER };

typedef struct {
	int kind;
	double w, w2, sig, zeta;
	double wd; /* under: damped frequency; over: b = w sqrt(zeta^2 - 1) */
	double r1; /* over: the slow root -w^2 / (sig + b)                  */
	double chi; /* under: asin(zeta), the lead of u's extrema           */
} osc;

/* The solution on one piece: particular cubic q and homogeneous u(0), u'(0). */
typedef struct {
	const osc *o;
	double q[4];
	double u0, v0;
} psol;

/* Best |y| so far and where. */
typedef struct {
	double y, t;
} best_t;

/* ------------------------------------------------------------------------ */
/* Options, creation                                                        */

void fs_tsti_options_default(fs_tsti_options *opt)
{
	*opt = (fs_tsti_options){
		.scan_per_period = 24,
		.xtol_rel = 1e-14,
		.max_iter = 100,
		.prune_rel = 1e-12,
	};
}

static double poly(const double c[4], double s)
{
	return c[0] + s * (c[1] + s * (c[2] + s * c[3]));
}

static double dpoly(const double c[4], double s)
{
	return c[1] + s * (2 * c[2] + s * 3 * c[3]);
}

/* Cubic through v[k] at s = k h / 3 (Newton forward differences in 3s/h). */
static void cubic_fit(const double v[4], double h, double p[4])
{
	double d1 = v[1] - v[0];
	double d2 = v[2] - 2 * v[1] + v[0];
	double d3 = v[3] - 3 * v[2] + 3 * v[1] - v[0];
	double k = 3 / h;
	p[0] = v[0];
	p[1] = (d1 - d2 / 2 + d3 / 3) * k;
	p[2] = (d2 / 2 - d3 / 2) * k * k;
	p[3] = d3 / 6 * k * k * k;
}

static void table_pieces(fs_tsti *ts, const fs_thrust *th, const double *kt,
			 const double *kf, fs_interp ip)
{
	for (size_t i = 0; i < ts->n; i++) {
		piece *c = &ts->pc[i];
		c->t0 = kt[i];
		c->h = kt[i + 1] - kt[i];
		memset(c->p, 0, sizeof c->p);
		if (ip == FS_INTERP_STEFFEN) {
			double v[4] = { kf[i], fs_thrust_eval(th, c->t0 + c->h / 3),
					fs_thrust_eval(th, c->t0 + 2 * c->h / 3),
					kf[i + 1] };
			cubic_fit(v, c->h, c->p);
		} else {
			c->p[0] = kf[i];
			c->p[1] = (kf[i + 1] - kf[i]) / c->h;
		}
	}
}

/* Shapes are linear between breakpoints (thrust.h, Figure 7-4). */
static void shape_pieces(fs_tsti *ts, const fs_thrust *th, const double *bp)
{
	for (size_t i = 0; i < ts->n; i++) {
		piece *c = &ts->pc[i];
		c->t0 = bp[i];
		c->h = bp[i + 1] - bp[i];
		memset(c->p, 0, sizeof c->p);
		c->p[0] = fs_thrust_eval(th, c->t0);
		c->p[1] = (fs_thrust_eval(th, c->t0 + c->h / 2) - c->p[0]) /
			  (c->h / 2);
	}
}

/* max dT/dt over a piece. */
static double piece_slope(const piece *c)
{
	double m = fmax(dpoly(c->p, 0), dpoly(c->p, c->h));
	if (c->p[3] != 0) {
		double s = -c->p[2] / (3 * c->p[3]);
		if (s > 0 && s < c->h)
			m = fmax(m, dpoly(c->p, s));
	}
	return m;
}

static void find_slope(fs_tsti *ts)
{
	double prev = 0, m = 0, tol = JUMP_REL * ts->peak;
	for (size_t i = 0; i < ts->n; i++) {
		const piece *c = &ts->pc[i];
		if (c->p[0] > prev + tol)
			m = INFINITY; /* a jump up */
		m = fmax(m, piece_slope(c));
		prev = poly(c->p, c->h);
	}
	if (ts->level_end > prev + tol)
		m = INFINITY;
	ts->slope_max = m;
}

static fs_status build_pieces(fs_tsti *ts, const fs_thrust *th)
{
	const double *kt, *kf, *bp;
	fs_interp ip;
	size_t nk = fs_thrust_knots(th, &kt, &kf, &ip);
	size_t nb = nk ? nk : fs_thrust_breakpoints(th, &bp);
	ts->n = nb > 1 ? nb - 1 : 0;
	ts->pc = calloc(ts->n ? ts->n : 1, sizeof *ts->pc);
	ts->y0 = calloc(2 * (ts->n ? ts->n : 1), sizeof *ts->y0);
	if (!ts->pc || !ts->y0)
		return FS_ERR_NOMEM;
	ts->v0 = ts->y0 + (ts->n ? ts->n : 1);
	if (nk)
		table_pieces(ts, th, kt, kf, ip);
	else
		shape_pieces(ts, th, bp);
	ts->t_end = nb ? (nk ? kt[nk - 1] : bp[nb - 1]) : 0;
	ts->level_end = nb ? fs_thrust_eval(th, ts->t_end) : 0;
	find_slope(ts);
	return FS_OK;
}

fs_status fs_tsti_create(const fs_thrust *th, fs_tsti **out, fs_error *err)
{
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no output pointer");
	*out = NULL;
	if (!th)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no thrust curve");
	double peak = fs_thrust_peak(th);
	if (!isfinite(peak) || peak < 0)
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: thrust peak %g is not a finite force >= 0",
				    peak);
	fs_tsti *ts = calloc(1, sizeof *ts);
	if (!ts)
		return fs_error_set(err, FS_ERR_NOMEM, "tsti: out of memory");
	ts->peak = peak;
	fs_tsti_options_default(&ts->opt);
	ts->rs = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (!ts->rs || build_pieces(ts, th)) {
		fs_tsti_free(&ts);
		return fs_error_set(err, FS_ERR_NOMEM, "tsti: out of memory");
	}
	*out = ts;
	return FS_OK;
}

void fs_tsti_free(fs_tsti **ts)
{
	if (!ts || !*ts)
		return;
	if ((*ts)->rs)
		gsl_root_fsolver_free((*ts)->rs);
	free((*ts)->pc);
	free((*ts)->y0); /* one block with v0 */
	free(*ts);
	*ts = NULL;
}

fs_status fs_tsti_set_zeta(fs_tsti *ts, double zeta, fs_error *err)
{
	if (!ts)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no object");
	if (!(isfinite(zeta) && zeta >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: zeta = %g: the damping ratio must be finite "
				    "and >= 0", zeta);
	ts->zeta = zeta;
	return FS_OK;
}

fs_status fs_tsti_set_rated(fs_tsti *ts, double t_rated, fs_error *err)
{
	if (!ts)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no object");
	if (!(isfinite(t_rated) && t_rated >= 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: rated thrust %g must be finite and > 0 "
				    "(0 = the curve's peak)", t_rated);
	ts->rated = t_rated;
	return FS_OK;
}

fs_status fs_tsti_set_options(fs_tsti *ts, const fs_tsti_options *o,
			      fs_error *err)
{
	if (!ts || !o)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no object or options");
	if (!(o->scan_per_period >= 2 && o->scan_per_period <= 1e6))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: scan_per_period = %g must be in [2, 1e6]",
				    o->scan_per_period);
	if (!(o->xtol_rel > 0 && o->xtol_rel < 1) || o->max_iter < 1 ||
	    !(o->prune_rel >= 0 && o->prune_rel < 1))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: need 0 < xtol_rel < 1, max_iter >= 1 and "
				    "0 <= prune_rel < 1");
	ts->opt = *o;
	return FS_OK;
}

double fs_tsti_peak(const fs_tsti *ts)
{
	return ts ? ts->peak : NAN;
}

double fs_tsti_max_slope(const fs_tsti *ts)
{
	return ts ? ts->slope_max : NAN;
}

double fs_tsti_rated(const fs_tsti *ts)
{
	return ts ? (ts->rated > 0 ? ts->rated : ts->peak) : NAN;
}

/* ------------------------------------------------------------------------ */
/* The oscillator                                                           */

static void osc_init(osc *o, double w, double zeta)
{
	*o = (osc){ .w = w, .w2 = w * w, .sig = zeta * w, .zeta = zeta };
	if (zeta < 1) {
		o->kind = OSC_UNDER;
		o->wd = w * sqrt((1 - zeta) * (1 + zeta));
		o->chi = asin(zeta);
	} else if (zeta == 1) {
		o->kind = OSC_CRIT;
	} else {
		o->kind = OSC_OVER;
		o->wd = w * sqrt((zeta - 1) * (zeta + 1));
		o->r1 = -o->w2 / (o->sig + o->wd);
	}
}

/* e^{-sig s} C(s) and e^{-sig s} S(s). */
static void basis(const osc *o, double s, double *ec, double *es)
{
	switch (o->kind) {
	case OSC_UNDER: {
		double e = o->sig > 0 ? exp(-o->sig * s) : 1.0;
		double x = o->wd * s;
		*ec = e * cos(x);
		*es = e * sin(x) / o->wd;
		return;
	}
	case OSC_CRIT: {
		double e = exp(-o->w * s);
		*ec = e;
		*es = e * s;
		return;
	}
	default: {
		double e1 = exp(o->r1 * s), m = expm1(-2 * o->wd * s);
		*ec = 0.5 * e1 * (2 + m);
		*es = e1 * (-m) / (2 * o->wd);
		return;
	}
	}
}

/* Particular cubic of eq. 10.5 for the piece P (already / T_rated). */
static void particular(const osc *o, const double P[4], double q[4])
{
	double c = 2 * o->zeta / o->w, iw2 = 1 / o->w2;
	q[3] = P[3];
	q[2] = P[2] - 3 * c * q[3];
	q[1] = P[1] - 2 * c * q[2] - 6 * iw2 * q[3];
	q[0] = P[0] - c * q[1] - 2 * iw2 * q[2];
}

static void psol_init(psol *ps, const osc *o, const piece *c, double norm,
		      double y, double v)
{
	double P[4] = { c->p[0] * norm, c->p[1] * norm, c->p[2] * norm,
			c->p[3] * norm };
	ps->o = o;
	particular(o, P, ps->q);
	ps->u0 = y - ps->q[0];
	ps->v0 = v - ps->q[1];
}

static double u_at(const psol *ps, double ec, double es)
{
	return ps->u0 * ec + (ps->v0 + ps->o->sig * ps->u0) * es;
}

static double du_at(const psol *ps, double ec, double es)
{
	return ps->v0 * (ec - ps->o->sig * es) - ps->o->w2 * ps->u0 * es;
}

static void state_at(const psol *ps, double s, double *y, double *v)
{
	double ec, es;
	basis(ps->o, s, &ec, &es);
	*y = poly(ps->q, s) + u_at(ps, ec, es);
	if (v)
		*v = dpoly(ps->q, s) + du_at(ps, ec, es);
}

static double vel_fn(double s, void *par)
{
	const psol *ps = par;
	double ec, es;
	basis(ps->o, s, &ec, &es);
	return dpoly(ps->q, s) + du_at(ps, ec, es);
}

/* Keeps the larger |y|; of peaks equal to rounding (a plateau's repeated
 * maxima) the earliest. */
static void best_take(best_t *b, double y, double t)
{
	double a = fabs(y), tie = TIE_REL * b->y;
	if (a > b->y + tie || (a >= b->y - tie && t < b->t)) {
		b->y = fmax(a, b->y);
		b->t = t;
	}
}

/* zeta >= 1: the one s > 0 where u' = 0, if any (eq. C.5 set to zero). */
static int nonosc_extremum(const osc *o, double u0, double v0, double *s)
{
	if (v0 == 0)
		return 0;
	double kappa = o->sig + o->w2 * u0 / v0;
	if (o->kind == OSC_CRIT) {
		*s = 1 / kappa;
		return kappa > 0;
	}
	if (!(kappa > o->wd))
		return 0;
	*s = atanh(o->wd / kappa) / o->wd;
	return 1;
}

/* zeta < 1: amplitude R and phase phi of u = e^{-sig s} R cos(wd s - phi). */
static double amp_phase(const osc *o, double u0, double v0, double *phi)
{
	double a = u0, b = (v0 + o->sig * u0) / o->wd;
	if (phi)
		*phi = atan2(b, a);
	return sqrt(a * a + b * b);
}

/* zeta < 1: the first extremum of u at s >= 0 (wd s - phi = k pi - chi). */
static double first_extremum(const osc *o, double phi)
{
	double k = ceil((o->chi - phi) / TSTI_PI);
	return fmax(0, (k * TSTI_PI - o->chi + phi) / o->wd);
}

/* Free response about the final level L after the curve (zeta any). */
static void free_response(const osc *o, double L, double t_end, double y,
			  double v, best_t *b)
{
	piece c = { .t0 = t_end, .h = INFINITY, .p = { L, 0, 0, 0 } };
	psol ps;
	psol_init(&ps, o, &c, 1.0, y, v);
	double s, yy;
	if (o->kind == OSC_UNDER) {
		double phi;
		if (amp_phase(o, ps.u0, ps.v0, &phi) == 0)
			return; /* at rest on L: y itself is the candidate */
		s = first_extremum(o, phi);
		for (int k = 0; k < 2; k++, s += TSTI_PI / o->wd) {
			state_at(&ps, s, &yy, NULL);
			best_take(b, yy, t_end + s);
		}
		return;
	}
	if (nonosc_extremum(o, ps.u0, ps.v0, &s)) {
		state_at(&ps, s, &yy, NULL);
		best_take(b, yy, t_end + s);
	}
	if (fabs(L) > b->y) { /* approached, never reached */
		b->y = fabs(L);
		b->t = INFINITY;
	}
}

/* ------------------------------------------------------------------------ */
/* Bounds and refinement on one piece                                       */

/* max |q| on [0, h]. */
static double max_abs_q(const double q[4], double h)
{
	double m = fmax(fabs(q[0]), fabs(poly(q, h)));
	double a = 3 * q[3], bb = 2 * q[2], cc = q[1];
	if (a == 0) {
		if (bb != 0 && -cc / bb > 0 && -cc / bb < h)
			m = fmax(m, fabs(poly(q, -cc / bb)));
		return m;
	}
	double disc = bb * bb - 4 * a * cc;
	if (disc < 0)
		return m;
	double r = -0.5 * (bb + copysign(sqrt(disc), bb));
	double s[2] = { r / a, r != 0 ? cc / r : 0 };
	for (int k = 0; k < 2; k++)
		if (s[k] > 0 && s[k] < h)
			m = fmax(m, fabs(poly(q, s[k])));
	return m;
}

/* Upper bound of max |u| on [0, h]; u_h = u(h). */
static double max_abs_u(const psol *ps, double h, double u_h)
{
	const osc *o = ps->o;
	double m = fmax(fabs(ps->u0), fabs(u_h));
	if (o->kind == OSC_UNDER) {
		double phi, R = amp_phase(o, ps->u0, ps->v0, &phi);
		double s = first_extremum(o, phi);
		return s <= h ? R : m;
	}
	double s, yy;
	if (nonosc_extremum(o, ps->u0, ps->v0, &s) && s < h) {
		double ec, es;
		basis(o, s, &ec, &es);
		yy = u_at(ps, ec, es);
		m = fmax(m, fabs(yy));
	}
	return m;
}

static double brent(fs_tsti *ts, psol *ps, double a, double b, double h)
{
	gsl_function F = { vel_fn, ps };
	if (gsl_root_fsolver_set(ts->rs, &F, a, b) != GSL_SUCCESS)
		return 0.5 * (a + b);
	double r = 0.5 * (a + b);
	for (int it = 0; it < ts->opt.max_iter; it++) {
		if (gsl_root_fsolver_iterate(ts->rs) != GSL_SUCCESS)
			break;
		r = gsl_root_fsolver_root(ts->rs);
		double lo = gsl_root_fsolver_x_lower(ts->rs);
		double hi = gsl_root_fsolver_x_upper(ts->rs);
		if (gsl_root_test_interval(lo, hi, ts->opt.xtol_rel * h, 0) ==
		    GSL_SUCCESS)
			break;
	}
	return r;
}

/* Every zero of y' inside the piece: scan, then Brent (Appendix C). */
static void refine_piece(fs_tsti *ts, psol *ps, const piece *c, best_t *b)
{
	double per = ps->o->w * c->h / (2 * TSTI_PI);
	double nd = ceil(per * ts->opt.scan_per_period);
	size_t n = nd > MIN_SCAN ? (size_t)nd : MIN_SCAN;
	double s_prev = 0, v_prev = vel_fn(0, ps);
	for (size_t j = 1; j <= n; j++) {
		double s = j == n ? c->h : c->h * (double)j / (double)n;
		double y, v;
		state_at(ps, s, &y, &v);
		best_take(b, y, c->t0 + s);
		if ((v_prev < 0 && v > 0) || (v_prev > 0 && v < 0)) {
			double r = brent(ts, ps, s_prev, s, c->h);
			state_at(ps, r, &y, NULL);
			best_take(b, y, c->t0 + r);
		}
		s_prev = s;
		v_prev = v;
	}
}

/* A piece of constant thrust: y's extrema are u's, in closed form (the
 * first two hold the largest |y|, as after the curve). */
static void constant_piece(const psol *ps, const piece *c, best_t *b)
{
	const osc *o = ps->o;
	double s, y;
	if (o->kind == OSC_UNDER) {
		double phi;
		if (amp_phase(o, ps->u0, ps->v0, &phi) == 0)
			return;
		s = first_extremum(o, phi);
		for (int k = 0; k < 2 && s < c->h; k++, s += TSTI_PI / o->wd) {
			state_at(ps, s, &y, NULL);
			best_take(b, y, c->t0 + s);
		}
	} else if (nonosc_extremum(o, ps->u0, ps->v0, &s) && s < c->h) {
		state_at(ps, s, &y, NULL);
		best_take(b, y, c->t0 + s);
	}
}

/* Upper bound of |y| on the piece (cheap first for zeta < 1); -1 when the
 * cheap one already stays under thresh. */
static double piece_bound(const psol *ps, const piece *c, double y_h,
			  double thresh)
{
	double mq = max_abs_q(ps->q, c->h);
	if (ps->o->kind == OSC_UNDER &&
	    mq + amp_phase(ps->o, ps->u0, ps->v0, NULL) <= thresh)
		return -1;
	return mq + max_abs_u(ps, c->h, y_h - poly(ps->q, c->h));
}

/* Chunk k of length L of piece c (solution ps): the sub-piece, its start
 * state and end displacement. */
static void chunk(const psol *ps, const piece *c, double norm, size_t k,
		  double L, piece *sub, psol *sps, double *y_end)
{
	double s = L * (double)k, y, v;
	const double *p = c->p;
	sub->t0 = c->t0 + s;
	sub->h = L;
	sub->p[0] = poly(p, s);
	sub->p[1] = dpoly(p, s);
	sub->p[2] = p[2] + 3 * p[3] * s;
	sub->p[3] = p[3];
	state_at(ps, s, &y, &v);
	psol_init(sps, ps->o, sub, norm, y, v);
	state_at(ps, s + L, y_end, NULL);
}

/* A piece of many periods: cut into chunks of CHUNK_PERIODS, refine the one
 * of the highest bound first, then those whose bound still beats it. */
static void long_piece(fs_tsti *ts, const psol *ps, const piece *c,
		       double norm, double periods, best_t *b)
{
	size_t n = (size_t)ceil(periods / CHUNK_PERIODS), k_max = 0;
	double L = c->h / (double)n, ub_max = -1, ye;
	piece sub;
	psol sps;
	for (size_t k = 0; k < n; k++) {
		chunk(ps, c, norm, k, L, &sub, &sps, &ye);
		double ub = piece_bound(&sps, &sub, ye, -1);
		if (ub > ub_max)
			ub_max = ub, k_max = k;
	}
	chunk(ps, c, norm, k_max, L, &sub, &sps, &ye);
	refine_piece(ts, &sps, &sub, b);
	for (size_t k = 0; k < n; k++) {
		if (k == k_max)
			continue;
		chunk(ps, c, norm, k, L, &sub, &sps, &ye);
		if (piece_bound(&sps, &sub, ye, b->y * (1 + ts->opt.prune_rel)) >
		    b->y * (1 + ts->opt.prune_rel))
			refine_piece(ts, &sps, &sub, b);
	}
}

/* zeta < 1: true when y' keeps one sign on the piece, so that its extrema
 * are its ends: y' departs from the line through its end values by at most
 * h^2/8 max|y'''|, and |u'''| <= R w^3 (each derivative of e^{-sig s}
 * cos(wd s - phi) scales its amplitude by w). */
static int monotone_piece(const psol *ps, const piece *c, double v0,
			  double v_h)
{
	if (ps->o->kind != OSC_UNDER || (v0 > 0) != (v_h > 0) || v0 == 0 ||
	    v_h == 0)
		return 0;
	const osc *o = ps->o;
	double m3 = 6 * fabs(ps->q[3]) +
		    amp_phase(o, ps->u0, ps->v0, NULL) * o->w2 * o->w;
	return fmin(fabs(v0), fabs(v_h)) > c->h * c->h / 8 * m3;
}

/* Pass 2 on piece i: skip it if its bound cannot beat the best. */
static void visit_piece(fs_tsti *ts, const osc *o, double norm, size_t i,
			double y_h, double v_h, best_t *b)
{
	const piece *c = &ts->pc[i];
	double thresh = b->y * (1 + ts->opt.prune_rel);
	psol ps;
	psol_init(&ps, o, c, norm, ts->y0[i], ts->v0[i]);
	if (monotone_piece(&ps, c, ts->v0[i], v_h) ||
	    piece_bound(&ps, c, y_h, thresh) <= thresh)
		return;
	if (ps.q[1] == 0 && ps.q[2] == 0 && ps.q[3] == 0) {
		constant_piece(&ps, c, b);
		return;
	}
	double periods = o->w * c->h / (2 * TSTI_PI);
	if (periods > 2 * CHUNK_PERIODS)
		long_piece(ts, &ps, c, norm, periods, b);
	else
		refine_piece(ts, &ps, c, b);
}

/* ------------------------------------------------------------------------ */
/* Evaluation                                                               */

fs_status fs_tsti_eval(fs_tsti *ts, double wn, double *tsti, double *t_peak,
		       fs_error *err)
{
	if (!ts || !tsti)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no object or output");
	if (!(isfinite(wn) && wn > 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: natural frequency %g rad/s must be finite "
				    "and > 0", wn);
	double rated = fs_tsti_rated(ts);
	if (!(rated > 0))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: rated thrust is 0 (the curve's peak is 0); "
				    "set a rated thrust > 0");
	double norm = 1 / rated;
	osc o;
	osc_init(&o, wn, ts->zeta);
	best_t b = { 0, ts->n ? ts->pc[0].t0 : ts->t_end };
	double y = 0, v = 0;
	for (size_t i = 0; i < ts->n; i++) { /* pass 1: states, ends */
		const piece *c = &ts->pc[i];
		psol ps;
		ts->y0[i] = y;
		ts->v0[i] = v;
		psol_init(&ps, &o, c, norm, y, v);
		state_at(&ps, c->h, &y, &v);
		best_take(&b, y, c->t0 + c->h);
	}
	free_response(&o, ts->level_end * norm, ts->t_end, y, v, &b);
	fs_gsl_errors_off();
	for (size_t i = 0; i < ts->n; i++) /* pass 2: interiors */
		visit_piece(ts, &o, norm, i, i + 1 < ts->n ? ts->y0[i + 1] : y,
			    i + 1 < ts->n ? ts->v0[i + 1] : v, &b);
	*tsti = b.y;
	if (t_peak)
		*t_peak = b.t;
	return FS_OK;
}

fs_status fs_tsti_compute(const fs_thrust *th, double zeta, double t_rated,
			  const double *wn, size_t n, double *tsti_out,
			  double *t_peak_out, fs_error *err)
{
	if (n > 0 && (!wn || !tsti_out))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: no frequency or output array");
	fs_tsti *ts = NULL;
	fs_status st = fs_tsti_create(th, &ts, err);
	if (!st)
		st = fs_tsti_set_zeta(ts, zeta, err);
	if (!st)
		st = fs_tsti_set_rated(ts, t_rated, err);
	for (size_t i = 0; !st && i < n; i++)
		st = fs_tsti_eval(ts, wn[i], &tsti_out[i],
				  t_peak_out ? &t_peak_out[i] : NULL, err);
	fs_tsti_free(&ts);
	return st;
}

/* ------------------------------------------------------------------------ */
/* Band, eq. 10.13, error budget                                            */

static fs_status check_grid(const double *wn, const double *tsti, size_t n,
			    fs_error *err)
{
	if (n == 0 || !wn || !tsti)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: empty frequency grid");
	for (size_t i = 0; i < n; i++) {
		if (!(isfinite(wn[i]) && wn[i] > 0) || !isfinite(tsti[i]))
			return fs_error_set(err, FS_ERR_INPUT,
					    "tsti: grid point %zu (w_n %g, TSTI %g) is "
					    "not finite and positive", i, wn[i],
					    tsti[i]);
		if (i > 0 && !(wn[i] > wn[i - 1]))
			return fs_error_set(err, FS_ERR_INPUT,
					    "tsti: grid w_n[%zu] = %g is not above "
					    "w_n[%zu] = %g (need ascending)", i,
					    wn[i], i - 1, wn[i - 1]);
	}
	return FS_OK;
}

/* lo has TSTI > level, hi has TSTI <= level: bisect (geometric mean). */
static fs_status bisect(fs_tsti *ts, double lo, double hi, double level,
			double *out, fs_error *err)
{
	for (int it = 0; it < BISECT_MAX && hi - lo > BISECT_REL * hi; it++) {
		double mid = sqrt(lo * hi), y;
		fs_status st = fs_tsti_eval(ts, mid, &y, NULL, err);
		if (st)
			return st;
		if (y > level)
			lo = mid;
		else
			hi = mid;
	}
	*out = 0.5 * (lo + hi);
	return FS_OK;
}

fs_status fs_tsti_crossing(fs_tsti *ts, const double *wn, const double *tsti,
			   size_t n, double level, fs_tsti_cross *result,
			   double *wn_out, fs_error *err)
{
	if (!ts || !result || !wn_out)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no object or output");
	fs_status st = check_grid(wn, tsti, n, err);
	if (st)
		return st;
	if (isnan(level))
		return fs_error_set(err, FS_ERR_INPUT, "tsti: level is NaN");
	*wn_out = NAN;
	*result = FS_TSTI_CROSS_BELOW;
	if (tsti[n - 1] > level) {
		*result = FS_TSTI_CROSS_ABOVE;
		*wn_out = wn[n - 1];
		return FS_OK;
	}
	for (size_t i = n - 1; i-- > 0;) {
		if (tsti[i] > level) {
			*result = FS_TSTI_CROSS_FOUND;
			return bisect(ts, wn[i], wn[i + 1], level, wn_out, err);
		}
	}
	return FS_OK;
}

void fs_tsti_kroeger_band(const fs_tsti *ts, fs_tsti_eq_10_13 *out)
{
	double m = ts ? ts->slope_max : NAN;
	out->dtdt_max = m;
	out->tau_s = ts && m > 0 ? ts->peak / m : NAN;
	out->lo_hz = 1 / (10 * out->tau_s);
	out->hi_hz = 1 / out->tau_s;
}

fs_status fs_tsti_budget_check(const fs_tsti_budget *b, fs_error *err)
{
	if (!b)
		return fs_error_set(err, FS_ERR_INPUT, "tsti: no budget");
	const char *name[4] = { "eps_f", "eps_a", "eps_m", "mu" };
	double v[4] = { b->eps_f, b->eps_a, b->eps_m, b->mu };
	for (int k = 0; k < 4; k++)
		if (!(isfinite(v[k]) && v[k] >= 0))
			return fs_error_set(err, FS_ERR_INPUT,
					    "tsti: budget %s = %g must be finite and "
					    ">= 0", name[k], v[k]);
	return FS_OK;
}

double fs_tsti_eps_max(const fs_tsti_budget *b, double tsti)
{
	return b->eps_f + (tsti - 1) * (b->eps_a + b->mu * b->eps_m); /* 8.5 */
}

double fs_tsti_allowed(const fs_tsti_budget *b, double target)
{
	double k = b->eps_a + b->mu * b->eps_m;
	if (k == 0)
		return target >= b->eps_f ? INFINITY : -INFINITY;
	return 1 + (target - b->eps_f) / k;
}

fs_status fs_tsti_min_wn(fs_tsti *ts, const double *wn, const double *tsti,
			 size_t n, const fs_tsti_budget *b, double target,
			 fs_tsti_cross *result, double *wn_out, fs_error *err)
{
	fs_status st = fs_tsti_budget_check(b, err);
	if (st)
		return st;
	if (!isfinite(target))
		return fs_error_set(err, FS_ERR_INPUT,
				    "tsti: budget target %g is not finite", target);
	st = fs_tsti_crossing(ts, wn, tsti, n, fs_tsti_allowed(b, target),
			      result, wn_out, err);
	if (st)
		return st;
	if (*result == FS_TSTI_CROSS_ABOVE)
		*wn_out = NAN;
	else if (*result == FS_TSTI_CROSS_BELOW)
		*wn_out = wn[0];
	return FS_OK;
}
