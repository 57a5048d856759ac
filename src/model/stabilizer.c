/*
 * stabilizer.c - stabilizer-damper design (Chapter VI): the quintic of
 * eq. 6.62 and the quartic of eq. 6.54 for Kroeger's S_k = 1.5, zeta = 1;
 * the general design for any S_k > 1, zeta > 0 (beta* of eq. 6.42 by a GSL
 * minimiser, the Figure 6-7 quartic forced to roots −u ± i beta* a); the
 * energy-dissipation schemes of eqs. 6.37, 6.42, 6.48, 6.49 (Tables C-1 to
 * C-4) and the decay-rate sweep of Figure 6-18.
 */
#include "model/stabilizer.h"

#include <complex.h>
#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_poly.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Tolerance on the imaginary part when deciding that a root is real. */
#define FS_STAB_REAL_TOL 1e-9
/* The u-polynomial's roots: relative imaginary part still taken as real
 * (then Newton-polished); a double root splits by ~sqrt(eps). */
#define FS_STAB_U_REAL_TOL 1e-6
#define FS_STAB_NEWTON_STEPS 4
/* beta* < 1 for every zeta > 0, so [0, 2] brackets it; the scan is fine
 * enough for its neighbours to bracket the single maximum of 6.42. */
#define FS_STAB_BETA_MAX 2.0
#define FS_STAB_BETA_GRID 400
#define FS_STAB_MAX_ITER 200
/* Brent minimiser stop (a maximum is flat: ~sqrt(eps) is the limit) and
 * the derivative root's stop, relative. */
#define FS_STAB_MIN_RELTOL 1e-7
#define FS_STAB_ROOT_RELTOL (4 * DBL_EPSILON)
/* The design's quartic must have −u ± i beta* to this (units of a). */
#define FS_STAB_PAIR_TOL 1e-7

void fs_stab_spec_default(fs_stab_spec *s)
{
	s->kind = FS_STAB_DAMPER;
	s->enabled = true;
	s->attach = -1;
	s->omega = 20.0;
	s->sk = 1.5;
	s->zeta = 1.0;
	s->mvm = 0.0;
	s->sc = 1.0;
	s->k_ref = 0.0;
	s->c_ref = 0.0;
}

/* eq. 6.61 with a = 1: 3 b^2 = (−27u^4 + 36u^3 − 15u^2 + 12u − 2) / (3u^2) */
static double b2_of_u(double u)
{
	double num = -27 * pow(u, 4) + 36 * pow(u, 3) - 15 * u * u + 12 * u - 2;
	return num / (9 * u * u);
}

/* Roots of a real polynomial, coefficients lowest power first. */
static fs_status poly_roots(const double *c, int n_coef, double *z /* 2(n-1) */,
			    fs_error *err)
{
	fs_gsl_errors_off();
	gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(n_coef);
	int rc = w ? gsl_poly_complex_solve(c, n_coef, w, z) : GSL_ENOMEM;
	gsl_poly_complex_workspace_free(w);
	if (rc != GSL_SUCCESS)
		return fs_error_set(err, FS_ERR_SOLVER,
			"stabilizer: polynomial root finding failed (%s)",
			gsl_strerror(rc));
	return FS_OK;
}

/* The admissible real root of 6.62: real, positive, b^2 > 0, and the
 * remaining pair of 6.54 real (only one oscillation, eq. 6.66). */
static fs_status admissible_u(double *u_out, fs_error *err)
{
	const double q[6] = {-2, 14, -30, 48, -36, 9}; /* eq. 6.62 */
	double z[10];
	fs_status s = poly_roots(q, 6, z, err);
	if (s)
		return s;
	int found = 0;
	for (int i = 0; i < 5; i++) {
		double u = z[2 * i], im = z[2 * i + 1];
		if (fabs(im) > FS_STAB_REAL_TOL || u <= 0 || b2_of_u(u) <= 0)
			continue;
		*u_out = u;
		found++;
	}
	if (found != 1)
		return fs_error_set(err, FS_ERR_SOLVER,
			"stabilizer: quintic 6.62 has %d admissible roots, "
			"expected exactly 1", found);
	return FS_OK;
}

