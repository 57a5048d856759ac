/*
 * test_loop.c - the open loop of loop.h (SADSAP, seed 001 §3.2): the exact
 * transport lag, the zero-order-hold pulse transfer function, the modified
 * z-transform of a fractional delay, the impulse sampler's star transform,
 * closed-loop poles against closed-form characteristic polynomials, and the
 * tf, zpk and state-space forms against each other.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"

#include "analysis/loop.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Round-off of a response computed through an O(n^2) solve. */
#define RESP_TOL 1e-12

static fs_loop *tf(const double *num, int nn, const double *den, int nd)
{
	fs_loop *l = NULL;
	fs_error err;
	if (fs_loop_create_tf(num, nn, den, nd, &l, &err))
		fail_msg("fs_loop_create_tf: %s", err.msg);
	return l;
}

static fs_loop *zpk(const double *z, int nz, const double *p, int np, double k)
{
	fs_loop *l = NULL;
	fs_error err;
	if (fs_loop_create_zpk(z, nz, p, np, k, &l, &err))
		fail_msg("fs_loop_create_zpk: %s", err.msg);
	return l;
}

static void sample(fs_loop *l, double ts, bool zoh, double delay)
{
	fs_error err;
	if (fs_loop_set_sampling(l, ts, zoh, &err) ||
	    fs_loop_set_delay(l, delay, &err))
		fail_msg("sampling: %s", err.msg);
}

static double complex resp(const fs_loop *l, double w)
{
	double re, im;
	fs_loop_response(l, w, &re, &im);
	return re + I * im;
}

static void assert_cclose(double complex got, double complex want, double rel,
			  double w)
{
	if (!(cabs(got - want) <= rel * cabs(want)))
		fail_msg("w = %g: L = %.15g%+.15gj, want %.15g%+.15gj", w,
			 creal(got), cimag(got), creal(want), cimag(want));
}

static const double first_order_num[] = { 1 };
static const double first_order_den[] = { 1, 1 }; /* 1/(s + 1) */

/* L(jw) = e^{-0.1 jw}/(jw + 1): |L| = 1/sqrt(1 + w^2), phase -atan w - 0.1 w
 * exactly (no Padé). */
static void continuous_delay_phase_is_minus_atan_w_minus_0_1_w(void **state)
{
	(void)state;
	fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
	fs_error err;
	assert_int_equal(fs_loop_set_delay(l, 0.1, &err), FS_OK);
	for (double w = 1e-3; w < 1e4; w *= 1.7) {
		double complex L = resp(l, w);
		assert_rel(cabs(L), 1 / sqrt(1 + w * w), RESP_TOL);
		double ph = -atan(w) - 0.1 * w;
		assert_cclose(L, cexp(I * ph) / sqrt(1 + w * w), RESP_TOL, w);
	}
	assert_false(fs_loop_is_sampled(l));
	fs_loop_free(&l);
	assert_null(l);
}

/* ZOH + 1/(s + 1): G(z) = (1 - a)/(z - a), a = e^{-T}. */
static void zoh_of_first_order_is_pulse_transfer_function(void **state)
{
	(void)state;
	const double T = 0.3, a = exp(-T);
	fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
	sample(l, T, true, 0);
	assert_true(fs_loop_is_sampled(l));
	assert_true(fs_loop_sample_period(l) == T);
	for (double w = 1e-3; w <= M_PI / T; w *= 1.3) {
		double complex z = cexp(I * w * T);
		assert_cclose(resp(l, w), (1 - a) / (z - a), RESP_TOL, w);
	}
	fs_loop_free(&l);
}

/* ZOH + 1/(s + 1) + delay D = m T + tau: x_{k+1} = a x_k + G0 u_{k-m} +
 * G1 u_{k-m-1}, G0 = 1 - e^{-(T - tau)}, G1 = e^{-(T - tau)} - e^{-T}, so
 * L(z) = z^{-m} (G0 z + G1) / (z (z - a)).  D = 0.4 T (m = 0) and 2.4 T
 * (m = 2). */
