/*
 * test_routh.c - the Routh–Hurwitz array (Kroeger Appendix B; eqs. 6.18–6.24
 * and 6.54): both special cases on standard textbook polynomials, high orders
 * with roots spread over five decades, roots at s = 0, and the Appendix B
 * two-mass quartic with its conditions 6.19–6.22.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"

#include "analysis/routh.h"

/* Appendix B properties (lb-sec^2/in, lb/in, lb-sec/in). */
#define APPB_M1 (1800.0 / 386.0)
#define APPB_M2 (200.0 / 386.0)
#define APPB_K 5e5
#define APPB_C 15.0

/* The seed prints five significant digits (b^2 = 0.36625). */
#define SEED_5_DIGITS 3e-5

static fs_routh *make(const double *c, int n)
{
	fs_routh *r = NULL;
	fs_error err;
	fs_status s = fs_routh_create(c, n, &r, &err);
	if (s)
		fail_msg("fs_routh_create: %s", err.msg);
	return r;
}

/* result = p * f, both highest power first; returns the new degree. */
static int poly_mul(double *p, int np, const double *f, int nf)
{
	double tmp[64] = { 0 };
	for (int i = 0; i <= np; i++)
		for (int j = 0; j <= nf; j++)
			tmp[i + j] += p[i] * f[j];
	memcpy(p, tmp, sizeof tmp[0] * (size_t)(np + nf + 1));
	return np + nf;
}

/* Order 30: ten real roots and ten complex pairs with magnitudes spread
 * logarithmically over 1e-2 … 1e3 rad/s; pair `flip` (−1: none) is mirrored
 * into the right half plane. */
static int order30(double *p, int flip)
{
	int n = 0;
	p[0] = 1;
	for (int k = 0; k < 10; k++) {
		double f[2] = { 1, pow(10, -2 + 5.0 * k / 9) };
		n = poly_mul(p, n, f, 1);
	}
	for (int k = 0; k < 10; k++) {
		double w = pow(10, -2 + 5.0 * (k + 0.5) / 10), zeta = 0.05 + 0.07 * k;
		double f[3] = { 1, (k == flip ? -2 : 2) * zeta * w, w * w };
		n = poly_mul(p, n, f, 2);
	}
	return n;
}

/* s^5 + 2s^4 + 2s^3 + 4s^2 + 11s + 10 (standard textbook epsilon example):
 * the s^3 row starts with 0, the rest 6; signs + + +eps − + +: 2 RHP. */
static void textbook_epsilon_s5_2s4_2s3_4s2_11s_10_has_2_rhp(void **state)
{
	(void)state;
	const double c[] = { 1, 2, 2, 4, 11, 10 };
	fs_routh *r = make(c, 5);
	assert_int_equal(fs_routh_rows(r), 6);
	assert_int_equal(fs_routh_row_length(r, 0), 3);
	assert_int_equal(fs_routh_row_length(r, 5), 1);
	assert_int_equal(fs_routh_special_count(r), 1);
	fs_routh_special sp = fs_routh_special_case(r, 0);
	assert_int_equal(sp.row, 2);
	assert_int_equal(sp.kind, FS_ROUTH_EPSILON);
	assert_string_equal(fs_routh_kind_name(sp.kind), "epsilon");
	const double *fc = fs_routh_first_column(r);
	const int sign[] = { 1, 1, 1, -1, 1, 1 };
	for (int i = 0; i < 6; i++)
		assert_true(fc[i] * sign[i] > 0);
	assert_true(fc[2] < 1e-6); /* the epsilon itself */
	assert_int_equal(fs_routh_sign_changes(r), 2);
	assert_int_equal(fs_routh_rhp(r), 2);
	assert_int_equal(fs_routh_imag_axis(r), 0);
	assert_int_equal(fs_routh_root_rhp(r), 2);
	assert_true(fs_routh_consistent(r));
	assert_string_equal(fs_routh_warning(r), "");
	fs_routh_free(&r);
	assert_null(r);
}

/* s^5 + 7s^4 + 6s^3 + 42s^2 + 8s + 56 = (s + 7)(s^2 + 2)(s^2 + 4)
 * (standard textbook row-of-zeros example): the s^3 row vanishes, the
 * auxiliary 7s^4 + 42s^2 + 56 has its 4 roots on the imaginary axis. */
static void textbook_zero_row_s5_7s4_6s3_42s2_8s_56_has_4_imaginary(void **state)
{
	(void)state;
	const double c[] = { 1, 7, 6, 42, 8, 56 };
	fs_routh *r = make(c, 5);
	assert_int_equal(fs_routh_special_count(r), 1);
	fs_routh_special sp = fs_routh_special_case(r, 0);
	assert_int_equal(sp.row, 2);
	assert_int_equal(sp.kind, FS_ROUTH_ZERO_ROW);
	assert_string_equal(fs_routh_kind_name(sp.kind), "zero_row");
	/* dA/ds = 28s^3 + 84s: the replaced row is proportional to {28, 84} */
	assert_rel(fs_routh_element(r, 2, 1) / fs_routh_element(r, 2, 0),
		   84.0 / 28.0 / (fs_routh_omega0(r) * fs_routh_omega0(r)), 1e-12);
	assert_int_equal(fs_routh_rhp(r), 0);
	assert_int_equal(fs_routh_imag_axis(r), 4);
	assert_int_equal(fs_routh_root_imag_axis(r), 4);
	assert_int_equal(fs_routh_root_rhp(r), 0);
	assert_true(fs_routh_consistent(r));
	assert_int_equal(fs_routh_root_count(r), 5);
	double re, im;
	assert_int_equal(fs_routh_root(r, 5, &re, &im), FS_ERR_RANGE);
	fs_routh_free(&r);
}

