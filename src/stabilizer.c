/*
 * stabilizer.c - stabilizer-damper design by the quintic of eq. 6.62 and the
 * quartic of eq. 6.54 (Chapter VI), solved with gsl_poly_complex_solve.
 */
#include "stabilizer.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_poly.h>
#include <math.h>
#include <stdlib.h>

/* Tolerance on the imaginary part when deciding that a root is real. */
#define FS_STAB_REAL_TOL 1e-9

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
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	gsl_poly_complex_workspace *w = gsl_poly_complex_workspace_alloc(n_coef);
	int rc = w ? gsl_poly_complex_solve(c, n_coef, w, z) : GSL_ENOMEM;
	gsl_poly_complex_workspace_free(w);
	gsl_set_error_handler(old);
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
	for (int i = 0; i < 4; i++) {
		out->roots_re[i] = z[2 * i];
		out->roots_im[i] = z[2 * i + 1];
	}
	return FS_OK;
}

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
	if (fabs(sk - 1.5) > 1e-12 || fabs(zeta - 1.0) > 1e-12)
		return fs_error_set(err, FS_ERR_INPUT,
			"stabilizer: the damper design is derived for sk = 1.5 "
			"and zeta = 1 (eq. 6.42); got sk = %g, zeta = %g", sk, zeta);
	fs_status s = fs_stabilizer_unit(&out->unit, err);
	if (s)
		return s;
	out->omega = omega;
	out->mvm = mvm;
	out->sk = sk;
	out->zeta = zeta;
	out->a = sqrt(3.0) * omega;                     /* eq. 6.67 */
	double b2 = out->unit.b2_over_a2 * out->a * out->a;
	out->k = b2 * mvm / sk;                          /* eq. 6.70 */
	out->ms = out->k / (out->a * out->a);            /* a^2 = K/M_s */
	out->c = 2 * zeta * out->ms * out->a;            /* C_c = 2 M_s a */
	out->fout_coef = sk * out->k;                    /* eq. 6.69 */
	return FS_OK;
}