static int by_re(const void *pa, const void *pb)
{
	const double *a = pa, *b = pb;
	if (a[0] != b[0])
		return a[0] < b[0] ? -1 : 1;
	return (a[1] > b[1]) - (a[1] < b[1]);
}

fs_status fs_stabilizer_unit(fs_stab_unit *out, fs_error *err)
{
	double u = 0;
	fs_status s = admissible_u(&u, err);
	if (s)
		return s;
	double b2 = b2_of_u(u);
	/* eq. 6.54 with a = 1: r^4 + 2r^3 + (1 + b^2) r^2 + 2 b^2 r + b^2/3 */
	const double p[5] = {b2 / 3, 2 * b2, 1 + b2, 2, 1};
	double z[8];
	if ((s = poly_roots(p, 5, z, err)))
		return s;
	qsort(z, 4, 2 * sizeof(double), by_re);
	out->u_over_a = u;
	out->b2_over_a2 = b2;
	out->beta_star = 1 / sqrt(3.0); /* eq. 6.50 */
	out->sk = 1.5;
	out->zeta = 1.0;
	for (int i = 0; i < 4; i++) {
		out->roots_re[i] = z[2 * i];
		out->roots_im[i] = z[2 * i + 1];
	}
	return FS_OK;
}

/* |log10(Omega^2 M_vm)| allowed: the design's products stay normal doubles */
#define FS_STAB_MAX_LOG10 290