/* Eq. 6.54 with a = 1, b^2 = 0.36625 (eq. 6.64): "a Routh stability check
 * … showed that there were no positive roots"; one pair is -u ± i a/sqrt 3. */
static void kroeger_eq_6_54_has_no_rhp_root(void **state)
{
	(void)state;
	double b2 = 0.36625;
	const double c[] = { 1, 2, 1 + b2, 2 * b2, b2 / 3 };
	fs_routh *r = make(c, 4);
	assert_int_equal(fs_routh_special_count(r), 0);
	assert_int_equal(fs_routh_rhp(r), 0);
	assert_int_equal(fs_routh_imag_axis(r), 0);
	assert_true(fs_routh_consistent(r));
	double best = 0;
	for (int i = 0; i < 4; i++) {
		double re, im;
		assert_int_equal(fs_routh_root(r, i, &re, &im), FS_OK);
		assert_true(re < 0);
		best = fmax(best, im);
	}
	assert_rel(best, 1 / sqrt(3.0), SEED_5_DIGITS);
	fs_routh_free(&r);
}

/* docs/design.md §4.5: order 30, roots over 1e-2 … 1e3: no overflow, no sign lost. */
static void order30_spread_five_decades_is_stable_and_consistent(void **state)
{
	(void)state;
	double p[64];
	int n = order30(p, -1);
	assert_int_equal(n, 30);
	fs_routh *r = make(p, n);
	for (int i = 0; i <= n; i++)
		assert_true(isfinite(fs_routh_first_column(r)[i]));
	assert_int_equal(fs_routh_rhp(r), 0);
	assert_int_equal(fs_routh_imag_axis(r), 0);
	assert_int_equal(fs_routh_root_rhp(r), 0);
	assert_true(fs_routh_consistent(r));
	/* the unscaled roots: the fastest real root is -1e3 */
	double lo = 0;
	for (int i = 0; i < n; i++) {
		double re, im;
		fs_routh_root(r, i, &re, &im);
		lo = fmin(lo, re);
	}
	assert_rel(lo, -1e3, 1e-6);
	fs_routh_free(&r);
}

static void order30_two_roots_in_rhp_gives_2(void **state)
{
	(void)state;
	double p[64];
	for (int flip = 0; flip < 10; flip++) {
		int n = order30(p, flip);
		fs_routh *r = make(p, n);
		if (fs_routh_rhp(r) != 2 || !fs_routh_consistent(r))
			fail_msg("flip %d: rhp %d, %s", flip, fs_routh_rhp(r),
				 fs_routh_warning(r));
		fs_routh_free(&r);
	}
}

/* s^2 (s + 1)(s + 2) = s^4 + 3s^3 + 2s^2: a double root at s = 0 counts on
 * the imaginary axis (routh.h), found by two rows of zeros. */
static void double_root_at_zero_counts_as_imaginary_axis(void **state)
{
	(void)state;
	const double c[] = { 1, 3, 2, 0, 0 };
	fs_routh *r = make(c, 4);
	assert_int_equal(fs_routh_rhp(r), 0);
	assert_int_equal(fs_routh_imag_axis(r), 2);
	assert_int_equal(fs_routh_root_imag_axis(r), 2);
	assert_int_equal(fs_routh_special_count(r), 2);
	assert_int_equal(fs_routh_special_case(r, 0).kind, FS_ROUTH_ZERO_ROW);
	assert_true(fs_routh_consistent(r));
	fs_routh_free(&r);
}

/* Eq. 6.18 built from K, C, M_i equals the printed quartic in a, b, zeta. */
static void appb_eq_6_18_matches_printed_quartic(void **state)
{
	(void)state;
	double sk = 1.3, sc = 1.7, q[5];
	assert_int_equal(fs_routh_kroeger_quartic(sk, sc, APPB_M1, APPB_M2, APPB_K,
						  APPB_C, q), FS_OK);
	double a = sqrt(APPB_K / APPB_M1), b = sqrt(APPB_K / APPB_M2);
	double z1 = APPB_C / (2 * APPB_M1 * a), z2 = APPB_C / (2 * APPB_M2 * b);
	assert_rel(q[0], 1, 1e-15);
	assert_rel(q[1], 2 * (sc * z1 * a + z2 * b), 1e-13);
	assert_rel(q[2], sk * a * a + 4 * z1 * z2 * a * b * (sc - 1) + b * b, 1e-13);
	assert_rel(q[3], 2 * a * b * (z2 * a * (sk - 1) + z1 * b * (sc - 1)), 1e-13);
	assert_rel(q[4], a * a * b * b * (sk - 1), 1e-13);
}

