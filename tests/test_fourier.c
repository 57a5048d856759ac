/*
 * test_fourier.c - Fourier series of unequally spaced points (seed 002,
 * Appendix A, eqs. 1-6; docs/design.md §4.8): polylines whose exact series is known
 * (triangle, sawtooth, an offset asymmetric trapezoid), exactness under
 * refinement, the 1965 program's test run (x from 0 to 0.70, 25 terms), the
 * fit error at the input points, user periods, sampling and bad input.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"
#include "test-config.h"

#include "analysis/fourier.h"

#define PI 3.14159265358979323846

/* A polyline's series is computed exactly: only rounding remains. */
#define EXACT 1e-12

/* The 1965 listing prints 7 significant digits from a GE-225 (its a0,
 * -0.7642855, is -0.76428571... in double): compared to 1e-5, some 300
 * times tighter than "a few tenths of a percent". */
#define LISTING_7_DIGITS 1e-5

/* Absolute tolerance on a value printed as d.dddddd in the listing. */
#define LISTING_ABS 2e-6

#define assert_abs(got, want, tol)                                            \
	do {                                                                  \
		double g_ = (got), w_ = (want);                               \
		if (!(fabs(g_ - w_) <= (tol)))                                \
			fail_msg("%s = %.12g, want %.12g (abs %.1e)", #got,   \
				 g_, w_, (double)(tol));                      \
	} while (0)

static fs_fourier *fit(const double *x, const double *y, size_t n, int terms,
		       double period)
{
	fs_fourier *f = NULL;
	fs_error err;
	if (fs_fourier_create(x, y, n, terms, period, &f, &err))
		fail_msg("fs_fourier_create: %s", err.msg);
	return f;
}

static fs_fourier_term term(const fs_fourier *f, int n)
{
	fs_fourier_term t;
	assert_int_equal(fs_fourier_term_get(f, n, &t), FS_OK);
	return t;
}

/* Coefficients of a continuous periodic polyline from its slope jumps:
 * f'' = sum_k dm_k delta(t - t_k), so with w = 2 pi i / P
 *   a_i = -(2 / (w^2 P)) sum_k dm_k cos(w t_k),
 *   b_i = -(2 / (w^2 P)) sum_k dm_k sin(w t_k)
 * (t_k the breakpoints of one period, dm_k the slope after minus before,
 * wrapping around).  Independent of the segment integration under test. */
static void slope_jump_series(const double *x, const double *y, size_t n,
			      int i, double *a, double *b)
{
	double P = x[n - 1] - x[0], w = 2 * PI * i / P;
	*a = *b = 0;
	for (size_t k = 0; k + 1 < n; k++) {
		double m_after = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
		size_t kb = k ? k - 1 : n - 2;
		double m_before = (y[kb + 1] - y[kb]) / (x[kb + 1] - x[kb]);
		*a += (m_after - m_before) * cos(w * x[k]);
		*b += (m_after - m_before) * sin(w * x[k]);
	}
	*a *= -2 / (w * w * P);
	*b *= -2 / (w * w * P);
}

/* Triangle wave 0 -> H -> 0 over P: the textbook series
 * f = H/2 - (4H/pi^2) sum_{i odd} cos(2 pi i t / P) / i^2. */
static void triangle_three_points_match_textbook_series(void **state)
{
	(void)state;
	const double P = 2.5, H = 1.7;
	const double x[] = { 0, P / 2, P }, y[] = { 0, H, 0 };
	fs_fourier *f = fit(x, y, 3, 40, 0);
	assert_rel(fs_fourier_period(f), P, EXACT);
	assert_rel(fs_fourier_a0(f), H, EXACT);
	for (int i = 1; i <= 40; i++) {
		fs_fourier_term t = term(f, i);
		double want = i % 2 ? -4 * H / (PI * PI * i * i) : 0;
		assert_abs(t.a, want, EXACT * H);
		assert_abs(t.b, 0, EXACT * H);
		if (i % 2) { /* c = |a|, a < 0, b = +0 or -0: alpha = ±pi/2 */
			assert_rel(t.c, -want, EXACT);
			assert_rel(fabs(t.alpha), PI / 2, 1e-9);
		}
	}
	fs_fourier_free(&f);
	assert_null(f);
}