fs_status fs_stabilizer_design(double omega, double mvm, double sk,
			       double zeta, fs_stab_design *out, fs_error *err)
{
	if (!isfinite(omega) || omega <= 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer.omega: must be a positive frequency in rad/s "
			"(got %g)", omega);
	if (!isfinite(mvm) || mvm <= 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer.mvm: must be a positive mass (got %g)", mvm);
	fs_status s = fs_stabilizer_unit_general(sk, zeta, &out->unit, err);
	if (s)
		return s;
	out->omega = omega;
	out->mvm = mvm;
	out->sk = sk;
	out->zeta = zeta;
	out->a = omega / out->unit.beta_star;           /* eq. 6.67 */
	double b2 = out->unit.b2_over_a2 * out->a * out->a;
	out->k = b2 * mvm / sk;                          /* eq. 6.70 */
	out->ms = out->unit.b2_over_a2 * mvm / sk;       /* a^2 = K/M_s */
	out->c = 2 * zeta * out->ms * out->a;            /* C_c = 2 M_s a */
	out->fout_coef = sk * out->k;                    /* eq. 6.69 */
	/* K ~ Omega^2 M_vm: past double range the design is inf/NaN or 0 */
	const double v[] = {out->a, out->k, out->ms, out->c, out->fout_coef};
	double lg = 2 * log10(omega) + log10(mvm);
	bool bad = !(fabs(lg) <= FS_STAB_MAX_LOG10);
	for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
		bad |= !isfinite(v[i]) || !(v[i] >= DBL_MIN);
	if (bad)
			return fs_error_set(err, FS_ERR_RANGE,
				"stabilizer.omega: Omega = %g rad/s with M_vm = %g "
				"gives K = %g, outside double precision; give Omega "
				"and M_vm with Omega^2 M_vm between 1e-290 and 1e290",
				omega, mvm, out->k);
	return FS_OK;
}

/* ------------------------------------------------------------------------
 * Energy-dissipation schemes, eqs. 6.37, 6.42, 6.48, 6.49
 */

static const char *const scheme_names[FS_STAB_N_SCHEMES] = {
	"6.37", "6.42", "6.48", "6.49"
};

const char *fs_stab_scheme_name(fs_stab_scheme scheme)
{
	if ((int)scheme < 0 || scheme >= FS_STAB_N_SCHEMES)
		return "?";
	return scheme_names[scheme];
}

fs_status fs_stab_scheme_parse(const char *name, fs_stab_scheme *out,
			       fs_error *err)
{
	const char *n = name ? name : "";
	if (!strncmp(n, "eq.", 3))
		n += 3 + (n[3] == ' ');
	for (int i = 0; i < FS_STAB_N_SCHEMES; i++) {
		if (!strcmp(n, scheme_names[i])) {
			*out = (fs_stab_scheme)i;
			return FS_OK;
		}
	}
	return fs_error_set(err, FS_ERR_INPUT,
		"stabilizer scheme: '%s' is not one of 6.37, 6.42, 6.48, 6.49",
		name ? name : "(null)");
}

/* Keff/K + i omega Ceff/K = c − 1/den: eq. 6.34 (6.37, and 6.49 with
 * M_s = 0), 6.40 with 6.41 (6.42), 6.47 (6.48).  The printed quotients
 * (S_k den − 1)/den etc. are the same numbers, but this form keeps the
 * small imaginary part accurate at high beta (Tables C run to 6000). */
static void scheme_parts(fs_stab_scheme scheme, double sk, double zeta,
			 double beta, double *c, double complex *den)
{
	double complex damp = 2 * zeta * beta * I;
	switch (scheme) {
	case FS_STAB_EQ_6_37:
		*c = 1;
		*den = (sk - beta * beta) + damp;
		break;
	case FS_STAB_EQ_6_42:
		*c = sk;
		*den = (1 - beta * beta) + damp; /* eq. 6.41 */
		break;
	case FS_STAB_EQ_6_48: /* zeta = zeta*, beta = omega/omega_n* */
		*c = sk;
		*den = 1 + damp;
		break;
	default: /* FS_STAB_EQ_6_49 */
		*c = 1;
		*den = sk + damp;
		break;
	}
}

static double complex scheme_value(fs_stab_scheme scheme, double sk,
				   double zeta, double beta)
{
	double c;
	double complex den;
	scheme_parts(scheme, sk, zeta, beta, &c, &den);
	return c - 1 / den;
}

fs_status fs_stabilizer_scheme(fs_stab_scheme scheme, double sk, double zeta,
			       double beta, double *re, double *im,
			       fs_error *err)
{
	if ((int)scheme < 0 || scheme >= FS_STAB_N_SCHEMES)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer scheme: invalid scheme %d", (int)scheme);
	if (!isfinite(sk))
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer scheme: sk must be finite (got %g)", sk);
	if (!isfinite(zeta) || zeta < 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer scheme: zeta must be finite and >= 0 (got %g)",
			zeta);
	if (!isfinite(beta) || beta < 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer scheme: beta must be finite and >= 0 (got %g)",
			beta);
	double c;
	double complex den;
	scheme_parts(scheme, sk, zeta, beta, &c, &den);
	if (den == 0)
		return fs_error_set(err, FS_ERR_RANGE,
			"stabilizer scheme %s: pole at sk = %g, zeta = %g, beta = %g",
			scheme_names[scheme], sk, zeta, beta);
	double complex f = c - 1 / den;
	*re = creal(f);
	*im = cimag(f) + 0.0; /* no "-0" at beta = 0 */
	return FS_OK;
}

/* ------------------------------------------------------------------------
 * beta*: the maximum of Im(6.42) (eq. 6.50 generalised)
 */

typedef struct {
	double sk, zeta;
} sk_zeta;

static double neg_dissipation(double beta, void *p)
{
	const sk_zeta *q = p;
	return -cimag(scheme_value(FS_STAB_EQ_6_42, q->sk, q->zeta, beta));
}

/* d/dbeta Im(S_k − 1/D) = Im(D'/D^2), D' = −2 beta + 2i zeta. */
static double dissipation_slope(double beta, void *p)
{
	const sk_zeta *q = p;
	double complex d = 1 - beta * beta + 2 * q->zeta * beta * I;
	double complex dd = -2 * beta + 2 * q->zeta * I;
	return cimag(dd / (d * d));
}

static fs_status check_sk_zeta(double sk, double zeta, fs_error *err)
{
	if (!isfinite(sk) || sk <= 1)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer.sk: the damper needs a finite S_k > 1 "
			"(eq. 6.22; got %g)", sk);
	if (!isfinite(zeta) || zeta <= 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer.zeta: the damper needs a finite zeta > 0 "
			"(got %g)", zeta);
	return FS_OK;
}

