/*
 * test_holds.c - the three sampler holds of loop.h against MATLAB's c2d
 * conventions, on the GNU Octave control margin.m example
 * 24/((s+1)(s+2)(s+3)) at T = 0.3 s.  Each hold's pulse transfer function
 * is written here in closed form from its documented definition (partial
 * fractions of G, G/s, G/s^2 and the z-transforms of 1/(s+a), 1/s, 1/s^2),
 * independently of loop.c's state-space discretisation:
 *   zoh:     H(z) = (1 - 1/z) Z{G/s}                       c2d(G,T,'zoh')
 *   foh:     H(z) = (z - 1)^2 / (T z) Z{G/s^2}             c2d(G,T,'foh')
 *   impulse: H(z) = T Z{G}                                 c2d(G,T,'impulse')
 * and its crossings are found by bisection on a fine grid.  The published
 * figures: Octave's margin.m test (zoh: GM 1.41 at 2.48 rad/s, PM 18.60 deg
 * at 2.04 rad/s, 3 digits) and the impulse GM 8.02 dB of MATLAB's
 * convention quoted in docs/units.md.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "test-util.h"

#include "analysis/loop.h"
#include "analysis/margins.h"

#define T 0.3

/* Z{1/(s + a)} = z / (z - e^{-aT}); Z{1/s} = z/(z-1); Z{1/s^2} = Tz/(z-1)^2 */
static double complex zf(double complex z, double a)
{
	return z / (z - exp(-a * T));
}

static double complex h_closed(fs_hold h, double w)
{
	double complex z = cexp(I * w * T);
	switch (h) {
	case FS_HOLD_ZOH: /* G/s = 4/s - 12/(s+1) + 12/(s+2) - 4/(s+3) */
		return (1 - 1 / z) * (4 * zf(z, 0) - 12 * zf(z, 1) +
				      12 * zf(z, 2) - 4 * zf(z, 3));
	case FS_HOLD_IMPULSE: /* G = 12/(s+1) - 24/(s+2) + 12/(s+3) */
		return T * (12 * zf(z, 1) - 24 * zf(z, 2) + 12 * zf(z, 3));
	case FS_HOLD_FOH: { /* G/s^2 = 4/s^2 - 22/3/s + 12/(s+1) - 6/(s+2) + 4/3/(s+3) */
		double complex zs = T * z / ((z - 1) * (z - 1));
		double complex g = 4 * zs - 22.0 / 3 * zf(z, 0) + 12 * zf(z, 1) -
				   6 * zf(z, 2) + 4.0 / 3 * zf(z, 3);
		return (z - 1) * (z - 1) / (T * z) * g;
	}
	default:
		return NAN;
	}
}

/* f(w) for a crossing: |H| - 1 (gain) or Im H where Re H < 0 (phase). */
static double cross_fn(fs_hold h, double w, int phase)
{
	double complex v = h_closed(h, w);
	return phase ? cimag(v) : cabs(v) - 1;
}

/* The first crossing of cross_fn in (0.01, pi/T) (phase: with Re H < 0). */
static double first_crossing(fs_hold h, int phase)
{
	const int n = 20000;
	double w0 = 0.01, w1 = M_PI / T * (1 - 1e-9);
	double a = w0, fa = cross_fn(h, a, phase);
	for (int i = 1; i <= n; i++) {
		double b = w0 + (w1 - w0) * i / n, fb = cross_fn(h, b, phase);
		if ((fa < 0) != (fb < 0) &&
		    (!phase || creal(h_closed(h, 0.5 * (a + b))) < 0)) {
			for (int k = 0; k < 200; k++) {
				double m = 0.5 * (a + b), fm = cross_fn(h, m, phase);
				if ((fm < 0) == (fa < 0))
					a = m, fa = fm;
				else
					b = m;
			}
			return 0.5 * (a + b);
		}
		a = b, fa = fb;
	}
	return NAN;
}

static void check_hold(fs_hold h, double *gm_db, double *pm_deg)
{
	const double p[] = { -1, 0, -2, 0, -3, 0 };
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_zpk(NULL, 0, p, 3, 24, &l, &err), FS_OK);
	assert_int_equal(fs_loop_set_sampling(l, T, h, &err), FS_OK);
	assert_int_equal(fs_loop_hold(l), h);
	fs_margins m;
	assert_int_equal(fs_margins_compute(l, NULL, &m, &err), FS_OK);
	double wp = first_crossing(h, 1), wg = first_crossing(h, 0);
	double gm = -20 * log10(cabs(h_closed(h, wp)));
	double pm = 180 + carg(h_closed(h, wg)) * 180 / M_PI;
	assert_true(m.n_gm >= 1 && m.n_pm == 1);
	assert_rel(m.gm[0].w_rad_s, wp, 1e-7);
	assert_true(fabs(m.gm[0].db - gm) < 1e-6);
	assert_rel(m.pm[0].w_rad_s, wg, 1e-7);
	assert_true(fabs(m.pm[0].deg - pm) < 1e-6);
	assert_true(m.closed_loop_stable);
	*gm_db = m.gm[0].db;
	*pm_deg = m.pm[0].deg;
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* Octave margin.m: GM 1.41 (2.998 dB) at 2.48 rad/s, PM 18.60 deg. */
static void zoh_matches_octave_margin_m(void **state)
{
	(void)state;
	double gm, pm;
	check_hold(FS_HOLD_ZOH, &gm, &pm);
	assert_true(fabs(pow(10, gm / 20) - 1.41) < 0.005);
	assert_true(fabs(pm - 18.60) < 0.005);
}

/* MATLAB's c2d 'impulse' (factor T): GM 8.02 dB. */
static void impulse_has_the_factor_t_gm_8_02_db(void **state)
{
	(void)state;
	double gm, pm;
	check_hold(FS_HOLD_IMPULSE, &gm, &pm);
	assert_true(fabs(gm - 8.02) < 0.005);
}

static void foh_is_the_triangle_hold(void **state)
{
	(void)state;
	double gm, pm;
	check_hold(FS_HOLD_FOH, &gm, &pm);
	/* the triangle hold's zero phase puts it near the continuous loop
	   (GM 7.96 dB, PM 35.4 deg), far above the ZOH's 3 dB */
	assert_true(gm > 7 && pm > 30);
}

static void foh_refuses_a_fractional_delay(void **state)
{
	(void)state;
	const double p[] = { -1, 0, -2, 0, -3, 0 };
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_zpk(NULL, 0, p, 3, 24, &l, &err), FS_OK);
	assert_int_equal(fs_loop_set_sampling(l, T, FS_HOLD_FOH, &err), FS_OK);
	assert_int_equal(fs_loop_set_delay(l, 0.6, &err), FS_OK);
	assert_int_equal(fs_loop_set_delay(l, 0.1, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "whole sample periods"));
	fs_hold hd;
	assert_true(fs_hold_parse("foh", &hd) && hd == FS_HOLD_FOH);
	assert_false(fs_hold_parse("tustin", &hd));
	fs_loop_free(&l);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(zoh_matches_octave_margin_m),
		cmocka_unit_test(impulse_has_the_factor_t_gm_8_02_db),
		cmocka_unit_test(foh_is_the_triangle_hold),
		cmocka_unit_test(foh_refuses_a_fractional_delay),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