/* Sawtooth t on [0, 1) from two points: a0 = 1, a_i = 0, b_i = -1/(pi i);
 * the series takes the middle of the jump, 1/2, at both ends. */
static void sawtooth_two_points_jump_term(void **state)
{
	(void)state;
	const double x[] = { 0, 1 }, y[] = { 0, 1 };
	fs_fourier *f = fit(x, y, 2, FS_FOURIER_MAX_TERMS, 0);
	assert_rel(fs_fourier_a0(f), 1.0, EXACT);
	for (int i = 1; i <= FS_FOURIER_MAX_TERMS; i++) {
		fs_fourier_term t = term(f, i);
		assert_abs(t.a, 0, EXACT);
		assert_rel(t.b, -1 / (PI * i), EXACT);
		assert_rel(fabs(t.alpha), PI, EXACT); /* atan2(±0, b < 0) */
		assert_abs(t.alpha_1965, 0, EXACT);
		assert_rel(t.c_1965, -1 / (PI * i), EXACT); /* sign of b */
	}
	fs_fourier_point p;
	assert_int_equal(fs_fourier_point_get(f, 0, &p), FS_OK);
	assert_abs(p.fit, 0.5, EXACT);
	assert_abs(p.error, 0.5, EXACT);
	assert_true(isnan(p.error_pct)); /* y = 0 */
	assert_int_equal(fs_fourier_point_get(f, 1, &p), FS_OK);
	assert_abs(p.error, -0.5, EXACT);
	assert_rel(p.error_pct, 50, EXACT);
	fs_fourier_free(&f);
}

/* An asymmetric trapezoid starting at x0 = 0.3 (absolute t, as the 1965
 * program's SINF(Z*XPI*T(I)/PT+Y)): every coefficient equals the slope-jump
 * series in absolute t. */
static void offset_trapezoid_matches_slope_jump_series(void **state)
{
	(void)state;
	const double x[] = { 0.3, 0.4, 0.65, 0.9, 1.25, 1.6 };
	const double y[] = { 0.0, 0.0, 1.2, 1.2, 0.4, 0.0 };
	fs_fourier *f = fit(x, y, 6, 60, 0);
	double P = 1.3, area = 0.25 * 0.6 + 0.25 * 1.2 + 0.35 * 0.8 + 0.35 * 0.2;
	assert_rel(fs_fourier_period(f), P, EXACT);
	assert_rel(fs_fourier_a0(f), 2 * area / P, EXACT);
	for (int i = 1; i <= 60; i++) {
		double a, b;
		slope_jump_series(x, y, 6, i, &a, &b);
		fs_fourier_term t = term(f, i);
		assert_abs(t.a, a, EXACT);
		assert_abs(t.b, b, EXACT);
		assert_abs(t.c, hypot(a, b), EXACT);
	}
	fs_fourier_free(&f);
}

/* Unequal breakpoints on a 1/64 grid and the same polyline sampled every
 * 1/64: the exact integrals must not see the extra (collinear) points. */