/* Brent minimiser of f from the bracket lo < mid < hi; *x the minimum,
 * [*lo, *hi] the final interval. */
static int brent_min(gsl_function *f, double *lo, double mid, double *hi,
		     double reltol, double *x)
{
	gsl_min_fminimizer *m = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
	if (!m)
		return GSL_ENOMEM;
	int rc = gsl_min_fminimizer_set(m, f, mid, *lo, *hi);
	for (int it = 0; rc == GSL_SUCCESS && it < FS_STAB_MAX_ITER; it++) {
		rc = gsl_min_fminimizer_iterate(m);
		if (rc)
			break;
		*lo = gsl_min_fminimizer_x_lower(m);
		*hi = gsl_min_fminimizer_x_upper(m);
		if (gsl_min_test_interval(*lo, *hi, 0, reltol) == GSL_SUCCESS)
			break;
	}
	if (rc == GSL_SUCCESS)
		*x = gsl_min_fminimizer_x_minimum(m);
	gsl_min_fminimizer_free(m);
	return rc;
}

/* Brent root of f on [lo, hi] (a sign change), to reltol. */
static int brent_root(gsl_function *f, double lo, double hi, double reltol,
		      double *x)
{
	gsl_root_fsolver *r = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (!r)
		return GSL_ENOMEM;
	int rc = gsl_root_fsolver_set(r, f, lo, hi);
	for (int it = 0; rc == GSL_SUCCESS && it < FS_STAB_MAX_ITER; it++) {
		rc = gsl_root_fsolver_iterate(r);
		if (rc)
			break;
		lo = gsl_root_fsolver_x_lower(r);
		hi = gsl_root_fsolver_x_upper(r);
		if (gsl_root_test_interval(lo, hi, 0, reltol) == GSL_SUCCESS)
			break;
	}
	if (rc == GSL_SUCCESS)
		*x = gsl_root_fsolver_root(r);
	gsl_root_fsolver_free(r);
	return rc;
}

static int beta_star_gsl(sk_zeta *q, double *beta)
{
	gsl_function f = {neg_dissipation, q};
	int best = 1;
	double fbest = neg_dissipation(FS_STAB_BETA_MAX / FS_STAB_BETA_GRID, q);
	for (int i = 2; i < FS_STAB_BETA_GRID; i++) {
		double fi = neg_dissipation(FS_STAB_BETA_MAX * i / FS_STAB_BETA_GRID, q);
		if (fi < fbest)
			best = i, fbest = fi;
	}
	double lo0 = FS_STAB_BETA_MAX * (best - 1) / FS_STAB_BETA_GRID;
	double hi0 = FS_STAB_BETA_MAX * (best + 1) / FS_STAB_BETA_GRID;
	double lo = lo0, hi = hi0, x = 0;
	int rc = brent_min(&f, &lo, FS_STAB_BETA_MAX * best / FS_STAB_BETA_GRID,
			   &hi, FS_STAB_MIN_RELTOL, &x);
	if (rc)
		return rc;
	/* polish: the slope changes sign at the maximum */
	gsl_function g = {dissipation_slope, q};
	if (dissipation_slope(lo, q) * dissipation_slope(hi, q) >= 0)
		lo = lo0, hi = hi0;
	if (dissipation_slope(lo, q) * dissipation_slope(hi, q) >= 0) {
		*beta = x; /* slope zero at an end: x is as good as it gets */
		return GSL_SUCCESS;
	}
	return brent_root(&g, lo, hi, FS_STAB_ROOT_RELTOL, beta);
}