static void fractional_delay_matches_modified_z_transform(void **state)
{
	(void)state;
	const double T = 0.3, a = exp(-T), tau = 0.4 * T;
	const double g0 = 1 - exp(-(T - tau)), g1 = exp(-(T - tau)) - a;
	for (int m = 0; m <= 2; m += 2) {
		fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
		sample(l, T, true, m * T + tau);
		for (double w = 1e-3; w <= M_PI / T; w *= 1.3) {
			double complex z = cexp(I * w * T);
			double complex want = cpow(z, -m) * (g0 * z + g1) /
					      (z * (z - a));
			assert_cclose(resp(l, w), want, 1e-11, w);
		}
		fs_loop_free(&l);
	}
}

/* Impulse sampler: Z{e^{-t}} = z/(z - a); with tau = 0.4 T the modified
 * z-transform e^{-(T - tau)}/(z - a). */
/* MATLAB's c2d 'impulse': T times the star transform of g(t) = e^{-t}. */
static void impulse_sampler_is_star_transform(void **state)
{
	(void)state;
	const double T = 0.25, a = exp(-T), tau = 0.4 * T;
	fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
	sample(l, T, false, 0);
	for (double w = 1e-2; w <= M_PI / T; w *= 1.5) {
		double complex z = cexp(I * w * T);
		assert_cclose(resp(l, w), T * z / (z - a), RESP_TOL, w);
	}
	sample(l, T, false, tau);
	for (double w = 1e-2; w <= M_PI / T; w *= 1.5) {
		double complex z = cexp(I * w * T);
		assert_cclose(resp(l, w), T * exp(-(T - tau)) / (z - a), 1e-11, w);
	}
	fs_loop_free(&l);
}

/* ZOH + 1/s^2 (singular A): G(z) = T^2 (z + 1) / (2 (z - 1)^2). */
static void zoh_of_double_integrator(void **state)
{
	(void)state;
	const double T = 0.1, num[] = { 1 }, den[] = { 1, 0, 0 };
	fs_loop *l = tf(num, 1, den, 3);
	sample(l, T, true, 0);
	for (double w = 1e-2; w <= M_PI / T; w *= 1.4) {
		double complex z = cexp(I * w * T);
		assert_cclose(resp(l, w), T * T * (z + 1) / (2 * (z - 1) * (z - 1)),
			      1e-10, w);
	}
	fs_loop_free(&l);
}

static int by_re_im(const void *pa, const void *pb)
{
	const double *a = pa, *b = pb;
	if (a[0] != b[0])
		return a[0] < b[0] ? -1 : 1;
	return (a[1] > b[1]) - (a[1] < b[1]);
}

/* Sorted poles compared with want (pairs), absolute tol. */
static void assert_roots(double *p, size_t n, const double *want, size_t nw,
			 double tol)
{
	assert_int_equal(n, nw);
	double *w = malloc(2 * nw * sizeof *w);
	memcpy(w, want, 2 * nw * sizeof *w);
	qsort(p, n, 2 * sizeof *p, by_re_im);
	qsort(w, nw, 2 * sizeof *w, by_re_im);
	for (size_t i = 0; i < n; i++)
		if (!(hypot(p[2 * i] - w[2 * i], p[2 * i + 1] - w[2 * i + 1]) <= tol))
			fail_msg("root %zu = %.12g%+.12gj, want %.12g%+.12gj", i,
				 p[2 * i], p[2 * i + 1], w[2 * i], w[2 * i + 1]);
	free(w);
}

/* 24/((s+1)(s+2)(s+3)): closed loop s^3 + 6 s^2 + 11 s + 30
 * = (s + 5)(s^2 + s + 6). */
static void closed_loop_poles_of_24_over_s1_s2_s3(void **state)
{
	(void)state;
	const double p[] = { -1, 0, -2, 0, -3, 0 };
	fs_loop *l = zpk(NULL, 0, p, 3, 24);
	double *cl;
	size_t n;
	fs_error err;
	assert_int_equal(fs_loop_closed_loop_poles(l, &cl, &n, &err), FS_OK);
	const double want[] = { -5, 0, -0.5, sqrt(23) / 2, -0.5, -sqrt(23) / 2 };
	assert_roots(cl, n, want, 3, 1e-12);
	free(cl);
	assert_int_equal(fs_loop_open_loop_poles(l, &cl, &n, &err), FS_OK);
	assert_roots(cl, n, p, 3, 1e-12);
	free(cl);
	fs_loop_free(&l);
}

/* K/(s + 1), ZOH, D = 0.4 T: the closed loop z (z - a) + K (G0 z + G1) =
 * z^2 + (K G0 - a) z + K G1, the delayed input being a state. */