static void unequal_spacing_equals_equally_spaced_refinement(void **state)
{
	(void)state;
	const double xu[] = { 0, 3, 4, 11, 12, 20, 37, 38, 50, 64 };
	const double yu[] = { 0.5, -1.25, 2.0, 2.0, 0.75, 3.5, -0.25, 1.0, 1.5,
			      -0.5 };
	enum { NU = 10, NE = 65, TERMS = 52 };
	double x[NU], xe[NE], ye[NE];
	for (int k = 0; k < NU; k++)
		x[k] = xu[k] / 64;
	for (int j = 0, k = 0; j < NE; j++) {
		xe[j] = j / 64.0;
		while (k + 2 < NU && xe[j] > x[k + 1])
			k++;
		double u = (xe[j] - x[k]) / (x[k + 1] - x[k]);
		ye[j] = yu[k] + u * (yu[k + 1] - yu[k]);
	}
	fs_fourier *fu = fit(x, yu, NU, TERMS, 0);
	fs_fourier *fe = fit(xe, ye, NE, TERMS, 0);
	assert_rel(fs_fourier_a0(fu), fs_fourier_a0(fe), EXACT);
	for (int i = 1; i <= TERMS; i++) {
		fs_fourier_term tu = term(fu, i), te = term(fe, i);
		assert_abs(tu.a, te.a, EXACT);
		assert_abs(tu.b, te.b, EXACT);
	}
	for (double t = -0.3; t < 1.3; t += 0.0371)
		assert_abs(fs_fourier_eval(fu, t), fs_fourier_eval(fe, t), EXACT);
	fs_fourier_free(&fu);
	fs_fourier_free(&fe);
}

/* Seed 002, Appendix A, the program's test run (DATA cards and TABULATION
 * read into tests/data/fourier/wes_test_points.csv), 25 terms.  Compared
 * with the listing's header A(0) = -.7642855, T = 0.700000; its AMPL.
 * COEFF. and ANGLE (RAD) columns for N = 1 … 10 (N = 1 is OCR'd
 * ".2439392E+01"; the punched card reads 0.2639392E+01 and the printed A, B
 * give 2.639392; N = 9 is OCR'd ".1175537F+00" where the printed A, B
 * give 0.1176537); A(1), B(1); the sign of the amplitudes on the punched
 * cards (N = 1 … 8, the program's sign(b) convention); and the CAL F(X)
 * column at x = 0, 0.24 … 0.32, 0.70. */
static void wes_1965_appendix_a_test_listing_25_terms(void **state)
{
	(void)state;
	static const double c_listing[10] = {
		2.639392, 1.266593, 0.01619213, 0.5803331, 0.4223713,
		0.07426134, 0.2387062, 0.1519472, 0.1176537, 0.1194020 };
	static const double alpha_listing[10] = {
		1.433546, 1.301254, 0.5816975, 0.9787432, 0.7278940,
		-1.077931, 0.6039692, -0.1262937, 1.244368, 0.4584138 };
	static const double c_card[8] = {
		-2.639392, 1.266593, 0.01619213, -0.5803331, 0.4223713,
		-0.07426134, -0.2387062, 0.1519472 };
	static const double fit_listing[][2] = {
		{ 0.00, -2.007796 }, { 0.24, -0.08890968 }, { 0.25, 0.7649811 },
		{ 0.26, 1.301688 },  { 0.27, 1.875147 },    { 0.28, 2.467391 },
		{ 0.29, 2.924317 },  { 0.30, 3.132100 },    { 0.31, 3.121620 },
		{ 0.32, 3.033195 },  { 0.70, -2.007795 } };
	double *x, *y;
	size_t n;
	fs_error err;
	const char *path = fs_test_path(FS_TESTDATA_DIR,
					"fourier/wes_test_points.csv");
	if (fs_fourier_load_csv(path, &x, &y, &n, &err))
		fail_msg("%s", err.msg);
	assert_int_equal(n, 71);
	fs_fourier *f = fit(x, y, n, 25, 0);
	assert_rel(fs_fourier_period(f), 0.70, EXACT);
	assert_rel(fs_fourier_a0(f), -0.7642855, LISTING_7_DIGITS);
	for (int i = 1; i <= 10; i++) {
		fs_fourier_term t = term(f, i);
		assert_rel(t.c, c_listing[i - 1], LISTING_7_DIGITS);
		assert_rel(t.alpha_1965, alpha_listing[i - 1], LISTING_7_DIGITS);
		if (i <= 8)
			assert_rel(t.c_1965, c_card[i - 1], LISTING_7_DIGITS);
		/* docs/physics.md's pair describes the same harmonic */
		assert_abs(t.c * sin(t.alpha), t.a, EXACT);
		assert_abs(t.c * cos(t.alpha), t.b, EXACT);
	}
	fs_fourier_term t1 = term(f, 1);
	assert_rel(t1.a, -2.614571, LISTING_7_DIGITS);
	assert_rel(t1.b, -0.3611200, LISTING_7_DIGITS);
	for (size_t k = 0; k < sizeof fit_listing / sizeof fit_listing[0]; k++)
		assert_abs(fs_fourier_eval(f, fit_listing[k][0]),
			   fit_listing[k][1], LISTING_ABS);
	/* x = 0.24: ERROR -1.089097E-01, PERCENT 544.55 */
	fs_fourier_point p;
	assert_int_equal(fs_fourier_point_get(f, 24, &p), FS_OK);
	assert_rel(p.x, 0.24, EXACT);
	assert_abs(p.error, -0.1089097, LISTING_ABS);
	assert_abs(p.error_pct, 544.55, 0.01);
	fs_fourier_free(&f);
	free(x);
	free(y);
}