fs_status fs_stabilizer_beta_star(double sk, double zeta, double *beta_star,
				  fs_error *err)
{
	fs_status s = check_sk_zeta(sk, zeta, err);
	if (s)
		return s;
	sk_zeta q = {sk, zeta};
	fs_gsl_errors_off();
	int rc = beta_star_gsl(&q, beta_star);
	if (rc != GSL_SUCCESS)
		return fs_error_set(err, FS_ERR_SOLVER,
			"stabilizer: maximum of the dissipation of 6.42 not found "
			"for sk = %g, zeta = %g (%s)", sk, zeta, gsl_strerror(rc));
	return FS_OK;
}

/* ------------------------------------------------------------------------
 * The Figure 6-7 quartic and the general design
 */

/* Coefficients, lowest power first, a = 1:
 * r^4 + 2 zeta r^3 + (1 + B) r^2 + 2 zeta B r + B (1 − 1/S_k). */
static void quartic_coefs(double sk, double zeta, double b2, double p[5])
{
	p[0] = b2 * (1 - 1 / sk);
	p[1] = 2 * zeta * b2;
	p[2] = 1 + b2;
	p[3] = 2 * zeta;
	p[4] = 1;
}

fs_status fs_stabilizer_quartic_roots(double sk, double zeta,
				      double b2_over_a2, double re[4],
				      double im[4], fs_error *err)
{
	if (!isfinite(sk) || sk <= 0 || !isfinite(zeta) || zeta < 0 ||
	    !isfinite(b2_over_a2) || b2_over_a2 <= 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer quartic: need sk > 0, zeta >= 0, b2/a2 > 0 "
			"(got %g, %g, %g)", sk, zeta, b2_over_a2);
	double p[5], z[8];
	quartic_coefs(sk, zeta, b2_over_a2, p);
	fs_status s = poly_roots(p, 5, z, err);
	if (s)
		return s;
	qsort(z, 4, 2 * sizeof(double), by_re);
	for (int i = 0; i < 4; i++) {
		re[i] = z[2 * i];
		im[i] = z[2 * i + 1];
	}
	return FS_OK;
}

fs_status fs_stabilizer_decay_rate(double sk, double zeta, double b2_over_a2,
				   double *rate, fs_error *err)
{
	if (!isfinite(zeta) || zeta <= 0)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer decay rate: zeta must be > 0 (got %g)", zeta);
	double re[4], im[4];
	fs_status s = fs_stabilizer_quartic_roots(sk, zeta, b2_over_a2, re, im, err);
	if (s)
		return s;
	*rate = -re[3]; /* ascending real part: re[3] is the slowest */
	return FS_OK;
}

/* Polynomials in u with complex coefficients, lowest power first. */
static void cpoly_mul(const double complex *a, int na, const double complex *b,
		      int nb, double complex *c /* na + nb − 1 */)
{
	for (int k = 0; k < na + nb - 1; k++)
		c[k] = 0;
	for (int i = 0; i < na; i++)
		for (int j = 0; j < nb; j++)
			c[i + j] += a[i] * b[j];
}

static double complex cpoly_eval(const double complex *c, int n, double u)
{
	double complex v = 0;
	for (int k = n - 1; k >= 0; k--)
		v = v * u + c[k];
	return v;
}

/* With r = −u + i w (a = 1): G(u) = Q(r) r^2 (Q(r̄) − 1/S_k), Q(r) = r^2 +
 * 2 zeta r + 1, and Dc(u) = Q(r̄) − 1/S_k.  The quartic is Q(r)(r^2 + B) −
 * B/S_k = Q r^2 + B (Q − 1/S_k), so r is a root iff B = −G/|Dc|^2, and B is
 * real iff Im G(u) = 0: a quintic in u (leading coefficient −2w). */
typedef struct {
	double complex g[7];
	double complex dc[3];
} u_polys;