/* Eq. 6.22: a^2 b^2 (S_k − 1) > 0, "thus S_k > 1.0 for stability". */
static void appb_eq_6_22_sk_below_1_gives_rhp_root(void **state)
{
	(void)state;
	fs_routh_kroeger_cond k;
	assert_int_equal(fs_routh_kroeger_conditions(0.99, 1.012, APPB_M1, APPB_M2,
						     APPB_K, APPB_C, &k), FS_OK);
	assert_false(k.holds[3]);
	assert_false(k.stable);
	double q[5];
	fs_routh_kroeger_quartic(0.99, 1.012, APPB_M1, APPB_M2, APPB_K, APPB_C, q);
	fs_routh *r = make(q, 4);
	assert_int_equal(fs_routh_rhp(r), 1);
	assert_true(fs_routh_consistent(r));
	fs_routh_free(&r);
}

/* S_k = S_c = 1.012: 6.19–6.22 all hold and the array has no sign change. */
static void appb_sk_sc_1_012_conditions_6_19_to_6_22_hold(void **state)
{
	(void)state;
	fs_routh_kroeger_cond k;
	assert_int_equal(fs_routh_kroeger_conditions(1.012, 1.012, APPB_M1, APPB_M2,
						     APPB_K, APPB_C, &k), FS_OK);
	for (int i = 0; i < 4; i++)
		assert_true(k.holds[i]);
	assert_true(k.stable);
	assert_rel(k.m1, k.n[1] - k.n[2] / k.n[0], 1e-15);
	double q[5];
	fs_routh_kroeger_quartic(1.012, 1.012, APPB_M1, APPB_M2, APPB_K, APPB_C, q);
	fs_routh *r = make(q, 4);
	assert_int_equal(fs_routh_rhp(r), 0);
	assert_true(fs_routh_consistent(r));
	/* Appendix B's array, unscaled: rows {1 n2 n4}, {n1 n3}, {m1 m2 = n4},
	 * {m3}, {m4 = n4}, each divided by its largest magnitude */
	fs_routh_opts o;
	fs_routh_opts_default(&o);
	o.scale = false;
	fs_routh_free(&r);
	assert_int_equal(fs_routh_create_opts(q, 4, &o, &r, NULL), FS_OK);
	assert_rel(fs_routh_element(r, 1, 1) / fs_routh_element(r, 1, 0),
		   k.n[2] / k.n[0], 1e-14);
	assert_rel(fs_routh_element(r, 2, 1) / fs_routh_element(r, 2, 0),
		   k.n[3] / k.m1, 1e-12);
	assert_true(fs_routh_element(r, 3, 0) > 0 && k.m3 > 0);
	assert_true(fs_routh_element(r, 4, 1) == 0); /* padding */
	fs_routh_free(&r);
	assert_int_equal(fs_routh_kroeger_quartic(1, 1, -1, 1, 1, 1, q), FS_ERR_INPUT);
}

static void bad_input_is_fs_err_input_with_message(void **state)
{
	(void)state;
	fs_routh *r = (fs_routh *)&r; /* must be reset to NULL */
	fs_error err;
	const double zero_lead[] = { 0, 1, 2 };
	assert_int_equal(fs_routh_create(zero_lead, 2, &r, &err), FS_ERR_INPUT);
	assert_null(r);
	assert_non_null(strstr(err.msg, "leading coefficient"));
	const double nan_coef[] = { 1, NAN, 2 };
	assert_int_equal(fs_routh_create(nan_coef, 2, &r, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "coefficient 1"));
	const double inf_coef[] = { 1, 2, INFINITY };
	assert_int_equal(fs_routh_create(inf_coef, 2, &r, &err), FS_ERR_INPUT);
	assert_int_equal(fs_routh_create(zero_lead + 1, 0, &r, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "degree 0"));
	assert_null(r);
	fs_routh_free(&r);
	fs_routh_free(NULL);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(textbook_epsilon_s5_2s4_2s3_4s2_11s_10_has_2_rhp),
		cmocka_unit_test(textbook_zero_row_s5_7s4_6s3_42s2_8s_56_has_4_imaginary),
		cmocka_unit_test(kroeger_eq_6_54_has_no_rhp_root),
		cmocka_unit_test(order30_spread_five_decades_is_stable_and_consistent),
		cmocka_unit_test(order30_two_roots_in_rhp_gives_2),
		cmocka_unit_test(double_root_at_zero_counts_as_imaginary_axis),
		cmocka_unit_test(appb_eq_6_18_matches_printed_quartic),
		cmocka_unit_test(appb_eq_6_22_sk_below_1_gives_rhp_root),
		cmocka_unit_test(appb_sk_sc_1_012_conditions_6_19_to_6_22_hold),
		cmocka_unit_test(bad_input_is_fs_err_input_with_message),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