/* At every input point: fit = the series there, error = fit - y,
 * percent = 100 |error/y|, and the maxima; checked on the triangle against
 * its 5-term textbook partial sum. */
static void errors_at_input_points_triangle_5_terms(void **state)
{
	(void)state;
	const double x[] = { 0, 0.2, 0.5, 0.7, 1.0 };
	const double y[] = { 0, 0.8, 2.0, 1.2, 0 }; /* 0 -> 2 -> 0, P = 1 */
	fs_fourier *f = fit(x, y, 5, 5, 0);
	assert_int_equal(fs_fourier_point_count(f), 5);
	double max_err = 0;
	for (size_t k = 0; k < 5; k++) {
		double s = 1.0;
		for (int i = 1; i <= 5; i += 2)
			s -= 8 / (PI * PI * i * i) * cos(2 * PI * i * x[k]);
		fs_fourier_point p;
		assert_int_equal(fs_fourier_point_get(f, k, &p), FS_OK);
		assert_abs(p.fit, s, EXACT);
		assert_abs(fs_fourier_eval(f, x[k]), p.fit, EXACT);
		assert_abs(fs_fourier_eval(f, x[k] + 3), p.fit, EXACT);
		assert_abs(p.error, s - y[k], EXACT);
		if (y[k] != 0)
			assert_rel(p.error_pct, 100 * fabs((s - y[k]) / y[k]),
				   EXACT);
		max_err = fmax(max_err, fabs(s - y[k]));
	}
	assert_rel(fs_fourier_max_error(f), max_err, EXACT);
	assert_rel(fs_fourier_max_error_rel_height(f), max_err / 2.0, EXACT);
	assert_rel(fs_fourier_max_error_rel_full_scale(f), max_err / 2.0, EXACT);
	fs_fourier_point p;
	assert_int_equal(fs_fourier_point_get(f, 5, &p), FS_ERR_RANGE);
	fs_fourier_term t;
	assert_int_equal(fs_fourier_term_get(f, 0, &t), FS_ERR_RANGE);
	assert_int_equal(fs_fourier_term_get(f, 6, &t), FS_ERR_RANGE);
	fs_fourier_free(&f);
}

/* P longer than the span closes the profile back to the first value, as a
 * 1965 user appended a point ("extended flat"); P shorter cuts it. */