static void sampled_closed_loop_with_fractional_delay(void **state)
{
	(void)state;
	const double T = 0.3, K = 3, a = exp(-T), tau = 0.4 * T;
	const double g0 = 1 - exp(-(T - tau)), g1 = exp(-(T - tau)) - a;
	fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
	sample(l, T, true, tau);
	fs_error err;
	assert_int_equal(fs_loop_set_gain(l, K, &err), FS_OK);
	double *cl;
	size_t n;
	assert_int_equal(fs_loop_closed_loop_poles(l, &cl, &n, &err), FS_OK);
	double b = K * g0 - a, c = K * g1, disc = b * b - 4 * c;
	double want[4];
	if (disc < 0)
		want[0] = want[2] = -b / 2, want[1] = sqrt(-disc) / 2,
		want[3] = -want[1];
	else
		want[0] = (-b + sqrt(disc)) / 2, want[2] = (-b - sqrt(disc)) / 2,
		want[1] = want[3] = 0;
	assert_roots(cl, n, want, 2, 1e-12);
	free(cl);
	/* open loop: a and the delay state at 0 */
	assert_int_equal(fs_loop_open_loop_poles(l, &cl, &n, &err), FS_OK);
	const double ol[] = { a, 0, 0, 0 };
	assert_roots(cl, n, ol, 2, 1e-12);
	free(cl);
	fs_loop_free(&l);
}

static void continuous_loop_with_lag_has_no_finite_closed_loop_poles(void **s)
{
	(void)s;
	fs_loop *l = tf(first_order_num, 1, first_order_den, 2);
	fs_error err;
	assert_int_equal(fs_loop_set_delay(l, 0.1, &err), FS_OK);
	double *cl = (double *)&err;
	size_t n = 7;
	assert_int_equal(fs_loop_closed_loop_poles(l, &cl, &n, &err), FS_ERR_INPUT);
	assert_null(cl);
	assert_int_equal(n, 0);
	assert_non_null(strstr(err.msg, "sample it"));
	fs_loop_free(&l);
}

/* (s + 2)(s^2 + 2 s + 5) / ((s + 1)(s + 3)(s^2 + 0.4 s + 4)) as tf, zpk and
 * a state space in observable form: one response. */
static void tf_zpk_and_ss_forms_agree(void **state)
{
	(void)state;
	const double z[] = { -2, 0, -1, 2, -1, -2 };
	const double p[] = { -1, 0, -3, 0, -0.2, sqrt(3.96), -0.2, -sqrt(3.96) };
	/* num = s^3 + 4 s^2 + 9 s + 10; den = (s^2 + 4 s + 3)(s^2 + 0.4 s + 4) */
	const double num[] = { 1, 4, 9, 10 };
	const double den[] = { 1, 4.4, 8.6, 17.2, 12 };
	/* observable canonical form of num/den (strictly proper) */
	const double A[] = { -4.4, 1, 0, 0, -8.6, 0, 1, 0, -17.2, 0, 0, 1,
			     -12, 0, 0, 0 };
	const double B[] = { 1, 4, 9, 10 }, C[] = { 1, 0, 0, 0 };
	fs_loop *a = tf(num, 4, den, 5), *b = zpk(z, 3, p, 4, 1), *c = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_ss(4, A, B, C, 0, &c, &err), FS_OK);
	for (double w = 1e-3; w < 1e3; w *= 1.9) {
		double complex la = resp(a, w);
		assert_cclose(resp(b, w), la, 1e-12, w);
		assert_cclose(resp(c, w), la, 1e-12, w);
	}
	double *zz;
	size_t n;
	assert_int_equal(fs_loop_zeros(a, &zz, &n, &err), FS_OK);
	assert_roots(zz, n, z, 3, 1e-12);
	free(zz);
	assert_int_equal(fs_loop_zeros(c, &zz, &n, &err), FS_OK);
	assert_roots(zz, n, z, 3, 1e-9);
	free(zz);
	fs_loop_free(&a), fs_loop_free(&b), fs_loop_free(&c);
}

/* Order 16, roots spread over 0.1 ... 100 rad/s: the scaled companion form
 * of the expanded polynomial against the cascade of the zpk form. */