static void build_u_polys(double sk, double zeta, double w, u_polys *P)
{
	const double complex r[2] = {w * I, -1}, rb[2] = {-w * I, -1};
	double complex r2[3], rb2[3], q[3], qn[5];
	cpoly_mul(r, 2, r, 2, r2);
	cpoly_mul(rb, 2, rb, 2, rb2);
	for (int k = 0; k < 3; k++) {
		q[k] = r2[k] + (k < 2 ? 2 * zeta * r[k] : 0) + (k == 0);
		P->dc[k] = rb2[k] + (k < 2 ? 2 * zeta * rb[k] : 0)
			   + (k == 0 ? 1 - 1 / sk : 0);
	}
	cpoly_mul(q, 3, r2, 3, qn);
	cpoly_mul(qn, 5, P->dc, 3, P->g);
}

/* A candidate design: u, B and the other root pair r^2 + c1 r + c0. */
typedef struct {
	double u, b2, c1, c0, decay;
	int other_real;
} u_candidate;

static int candidate(double zeta, double w, const u_polys *P, double u,
		     u_candidate *c)
{
	if (!(u > 0))
		return 0;
	double complex dc = cpoly_eval(P->dc, 3, u);
	double den = creal(dc) * creal(dc) + cimag(dc) * cimag(dc);
	if (den == 0)
		return 0;
	double b2 = -creal(cpoly_eval(P->g, 7, u)) / den;
	if (!(b2 > 0))
		return 0;
	/* divide the quartic by r^2 + 2u r + (u^2 + w^2) (eqs. 6.55, 6.56) */
	double p = 2 * u, q = u * u + w * w;
	double c1 = 2 * zeta - p, c0 = (1 + b2) - q - p * c1;
	if (!(c1 > 0 && c0 > 0))
		return 0; /* the other pair is not stable (Routh, 2nd order) */
	double disc = c1 * c1 - 4 * c0;
	c->u = u;
	c->b2 = b2;
	c->c1 = c1;
	c->c0 = c0;
	c->other_real = disc >= 0;
	c->decay = fmin(u, disc >= 0 ? (c1 - sqrt(disc)) / 2 : c1 / 2);
	return 1;
}

/* Newton on the real quintic, from a root of gsl_poly_complex_solve. */
static double polish(const double *q, int n, double u)
{
	for (int it = 0; it < FS_STAB_NEWTON_STEPS; it++) {
		double d[2];
		gsl_poly_eval_derivs(q, n, u, d, 2);
		if (d[1] == 0)
			break;
		double next = u - d[0] / d[1];
		if (fabs(gsl_poly_eval(q, n, next)) > fabs(d[0]))
			break;
		u = next;
	}
	return u;
}

/* Better: stable other pair first, then real other pair, then decay. */
static int better(const u_candidate *a, const u_candidate *b)
{
	if (a->other_real != b->other_real)
		return a->other_real;
	return a->decay > b->decay;
}

static fs_status solve_u(double sk, double zeta, double w, u_candidate *best,
			 fs_error *err)
{
	u_polys P;
	build_u_polys(sk, zeta, w, &P);
	double q[6], z[10];
	for (int k = 0; k < 6; k++)
		q[k] = cimag(P.g[k]); /* Im of the u^6 coefficient is 0 */
	fs_status s = poly_roots(q, 6, z, err);
	if (s)
		return s;
	int found = 0;
	for (int i = 0; i < 5; i++) {
		double u = z[2 * i], ui = z[2 * i + 1];
		if (fabs(ui) > FS_STAB_U_REAL_TOL * fmax(1.0, fabs(u)))
			continue;
		u_candidate c = {0};
		if (!candidate(zeta, w, &P, polish(q, 6, u), &c))
			continue;
		if (!found++ || better(&c, best))
			*best = c;
	}
	if (!found)
		return fs_error_set(err, FS_ERR_SOLVER,
			"stabilizer: no admissible design for sk = %g, zeta = %g "
			"(no u > 0 with b^2 > 0 and a stable second root pair "
			"at beta* = %g)", sk, zeta, w);
	return FS_OK;
}