static void user_period_closes_or_cuts_profile(void **state)
{
	(void)state;
	const double x[] = { 0, 1, 2, 3 }, y[] = { 0, 1, 0, 5 };
	fs_fourier *ramp = fit(x, y, 2, 30, 2.0);    /* (0,0) (1,1) + (2,0) */
	fs_fourier *tri = fit(x, y, 3, 30, 0);       /* (0,0) (1,1) (2,0)   */
	fs_fourier *cut = fit(x, y, 4, 30, 2.0);     /* cut at x = 2         */
	fs_fourier *mid = fit(x, y, 4, 30, 1.5);     /* cut at 1.5, y = 0.5  */
	const double xm[] = { 0, 1, 1.5 }, ym[] = { 0, 1, 0.5 };
	fs_fourier *ref = fit(xm, ym, 3, 30, 0);
	assert_int_equal(fs_fourier_point_count(ramp), 2);
	assert_int_equal(fs_fourier_point_count(cut), 3);
	assert_int_equal(fs_fourier_point_count(mid), 2);
	assert_rel(fs_fourier_a0(ramp), fs_fourier_a0(tri), EXACT);
	assert_rel(fs_fourier_a0(cut), fs_fourier_a0(tri), EXACT);
	assert_rel(fs_fourier_a0(mid), fs_fourier_a0(ref), EXACT);
	for (int i = 1; i <= 30; i++) {
		fs_fourier_term r = term(ramp, i), t = term(tri, i);
		fs_fourier_term c = term(cut, i), m = term(mid, i),
				e = term(ref, i);
		assert_abs(r.a, t.a, EXACT);
		assert_abs(r.b, t.b, EXACT);
		assert_abs(c.a, t.a, EXACT);
		assert_abs(c.b, t.b, EXACT);
		assert_abs(m.a, e.a, EXACT);
		assert_abs(m.b, e.b, EXACT);
	}
	/* a period equal to the span up to rounding is the span */
	fs_fourier *same = fit(x, y, 4, 3, 3.0 * (1 + 1e-15));
	assert_true(fs_fourier_period(same) == 3.0);
	assert_int_equal(fs_fourier_point_count(same), 4);
	fs_fourier_free(&same);
	fs_fourier_free(&ramp);
	fs_fourier_free(&tri);
	fs_fourier_free(&cut);
	fs_fourier_free(&mid);
	fs_fourier_free(&ref);
}

/* The fit sampled into a (t, y) table for fs_thrust_create_table. */
static void sample_table_on_grid_and_off_grid_end(void **state)
{
	(void)state;
	const double x[] = { 0, 0.25, 1.0 }, y[] = { 0, 3, 0 };
	fs_fourier *f = fit(x, y, 3, 20, 0);
	double *t, *v;
	size_t n;
	fs_error err;
	assert_int_equal(fs_fourier_sample(f, 0, 1, 0.1, 1000, &t, &v, &n, &err),
			 FS_OK);
	assert_int_equal(n, 11);
	assert_true(t[10] == 1.0);
	for (size_t k = 0; k < n; k++)
		assert_abs(v[k], fs_fourier_eval(f, t[k]), 0);
	free(t);
	free(v);
	assert_int_equal(fs_fourier_sample(f, 0, 1, 0.3, 1000, &t, &v, &n, &err),
			 FS_OK);
	assert_int_equal(n, 5); /* 0 0.3 0.6 0.9 1.0 */
	assert_rel(t[3], 0.9, EXACT);
	assert_true(t[4] == 1.0);
	free(t);
	free(v);
	assert_int_equal(fs_fourier_sample(f, 0, 1, 0.3, 4, &t, &v, &n, &err),
			 FS_ERR_RANGE); /* needs 5 */
	assert_int_equal(fs_fourier_sample(f, 0, 1, 1e-6, 1000, &t, &v, &n, &err),
			 FS_ERR_RANGE);
	assert_null(t);
	assert_int_equal(fs_fourier_sample(f, 1, 0, 0.1, 1000, &t, &v, &n, &err),
			 FS_ERR_INPUT);
	assert_int_equal(fs_fourier_sample(f, 0, 1, 0, 1000, &t, &v, &n, &err),
			 FS_ERR_INPUT);
	fs_fourier_free(&f);
}

static void expect_create_error(const double *x, const double *y, size_t n,
				int terms, double period, const char *word)
{
	fs_fourier *f = (fs_fourier *)&f; /* must be reset to NULL */
	fs_error err;
	assert_int_equal(fs_fourier_create(x, y, n, terms, period, &f, &err),
			 FS_ERR_INPUT);
	assert_null(f);
	if (!strstr(err.msg, word))
		fail_msg("message '%s' lacks '%s'", err.msg, word);
}