static void order16_tf_matches_zpk_over_three_decades(void **state)
{
	(void)state;
	double p[32], den[17] = { 1 }, num[1] = { 1 };
	int deg = 0;
	for (int k = 0; k < 8; k++) {
		double wn = 0.1 * pow(1000, k / 7.0), ze = 0.3;
		p[4 * k] = p[4 * k + 2] = -ze * wn;
		p[4 * k + 1] = wn * sqrt(1 - ze * ze);
		p[4 * k + 3] = -p[4 * k + 1];
		double f[3] = { 1, 2 * ze * wn, wn * wn }, t[17] = { 0 };
		for (int i = 0; i <= deg; i++)
			for (int j = 0; j < 3; j++)
				t[i + j] += den[i] * f[j];
		deg += 2;
		memcpy(den, t, sizeof t);
	}
	num[0] = den[16];
	fs_loop *a = tf(num, 1, den, 17), *b = zpk(NULL, 0, p, 16, den[16]);
	for (double w = 1e-2; w < 1e3; w *= 1.3)
		assert_cclose(resp(a, w), resp(b, w), 1e-8, w);
	fs_loop_free(&a), fs_loop_free(&b);
}

/* Numbers near DBL_MAX are refused before GSL's balance sees them (it
 * never ends on them) and before a frequency scan reaches inf rad/s: a
 * zero at 1e308, a 27-pole loop with one pole at -1e308, a denominator
 * whose companion matrix holds 2e310. */
static void overflowing_roots_and_gains_are_refused_before_gsl(void **state)
{
	(void)state;
	fs_loop *l = NULL;
	fs_error err;
	const double z[] = { 1e308, 0 }, p2[] = { -1, 0, -2, 0 };
	assert_int_equal(fs_loop_create_zpk(z, 1, p2, 2, 1, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "zero 1"));
	assert_null(l);
	double p27[54] = { 0 };
	for (int i = 0; i < 27; i++)
		p27[2 * i] = -(double)(i + 1);
	p27[52] = -1e308;
	assert_int_equal(fs_loop_create_zpk(NULL, 0, p27, 27, 1, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "pole 27"));
	const double num[] = { 1 }, den[] = { 1e-10, 3, 2e300 };
	assert_int_equal(fs_loop_create_tf(num, 1, den, 3, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "beyond"));
	/* within the bounds the same shapes build */
	const double z2[] = { 1e140, 0 };
	l = zpk(z2, 1, p2, 2, 1);
	fs_loop_free(&l);
}

static void bad_input_is_fs_err_input_with_message(void **state)
{
	(void)state;
	fs_loop *l = NULL;
	fs_error err;
	const double num[] = { 1, 0, 0 }, den[] = { 1, 1 };
	assert_int_equal(fs_loop_create_tf(num, 3, den, 2, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "improper"));
	assert_null(l);
	const double zero[] = { 0, 0 };
	assert_int_equal(fs_loop_create_tf(num, 1, zero, 2, &l, &err), FS_ERR_INPUT);
	const double nanc[] = { 1, NAN };
	assert_int_equal(fs_loop_create_tf(num, 1, nanc, 2, &l, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "den[1]"));
	const double lone[] = { -1, 2, -1, 3 }; /* -1 +- 2j listed wrongly */
	assert_int_equal(fs_loop_create_zpk(NULL, 0, lone, 2, 1, &l, &err),
			 FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "conjugate"));
	const double p1[] = { -1, 0 };
	assert_int_equal(fs_loop_create_zpk(p1, 1, NULL, 0, 1, &l, &err),
			 FS_ERR_INPUT);
	/* biproper: fine continuous and with a hold, not with an impulse
	 * sampler */
	const double bn[] = { 2, 1 };
	l = tf(bn, 2, den, 2);
	assert_int_equal(fs_loop_set_sampling(l, 0.1, false, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "strictly proper"));
	assert_false(fs_loop_is_sampled(l));
	assert_int_equal(fs_loop_set_sampling(l, 0, true, &err), FS_ERR_INPUT);
	assert_int_equal(fs_loop_set_sampling(l, 0.1, true, &err), FS_OK);
	assert_int_equal(fs_loop_set_delay(l, -1, &err), FS_ERR_INPUT);
	assert_int_equal(fs_loop_set_gain(l, INFINITY, &err), FS_ERR_INPUT);
	fs_loop_free(&l);
	fs_loop_free(&l);
	fs_loop_free(NULL);
}