/* The numerical quartic roots must contain −u ± i w. */
static fs_status check_pair(const fs_stab_unit *un, double w, fs_error *err)
{
	int hits = 0;
	for (int i = 0; i < 4; i++)
		if (fabs(un->roots_re[i] + un->u_over_a) < FS_STAB_PAIR_TOL &&
		    fabs(fabs(un->roots_im[i]) - w) < FS_STAB_PAIR_TOL)
			hits++;
	if (hits != 2)
		return fs_error_set(err, FS_ERR_SOLVER,
			"stabilizer: the design's quartic lacks the roots "
			"-%g +/- %g i (found %d of 2)", un->u_over_a, w, hits);
	return FS_OK;
}

fs_status fs_stabilizer_unit_general(double sk, double zeta, fs_stab_unit *out,
				     fs_error *err)
{
	double w = 0;
	fs_status s = fs_stabilizer_beta_star(sk, zeta, &w, err);
	if (s)
		return s;
	u_candidate c = {0};
	if ((s = solve_u(sk, zeta, w, &c, err)))
		return s;
	fs_stab_unit un;
	un.u_over_a = c.u;
	un.b2_over_a2 = c.b2;
	un.beta_star = w;
	un.sk = sk;
	un.zeta = zeta;
	if ((s = fs_stabilizer_quartic_roots(sk, zeta, c.b2, un.roots_re,
					     un.roots_im, err)))
		return s;
	if ((s = check_pair(&un, w, err)))
		return s;
	*out = un;
	return FS_OK;
}

/* ------------------------------------------------------------------------
 * Figure 6-18: fastest decay over b^2/a^2
 */

typedef struct {
	double sk, zeta;
	int failed;
} decay_ctx;

static double neg_decay(double b2, void *p)
{
	decay_ctx *c = p;
	double rate = 0;
	if (fs_stabilizer_decay_rate(c->sk, c->zeta, b2, &rate, NULL)) {
		c->failed = 1;
		return HUGE_VAL;
	}
	return -rate;
}

fs_status fs_stabilizer_fastest_decay(double sk, double zeta, double b2_lo,
				      double b2_hi, int n_grid, double *b2_best,
				      double *rate_best, fs_error *err)
{
	if (!(isfinite(b2_lo) && isfinite(b2_hi) && b2_lo > 0 && b2_hi > b2_lo)
	    || n_grid < 3)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer decay sweep: need 0 < b2_lo < b2_hi and "
			"n_grid >= 3 (got %g, %g, %d)", b2_lo, b2_hi, n_grid);
	decay_ctx ctx = {sk, zeta, 0};
	double h = (b2_hi - b2_lo) / (n_grid - 1);
	int best = 0;
	double fbest = HUGE_VAL;
	for (int i = 0; i < n_grid; i++) {
		double fi = neg_decay(b2_lo + i * h, &ctx);
		if (ctx.failed)
			return fs_stabilizer_decay_rate(sk, zeta, b2_lo + i * h,
							&fi, err);
		if (fi < fbest)
			best = i, fbest = fi;
	}
	double x = b2_lo + best * h;
	if (best > 0 && best < n_grid - 1) {
		gsl_function f = {neg_decay, &ctx};
		double lo = x - h, hi = x + h, xm = x;
		fs_gsl_errors_off();
		int rc = brent_min(&f, &lo, x, &hi, FS_STAB_MIN_RELTOL, &xm);
		if (rc != GSL_SUCCESS || ctx.failed)
			return fs_error_set(err, FS_ERR_SOLVER,
				"stabilizer decay sweep: Brent refinement failed "
				"near b2/a2 = %g (%s)", x, gsl_strerror(rc));
		if (neg_decay(xm, &ctx) <= fbest)
			x = xm;
	}
	*b2_best = x;
	*rate_best = -neg_decay(x, &ctx);
	return FS_OK;
}