static void bad_points_terms_and_period_rejected(void **state)
{
	(void)state;
	const double x[] = { 0, 1, 1, 2 }, y[] = { 0, 1, 2, 3 };
	const double xd[] = { 0, 2, 1 }, yn[] = { 0, NAN, 1 };
	const double xi[] = { 0, INFINITY }, ok[] = { 0, 1, 2 };
	expect_create_error(x, y, 1, 5, 0, "need at least 2");
	expect_create_error(x, y, 0, 5, 0, "need at least 2");
	expect_create_error(x, y, 4, 5, 0, "same x");
	expect_create_error(xd, y, 3, 5, 0, "below the previous");
	expect_create_error(ok, yn, 3, 5, 0, "not finite");
	expect_create_error(xi, y, 2, 5, 0, "not finite");
	expect_create_error(ok, y, 3, 0, 0, "terms");
	expect_create_error(ok, y, 3, FS_FOURIER_MAX_TERMS + 1, 0, "terms");
	expect_create_error(ok, y, 3, 5, -1, "period");
	expect_create_error(ok, y, 3, 5, NAN, "period");
	expect_create_error(NULL, y, 3, 5, 0, "no points");
	fs_fourier *f = fit(ok, y, 3, FS_FOURIER_MAX_TERMS, 0);
	fs_fourier_free(&f);
}

static void expect_csv_error(const char *name, fs_status want,
			     const char *where, const char *word)
{
	double *x = (double *)&x, *y = (double *)&y;
	size_t n = 7;
	fs_error err;
	const char *path = fs_test_path(FS_TESTDATA_DIR, name);
	assert_int_equal(fs_fourier_load_csv(path, &x, &y, &n, &err), want);
	assert_null(x);
	assert_null(y);
	assert_int_equal(n, 0);
	if (!strstr(err.msg, where) || !strstr(err.msg, word))
		fail_msg("message '%s' lacks '%s' or '%s'", err.msg, where, word);
	assert_null(strchr(err.msg, '\n'));
}

static void bad_csv_files_name_path_and_line(void **state)
{
	(void)state;
	expect_csv_error("fourier/bad_duplicate.csv", FS_ERR_INPUT,
			 "bad_duplicate.csv:6:", "duplicate x = 0.2");
	expect_csv_error("fourier/bad_decreasing.csv", FS_ERR_INPUT,
			 "bad_decreasing.csv:4:", "below the previous");
	expect_csv_error("fourier/bad_nonfinite.csv", FS_ERR_INPUT,
			 "bad_nonfinite.csv:3:", "not finite");
	expect_csv_error("fourier/bad_one_point.csv", FS_ERR_INPUT,
			 "bad_one_point.csv:", "need at least 2");
	expect_csv_error("fourier/bad_text.csv", FS_ERR_INPUT,
			 "bad_text.csv:3:", "'abc'");
	expect_csv_error("fourier/bad_columns.csv", FS_ERR_INPUT,
			 "bad_columns.csv:1:", "two fields");
	expect_csv_error("fourier/no_such_file.csv", FS_ERR_INPUT,
			 "no_such_file.csv", "cannot open");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(triangle_three_points_match_textbook_series),
		cmocka_unit_test(sawtooth_two_points_jump_term),
		cmocka_unit_test(offset_trapezoid_matches_slope_jump_series),
		cmocka_unit_test(unequal_spacing_equals_equally_spaced_refinement),
		cmocka_unit_test(wes_1965_appendix_a_test_listing_25_terms),
		cmocka_unit_test(errors_at_input_points_triangle_5_terms),
		cmocka_unit_test(user_period_closes_or_cuts_profile),
		cmocka_unit_test(sample_table_on_grid_and_off_grid_end),
		cmocka_unit_test(bad_points_terms_and_period_rejected),
		cmocka_unit_test(bad_csv_files_name_path_and_line),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