/* L = a / s closes to a / (s + a): the step response is 1 - e^{-a t}
 * exactly (the closed loop's exponential, no integration error); sampled
 * with ZOH at T, L(z) = a T / (z - 1) closes to y_k = 1 - (1 - a T)^k
 * (Franklin, Powell & Workman, the ZOH equivalent of an integrator). */
static void closed_loop_step_of_an_integrator_is_first_order(void **state)
{
	(void)state;
	const double a = 3, num[] = { a }, den[] = { 1, 0 };
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_tf(num, 1, den, 2, &l, &err), FS_OK);
	double t[101], y[101];
	size_t n = 0;
	assert_int_equal(fs_loop_closed_loop_step(l, 2, 101, t, y, &n, &err), FS_OK);
	assert_int_equal(n, 101);
	for (size_t i = 0; i < n; i++) {
		assert_true(fabs(t[i] - 0.02 * (double)i) < 1e-12);
		assert_true(fabs(y[i] - (1 - exp(-a * t[i]))) < 1e-12);
	}
	const double T = 0.05;
	assert_int_equal(fs_loop_set_sampling(l, T, FS_HOLD_ZOH, &err), FS_OK);
	assert_int_equal(fs_loop_closed_loop_step(l, 1, 101, t, y, &n, &err), FS_OK);
	assert_int_equal(n, 21); /* the samples 0, T, ..., 1 s */
	for (size_t i = 0; i < n; i++) {
		assert_true(fabs(t[i] - T * (double)i) < 1e-12);
		assert_true(fabs(y[i] - (1 - pow(1 - a * T, (double)i))) < 1e-12);
	}
	fs_loop_free(&l);
	assert_int_equal(fs_loop_create_tf(num, 1, den, 2, &l, &err), FS_OK);
	assert_int_equal(fs_loop_set_delay(l, 0.1, &err), FS_OK);
	assert_int_equal(fs_loop_closed_loop_step(l, 1, 101, t, y, &n, &err), FS_ERR_INPUT);
	fs_loop_free(&l);
}

/* c2d(1 / (s (s + 1)), T, 'zoh') = (b1 z + b0) / ((z - 1)(z - e^{-T})),
 * b1 = T - 1 + e^{-T}, b0 = 1 - e^{-T} - T e^{-T}: one zero at -b0 / b1
 * (-0.9355 at T = 0.2); the continuous loop has none. */
static void closed_loop_zeros_of_a_zoh_loop_are_its_pulse_zeros(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 1, 0 }, T = 0.2;
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_tf(num, 1, den, 3, &l, &err), FS_OK);
	double *z = NULL;
	size_t nz = 9;
	assert_int_equal(fs_loop_closed_loop_zeros(l, &z, &nz, &err), FS_OK);
	assert_int_equal(nz, 0);
	free(z);
	assert_int_equal(fs_loop_set_sampling(l, T, FS_HOLD_ZOH, &err), FS_OK);
	assert_int_equal(fs_loop_closed_loop_zeros(l, &z, &nz, &err), FS_OK);
	double e = exp(-T), b1 = T - 1 + e, b0 = 1 - e - T * e;
	assert_int_equal(nz, 1);
	assert_true(fabs(z[0] + b0 / b1) < 1e-9 && fabs(z[1]) < 1e-12);
	free(z);
	fs_loop_free(&l);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(continuous_delay_phase_is_minus_atan_w_minus_0_1_w),
		cmocka_unit_test(zoh_of_first_order_is_pulse_transfer_function),
		cmocka_unit_test(fractional_delay_matches_modified_z_transform),
		cmocka_unit_test(impulse_sampler_is_star_transform),
		cmocka_unit_test(zoh_of_double_integrator),
		cmocka_unit_test(closed_loop_poles_of_24_over_s1_s2_s3),
		cmocka_unit_test(sampled_closed_loop_with_fractional_delay),
		cmocka_unit_test(continuous_loop_with_lag_has_no_finite_closed_loop_poles),
		cmocka_unit_test(tf_zpk_and_ss_forms_agree),
		cmocka_unit_test(order16_tf_matches_zpk_over_three_decades),
		cmocka_unit_test(bad_input_is_fs_err_input_with_message),
		cmocka_unit_test(overflowing_roots_and_gains_are_refused_before_gsl),
		cmocka_unit_test(closed_loop_step_of_an_integrator_is_first_order),
		cmocka_unit_test(closed_loop_zeros_of_a_zoh_loop_are_its_pulse_zeros),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
