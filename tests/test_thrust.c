/*
 * test_thrust.c - unit tests of src/model/thrust.c: Kroeger Chapter VII Figure 7-4
 * shapes, exact impulse, linear and Steffen tables, CSV and RASP .eng readers
 * with their error messages, eq. 7.14 mass depletion, clone and free.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_spline.h>

#include "test-config.h"
#include "model/thrust.h"
#include "test-util.h"

/* ---- helpers ------------------------------------------------------------ */

static const char *data_path(const char *name)
{
	return fs_test_path(FS_TESTDATA_DIR "/thrust", name);
}


#define assert_contains(haystack, needle)                                     \
	do {                                                                  \
		if (!strstr((haystack), (needle))) {                          \
			print_error("'%s' does not contain '%s'\n", (haystack), \
				    (needle));                                \
			fail();                                               \
		}                                                             \
	} while (0)

static fs_thrust *make(const fs_thrust_spec *s)
{
	fs_thrust *th = NULL;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_thrust_create(s, &th, &err);
	if (st != FS_OK)
		print_error("create failed: %s\n", err.msg);
	assert_int_equal(st, FS_OK);
	assert_non_null(th);
	return th;
}

static fs_thrust_spec trapezoid_spec(double peak, double rise, double fall,
				     double impulse, double burn_time)
{
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_TRAPEZOID;
	s.peak = peak;
	s.rise_s = rise;
	s.fall_s = fall;
	s.impulse = impulse;
	s.burn_time_s = burn_time;
	return s;
}

/* Expects spec creation to fail with FS_ERR_INPUT and a message holding both
 * fragments. */
static void expect_spec_error(const fs_thrust_spec *s, const char *a,
			      const char *b)
{
	fs_thrust *th = (fs_thrust *)&th; /* must be reset to NULL */
	fs_error err;
	fs_error_clear(&err);
	assert_int_equal(fs_thrust_create(s, &th, &err), FS_ERR_INPUT);
	assert_null(th);
	assert_int_equal(err.status, FS_ERR_INPUT);
	assert_contains(err.msg, a);
	assert_contains(err.msg, b);
	assert_null(strchr(err.msg, '\n'));
}

static void expect_file_error(const char *file, int eng, const char *line,
			      const char *keyword)
{
	const char *path = data_path(file);
	char where[FS_PATH_MAX + 16];
	snprintf(where, sizeof where, "%s:%s:", path, line);
	fs_thrust *th = NULL;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = eng ? fs_test_load_curve(path, NULL, FS_INTERP_LINEAR, &th,
						NULL, &err)
			   : fs_test_load_curve(path, NULL, FS_INTERP_LINEAR, &th, NULL, &err);
	assert_int_equal(st, FS_ERR_INPUT);
	assert_null(th);
	assert_true(strncmp(err.msg, where, strlen(where)) == 0 ||
		    (print_error("'%s' does not start with '%s'\n", err.msg, where),
		     0));
	assert_contains(err.msg, keyword);
	assert_null(strchr(err.msg, '\n'));
}

static fs_thrust *table(const double *t, const double *f, size_t n,
			fs_interp interp)
{
	fs_thrust *th = NULL;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_thrust_create_table(t, f, n, interp, &th, &err);
	if (st != FS_OK)
		print_error("table failed: %s\n", err.msg);
	assert_int_equal(st, FS_OK);
	return th;
}

/* ---- shapes ------------------------------------------------------------- */

static void trapezoid_impulse_equals_2800_kroeger_fig_7_4(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(2800, 0.001, 0.001, 2800, 0);
	fs_thrust *th = make(&s);
	assert_rel(fs_thrust_impulse(th, INFINITY), 2800, 1e-12);
	assert_rel(fs_thrust_total_impulse(th), 2800, 1e-12);
	assert_rel(fs_thrust_burn_end(th), 1.001, 1e-12);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 4);
	assert_rel(bp[2] - bp[1], 1 - 0.001, 1e-12); /* plateau */
	assert_rel(bp[1], 0.001, 1e-12);
	assert_rel(fs_thrust_eval(th, 0.0005), 1400, 1e-12);
	assert_rel(fs_thrust_eval(th, 0.5), 2800, 1e-15);
	assert_rel(fs_thrust_eval(th, 1.0005), 1400, 1e-9);
	assert_rel(fs_thrust_impulse(th, 0.001), 1.4, 1e-12);
	assert_rel(fs_thrust_impulse(th, 0.5), 1.4 + 2800 * 0.499, 1e-12);
	assert_rel(fs_thrust_peak(th), 2800, 0);
	assert_true(fs_thrust_eval(th, 1.002) == 0);
	fs_thrust_free(&th);
}

static void trapezoid_burn_time_sets_plateau(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(100, 0.1, 0.2, 0, 1.0);
	s.start_s = 0.5;
	fs_thrust *th = make(&s);
	assert_rel(fs_thrust_burn_start(th), 0.5, 0);
	assert_rel(fs_thrust_burn_end(th), 1.5, 1e-15);
	assert_rel(fs_thrust_total_impulse(th), 100 * (0.05 + 0.7 + 0.1), 1e-14);
	/* halfway through the fall (t = 1.4): 5 + 70 + 7.5 */
	assert_rel(fs_thrust_impulse(th, 1.4), 82.5, 1e-13);
	assert_rel(fs_thrust_eval(th, 1.4), 50, 1e-12);
	/* inside the fall: total minus the triangle still to come */
	double w = 0.05;
	assert_rel(fs_thrust_impulse(th, 1.5 - w),
		   fs_thrust_total_impulse(th) - 100 * w * w / (2 * 0.2), 1e-13);
	assert_true(fs_thrust_impulse(th, 0.4) == 0);
	fs_thrust_free(&th);
}

static void trapezoid_impulse_matches_numeric_quadrature(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(50, 0.3, 0.7, 60, 0);
	s.start_s = 0.25;
	fs_thrust *th = make(&s);
	/* fine midpoint rule of eval agrees with the closed form everywhere */
	double sum = 0, h = 1e-5;
	for (double t = 0; t < 2.0; t += h) {
		sum += h * fs_thrust_eval(th, t + 0.5 * h);
		if (fmod(t, 0.1) < h)
			assert_rel(fs_thrust_impulse(th, t + h), sum, 1e-6);
	}
	assert_rel(sum, 60, 1e-6);
	fs_thrust_free(&th);
}

static void trapezoid_needs_exactly_one_of_impulse_and_burn_time(void **state)
{
	(void)state;
	fs_thrust_spec both = trapezoid_spec(10, 0.1, 0.1, 5, 1);
	expect_spec_error(&both, "exactly one of impulse and burn_time", "both");
	fs_thrust_spec none = trapezoid_spec(10, 0.1, 0.1, 0, 0);
	expect_spec_error(&none, "exactly one of impulse and burn_time",
			  "neither");
}

static void trapezoid_negative_plateau_names_field(void **state)
{
	(void)state;
	fs_thrust_spec si = trapezoid_spec(10, 0.1, 0.1, 0.5, 0);
	expect_spec_error(&si, "thrust.impulse:", "plateau");
	fs_thrust_spec sb = trapezoid_spec(10, 0.1, 0.1, 0, 0.15);
	expect_spec_error(&sb, "thrust.burn_time:", "rise + fall");
}

static void trapezoid_zero_plateau_merges_breakpoints(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(10, 0.25, 0.25, 2.5, 0);
	fs_thrust *th = make(&s);
	const double *bp;
	size_t n = fs_thrust_breakpoints(th, &bp);
	assert_int_equal(n, 3);
	assert_rel(bp[0], 0, 0);
	assert_rel(bp[1], 0.25, 1e-15);
	assert_rel(bp[2], 0.5, 1e-15);
	assert_rel(fs_thrust_total_impulse(th), 2.5, 1e-14);
	fs_thrust_free(&th);
}

static void shape_fields_are_validated_and_named(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(10, -0.001, 0.1, 5, 0);
	expect_spec_error(&s, "thrust.rise: must be > 0 s", "got -0.001");
	s = trapezoid_spec(10, 0.1, 0, 5, 0);
	expect_spec_error(&s, "thrust.fall:", "> 0");
	s = trapezoid_spec(NAN, 0.1, 0.1, 5, 0);
	expect_spec_error(&s, "thrust.peak:", "> 0");
	s = trapezoid_spec(10, 0.1, 0.1, 5, 0);
	s.start_s = -1;
	expect_spec_error(&s, "thrust.start:", ">= 0");
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_PULSE;
	s.peak = 3;
	s.duration_s = -2;
	expect_spec_error(&s, "thrust.duration:", "> 0 s");
	fs_thrust_spec_default(&s);
	expect_spec_error(&s, "thrust.peak:", "got 0");
}

static void step_breakpoint_infinite_impulse_and_burn_end(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.peak = 25;
	s.start_s = 0.2;
	fs_thrust *th = make(&s);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 1);
	assert_rel(bp[0], 0.2, 0);
	assert_true(fs_thrust_eval(th, 0.19999) == 0);
	assert_rel(fs_thrust_eval(th, 0.2), 25, 0); /* right-continuous */
	assert_rel(fs_thrust_impulse(th, 1.2), 25, 1e-14);
	assert_true(isinf(fs_thrust_total_impulse(th)));
	assert_true(isinf(fs_thrust_burn_end(th)));
	assert_rel(fs_thrust_burn_start(th), 0.2, 0);
	fs_thrust_free(&th);
}

static void pulse_breakpoints_and_right_continuity(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_PULSE;
	s.peak = 40;
	s.start_s = 0.1;
	s.duration_s = 0.3;
	fs_thrust *th = make(&s);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 2);
	assert_rel(bp[0], 0.1, 0);
	assert_rel(bp[1], 0.4, 1e-15);
	assert_rel(fs_thrust_eval(th, bp[0]), 40, 0);
	assert_true(fs_thrust_eval(th, bp[1]) == 0);
	assert_rel(fs_thrust_eval(th, nextafter(bp[1], 0)), 40, 0);
	assert_rel(fs_thrust_impulse(th, 0.25), 6, 1e-14);
	assert_rel(fs_thrust_impulse(th, 10), 12, 1e-14);
	assert_rel(fs_thrust_total_impulse(th), 12, 1e-14);
	assert_rel(fs_thrust_burn_end(th), 0.4, 1e-15);
	fs_thrust_free(&th);
}

/* ---- tables ------------------------------------------------------------- */

static void linear_table_eval_and_impulse_exact(void **state)
{
	(void)state;
	const double t[] = {0.5, 1.0, 2.0, 4.0};
	const double f[] = {10, 30, 30, 0};
	fs_thrust *th = table(t, f, 4, FS_INTERP_LINEAR);
	assert_rel(fs_thrust_eval(th, 0.75), 20, 1e-15);
	assert_rel(fs_thrust_eval(th, 3.0), 15, 1e-15);
	assert_rel(fs_thrust_impulse(th, 0.75), 0.25 * 15, 1e-15);
	assert_rel(fs_thrust_impulse(th, 1.0), 10, 1e-15);
	assert_rel(fs_thrust_impulse(th, 1.5), 25, 1e-15);
	assert_rel(fs_thrust_impulse(th, 3.0), 40 + 22.5, 1e-15);
	assert_rel(fs_thrust_total_impulse(th), 40 + 30, 1e-15);
	assert_rel(fs_thrust_impulse(th, 100), 70, 1e-15);
	assert_rel(fs_thrust_peak(th), 30, 0);
	assert_rel(fs_thrust_burn_start(th), 0.5, 0);
	assert_rel(fs_thrust_burn_end(th), 4.0, 0);
	fs_thrust_free(&th);
}

static void table_thrust_is_zero_outside_knots(void **state)
{
	(void)state;
	const double t[] = {0.5, 1.0, 2.0};
	const double f[] = {10, 30, 5};
	fs_thrust *th = table(t, f, 3, FS_INTERP_LINEAR);
	assert_true(fs_thrust_eval(th, 0.4999) == 0);
	assert_rel(fs_thrust_eval(th, 0.5), 10, 0);
	assert_true(fs_thrust_eval(th, 2.0) == 0); /* right-continuous jump */
	assert_true(fs_thrust_eval(th, 7.0) == 0);
	assert_true(fs_thrust_impulse(th, 0.3) == 0);
	assert_true(fs_thrust_eval(th, -1) == 0);
	fs_thrust_free(&th);
}

static void linear_table_breakpoints_are_every_knot(void **state)
{
	(void)state;
	const double t[] = {0, 0.1, 0.2, 0.7, 0.9};
	const double f[] = {0, 5, 6, 6, 0};
	fs_thrust *th = table(t, f, 5, FS_INTERP_LINEAR);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 5);
	for (size_t i = 0; i < 5; i++)
		assert_rel(bp[i], t[i], 0);
	fs_thrust_free(&th);
	th = table(t, f, 5, FS_INTERP_STEFFEN);
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 2);
	assert_rel(bp[0], 0, 0);
	assert_rel(bp[1], 0.9, 0);
	fs_thrust_free(&th);
}

static void table_rejects_bad_points(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	const double t_dup[] = {0, 0.25, 0.25};
	const double t_dec[] = {0, 0.5, 0.4};
	const double f[] = {1, 2, 3};
	const double f_neg[] = {1, -2, 3};
	assert_int_equal(fs_thrust_create_table(t_dup, f, 3, FS_INTERP_LINEAR,
						&th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "duplicate time");
	assert_null(th);
	assert_int_equal(fs_thrust_create_table(t_dec, f, 3, FS_INTERP_LINEAR,
						&th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "strictly increase");
	assert_int_equal(fs_thrust_create_table(t_dec, f_neg, 2,
						FS_INTERP_LINEAR, &th, &err),
			 FS_ERR_INPUT);
	assert_contains(err.msg, "thrust[1]");
	assert_int_equal(fs_thrust_create_table(t_dec, f, 1, FS_INTERP_LINEAR,
						&th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "at least 2 points");
}

static void steffen_needs_three_points(void **state)
{
	(void)state;
	const double t[] = {0, 1};
	const double f[] = {0, 1};
	fs_thrust *th = NULL;
	fs_error err;
	assert_int_equal(fs_thrust_create_table(t, f, 2, FS_INTERP_STEFFEN, &th,
						&err), FS_ERR_INPUT);
	assert_null(th);
	assert_contains(err.msg, "steffen");
	assert_contains(err.msg, "at least 3 points");
}

static void steffen_monotone_table_has_no_overshoot(void **state)
{
	(void)state;
	/* monotone rise with a sharp knee, then a flat top: a natural cubic
	 * would overshoot here */
	const double t[] = {0, 0.05, 0.1, 0.12, 0.5, 1.0, 1.5};
	const double f[] = {0, 1, 50, 100, 100.5, 101, 101};
	fs_thrust *th = table(t, f, 7, FS_INTERP_STEFFEN);
	for (size_t i = 0; i + 1 < 7; i++) {
		for (int k = 0; k <= 1000; k++) {
			double x = t[i] + (t[i + 1] - t[i]) * k / 1000.0;
			if (x >= t[6])
				continue;
			double v = fs_thrust_eval(th, x);
			assert_true(v >= f[i] - 1e-12 && v <= f[i + 1] + 1e-12);
		}
		assert_rel(fs_thrust_eval(th, t[i]), f[i], 1e-14);
	}
	assert_rel(fs_thrust_peak(th), 101, 0);
	fs_thrust_free(&th);
}

static void steffen_impulse_equals_gsl_integral(void **state)
{
	(void)state;
	const double t[] = {0, 0.031, 0.092, 0.139, 0.192, 0.209, 0.3, 1.0, 1.86};
	const double f[] = {0, 0.946, 4.826, 9.936, 14.09, 11.446, 5.4, 4.3, 0};
	const size_t n = sizeof t / sizeof t[0];
	fs_thrust *th = table(t, f, n, FS_INTERP_STEFFEN);
	gsl_spline *sp = gsl_spline_alloc(gsl_interp_steffen, n);
	gsl_interp_accel *acc = gsl_interp_accel_alloc();
	gsl_spline_init(sp, t, f, n);
	for (int k = 1; k <= 400; k++) {
		double x = t[n - 1] * k / 400.0;
		double ref = gsl_spline_eval_integ(sp, t[0], x, acc);
		assert_rel(fs_thrust_impulse(th, x), ref, 1e-12);
		if (x < t[n - 1])
			assert_rel(fs_thrust_eval(th, x),
				   gsl_spline_eval(sp, x, acc), 1e-14);
	}
	assert_rel(fs_thrust_total_impulse(th),
		   gsl_spline_eval_integ(sp, t[0], t[n - 1], acc), 1e-12);
	gsl_interp_accel_free(acc);
	gsl_spline_free(sp);
	fs_thrust_free(&th);
}

/* ---- CSV ---------------------------------------------------------------- */

static void csv_header_comments_and_blank_lines_are_skipped(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	fs_error_clear(&err);
	assert_int_equal(fs_test_load_curve(data_path("curve_header.csv"), NULL, FS_INTERP_LINEAR, &th, NULL, &err), FS_OK);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 4);
	assert_rel(bp[2], 0.5, 0);
	assert_rel(fs_thrust_eval(th, 0.3), 90, 1e-14);
	assert_rel(fs_thrust_total_impulse(th), 5 + 36 + 20, 1e-14);
	assert_rel(fs_thrust_peak(th), 100, 0);
	fs_thrust_free(&th);
}

static void csv_accepts_whitespace_and_semicolon_separators(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	assert_int_equal(fs_test_load_curve(data_path("curve_separators.csv"), NULL, FS_INTERP_STEFFEN, &th, NULL, &err), FS_OK);
	assert_rel(fs_thrust_eval(th, 0.1), 100, 1e-14);
	assert_rel(fs_thrust_eval(th, 0.5), 80, 1e-14);
	assert_rel(fs_thrust_burn_end(th), 1.0, 0);
	fs_thrust_free(&th);
}

static void csv_bad_files_name_path_line_and_problem(void **state)
{
	(void)state;
	expect_file_error("bad_dup_time.csv", 0, "4", "duplicate time 0.25 s");
	expect_file_error("bad_decreasing_time.csv", 0, "5", "strictly increase");
	expect_file_error("bad_number.csv", 0, "3", "thrust: cannot parse '1O'");
	expect_file_error("bad_missing_column.csv", 0, "3",
			  "missing thrust column");
	expect_file_error("bad_negative_thrust.csv", 0, "2", "thrust -3");
	expect_file_error("one_point.csv", 0, "2", "at least 2 points");
}

static void csv_missing_file_is_io_error(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	/* a missing input file is bad input (exit 2), as for every command
	   (docs/robustness.md: one exit code per fault class) */
	assert_int_equal(fs_test_load_curve(data_path("no_such_file.csv"), NULL, FS_INTERP_LINEAR, &th, NULL, &err),
			 FS_ERR_INPUT);
	assert_null(th);
	assert_contains(err.msg, "no_such_file.csv");
	assert_contains(err.msg, "No such file");
}

/* ---- RASP .eng ---------------------------------------------------------- */

static void eng_first_motor_by_default_with_header_info(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_eng_info info;
	fs_error err;
	fs_error_clear(&err);
	assert_int_equal(fs_test_load_curve(data_path("motors.eng"), NULL,
					    FS_INTERP_LINEAR, &th, &info, &err),
			 FS_OK);
	assert_string_equal(info.name, "C6");
	assert_string_equal(info.delays, "0-3-5-7");
	assert_string_equal(info.manufacturer, "Estes");
	assert_rel(info.diameter_mm, 18, 0);
	assert_rel(info.length_mm, 70, 0);
	assert_rel(info.prop_mass_kg, 0.0108, 0);
	assert_rel(info.total_mass_kg, 0.0231, 0);
	/* implicit (0, 0) start, 24 file points */
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 25);
	assert_true(bp[0] == 0 && fs_thrust_eval(th, 0) == 0);
	assert_rel(fs_thrust_eval(th, 0.0155), 0.473, 1e-12);
	assert_rel(fs_thrust_peak(th), 14.09, 0);
	assert_rel(fs_thrust_burn_end(th), 1.86, 0);
	double total = fs_thrust_total_impulse(th);
	assert_true(total > 8.0 && total < 10.5); /* a C motor: 5-10 N s */
	fs_thrust_free(&th);

	fs_error_clear(&err);
	assert_int_equal(fs_test_load_curve(data_path("motors.eng"), "",
					    FS_INTERP_STEFFEN, &th, NULL, &err),
			 FS_OK);
	assert_rel(fs_thrust_peak(th), 14.09, 0);
	fs_thrust_free(&th);
}

static void eng_multi_motor_selection_by_name(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_eng_info info;
	fs_error err;
	assert_int_equal(fs_test_load_curve(data_path("motors.eng"), "TEST-A",
					    FS_INTERP_LINEAR, &th, &info, &err),
			 FS_OK);
	assert_string_equal(info.name, "TEST-A");
	assert_string_equal(info.delays, "P");
	/* first point at t = 0 given: no point inserted, trailing ';' stripped */
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 4);
	assert_rel(fs_thrust_eval(th, 0), 2, 0);
	assert_rel(fs_thrust_total_impulse(th), 0.6 + 2.0 + 0.5, 1e-14);
	fs_thrust_free(&th);

	assert_int_equal(fs_test_load_curve(data_path("motors.eng"), "D21T",
					    FS_INTERP_LINEAR, &th, &info, &err),
			 FS_OK);
	assert_string_equal(info.manufacturer, "AT");
	assert_int_equal(fs_thrust_breakpoints(th, &bp), 5);
	assert_rel(fs_thrust_eval(th, 0.005), 15, 1e-14); /* (0,0) inserted */
	fs_thrust_free(&th);
}

static void eng_unknown_motor_lists_available_names(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	assert_int_equal(fs_test_load_curve(data_path("motors.eng"), "c6",
					    FS_INTERP_LINEAR, &th, NULL, &err),
			 FS_ERR_INPUT);
	assert_null(th);
	assert_contains(err.msg, "motors.eng:44: no motor named c6 (thrust.motor");
	assert_contains(err.msg, "C6, TEST-A, D21T");
}

static void eng_bad_files_name_path_line_and_problem(void **state)
{
	(void)state;
	expect_file_error("bad_dup_time.eng", 1, "5", "duplicate time 0.2 s");
	expect_file_error("bad_decreasing_time.eng", 1, "4", "strictly increase");
	expect_file_error("bad_prop_gt_total.eng", 1, "3",
			  "propellant_mass 0.03 kg exceeds total_mass 0.02 kg");
	expect_file_error("bad_no_last_zero.eng", 1, "5", "end with zero thrust");
	expect_file_error("bad_header.eng", 1, "2",
			  "expected 7 fields: name diameter length delays "
			  "propellant_mass total_mass manufacturer");
	expect_file_error("bad_nonpositive_mass.eng", 1, "1",
			  "propellant_mass must be > 0");
	expect_file_error("bad_no_points.eng", 1, "2", "no data points");
}

/* ---- spec tables -------------------------------------------------------- */

static void spec_table_applies_scale_and_time_scale(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_TABLE;
	snprintf(s.file, sizeof s.file, "%s", data_path("curve_header.csv"));
	s.system = FS_UNITS_N_M_S; /* the file's N, unconverted */
	s.scale = 2;
	s.time_scale = 0.5;
	fs_thrust *th = make(&s);
	assert_rel(fs_thrust_eval(th, 0.05), 200, 1e-14);
	assert_rel(fs_thrust_burn_end(th), 0.5, 0);
	assert_rel(fs_thrust_total_impulse(th), 61, 1e-14); /* 2 * 0.5 * 61 */
	fs_thrust_free(&th);

	/* zero scale and time scale mean 1; .eng by extension */
	snprintf(s.file, sizeof s.file, "%s", data_path("motors.eng"));
	snprintf(s.motor, sizeof s.motor, "TEST-A");
	s.scale = 0;
	s.time_scale = 0;
	th = make(&s);
	assert_rel(fs_thrust_total_impulse(th), 3.1, 1e-14);
	fs_thrust_free(&th);

	s.scale = -1;
	expect_spec_error(&s, "thrust.scale:", "> 0");
	s.scale = 1;
	snprintf(s.motor, sizeof s.motor, "NOPE");
	expect_spec_error(&s, "motors.eng:44: no motor named NOPE (thrust.motor", "C6");
}

/* ---- mass depletion ----------------------------------------------------- */

static void chapter_vii_mass_depletion_eq_7_14(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(2800, 0.001, 0.001, 2800, 0);
	fs_thrust *th = make(&s);
	fs_deplete d = {.kind = FS_DEPLETE_ISP, .m0 = 0.518, .isp_s = 250,
			.g = 386};
	fs_error err;
	fs_error_clear(&err);
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_OK);
	assert_rel(fs_motor_mass(&d, th, 0), 0.518, 0);
	assert_rel(fs_motor_mass(&d, th, 5.0), 0.518 - 2800 * 1.036e-5, 1e-3);
	assert_rel(fs_motor_mass(&d, th, 5.0), 0.518 - 2800.0 / (250 * 386),
		   1e-12);
	assert_rel(fs_motor_mass(&d, th, 0.5),
		   0.518 - fs_thrust_impulse(th, 0.5) / (250 * 386), 1e-14);
	fs_thrust_free(&th);
}

static void burn_rate_mass_clamps_to_burn_and_step_depletes_forever(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_PULSE;
	s.peak = 10;
	s.start_s = 1;
	s.duration_s = 2;
	fs_thrust *th = make(&s);
	fs_deplete d = {.kind = FS_DEPLETE_BURN_RATE, .m0 = 1, .burn_rate = 0.1};
	assert_rel(fs_motor_mass(&d, th, 0.5), 1, 0);
	assert_rel(fs_motor_mass(&d, th, 2), 0.9, 1e-14);
	assert_rel(fs_motor_mass(&d, th, 50), 0.8, 1e-14);
	fs_thrust_free(&th);

	s.shape = FS_THRUST_STEP;
	th = make(&s);
	assert_rel(fs_motor_mass(&d, th, 6), 0.5, 1e-14);
	assert_rel(fs_motor_mass(&d, th, 21), -1, 1e-14);
	fs_error err;
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_OK);
	fs_thrust_free(&th);
}

static void propellant_mass_spreads_over_impulse(void **state)
{
	(void)state;
	const double t[] = {0, 1, 2};
	const double f[] = {0, 10, 0};
	fs_thrust *th = table(t, f, 3, FS_INTERP_LINEAR);
	fs_deplete d = {.kind = FS_DEPLETE_PROPELLANT, .m0 = 0.03,
			.m_prop = 0.01};
	fs_error err;
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_OK);
	assert_rel(fs_motor_mass(&d, th, 1), 0.025, 1e-14);
	assert_rel(fs_motor_mass(&d, th, 9), 0.02, 1e-14);
	d.kind = FS_DEPLETE_NONE;
	assert_rel(fs_motor_mass(&d, th, 9), 0.03, 0);
	fs_thrust_free(&th);
}

static void mass_check_rejects_mass_reaching_zero(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(2800, 0.001, 0.001, 2800, 0);
	fs_thrust *th = make(&s);
	fs_deplete d = {.kind = FS_DEPLETE_ISP, .m0 = 0.01, .isp_s = 250,
			.g = 386};
	fs_error err;
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.isp: motor mass would reach -0.01902");
	assert_contains(err.msg, "end of the burn (t = 1.001 s)");
	d = (fs_deplete){.kind = FS_DEPLETE_BURN_RATE, .m0 = 0.5, .burn_rate = 1};
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.burn_rate:");
	fs_thrust_free(&th);
}

static void mass_check_rejects_bad_parameters(void **state)
{
	(void)state;
	fs_thrust_spec s = trapezoid_spec(10, 0.1, 0.1, 0, 1);
	fs_thrust *th = make(&s);
	fs_error err;
	fs_deplete d = {.kind = FS_DEPLETE_ISP, .m0 = 0, .isp_s = 250, .g = 9.81};
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.m0:");
	d.m0 = 1;
	d.isp_s = -5;
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.isp:");
	d.isp_s = 200;
	d.g = 0;
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.g:");
	d = (fs_deplete){.kind = FS_DEPLETE_BURN_RATE, .m0 = 1, .burn_rate = -1};
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.burn_rate:");
	d = (fs_deplete){.kind = FS_DEPLETE_PROPELLANT, .m0 = 1, .m_prop = 1};
	assert_int_equal(fs_motor_mass_check(&d, th, &err), FS_ERR_INPUT);
	assert_contains(err.msg, "motor.m_prop:");
	fs_thrust_free(&th);
}

/* ---- lifetime ----------------------------------------------------------- */

static void clone_is_deep_and_free_nulls_pointer(void **state)
{
	(void)state;
	const double t[] = {0, 0.1, 0.4, 0.5};
	const double f[] = {0, 8, 6, 0};
	fs_thrust *a = table(t, f, 4, FS_INTERP_STEFFEN);
	fs_thrust *b = fs_thrust_clone(a);
	assert_non_null(b);
	double v = fs_thrust_eval(a, 0.25), i = fs_thrust_impulse(a, 0.3);
	fs_thrust_free(&a);
	assert_null(a);
	assert_rel(fs_thrust_eval(b, 0.25), v, 0);
	assert_rel(fs_thrust_impulse(b, 0.3), i, 0);
	const double *bp;
	assert_int_equal(fs_thrust_breakpoints(b, &bp), 2);
	assert_rel(bp[1], 0.5, 0);
	fs_thrust_free(&b);

	fs_thrust_spec s = trapezoid_spec(10, 0.1, 0.1, 0, 1);
	a = make(&s);
	b = fs_thrust_clone(a);
	fs_thrust_free(&a);
	assert_int_equal(fs_thrust_breakpoints(b, &bp), 4);
	assert_rel(fs_thrust_total_impulse(b), 9, 1e-14);
	fs_thrust_free(&b);
	fs_thrust_free(&b);
	fs_thrust_free(NULL);
	assert_null(fs_thrust_clone(NULL));
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(trapezoid_impulse_equals_2800_kroeger_fig_7_4),
		cmocka_unit_test(trapezoid_burn_time_sets_plateau),
		cmocka_unit_test(trapezoid_impulse_matches_numeric_quadrature),
		cmocka_unit_test(trapezoid_needs_exactly_one_of_impulse_and_burn_time),
		cmocka_unit_test(trapezoid_negative_plateau_names_field),
		cmocka_unit_test(trapezoid_zero_plateau_merges_breakpoints),
		cmocka_unit_test(shape_fields_are_validated_and_named),
		cmocka_unit_test(step_breakpoint_infinite_impulse_and_burn_end),
		cmocka_unit_test(pulse_breakpoints_and_right_continuity),
		cmocka_unit_test(linear_table_eval_and_impulse_exact),
		cmocka_unit_test(table_thrust_is_zero_outside_knots),
		cmocka_unit_test(linear_table_breakpoints_are_every_knot),
		cmocka_unit_test(table_rejects_bad_points),
		cmocka_unit_test(steffen_needs_three_points),
		cmocka_unit_test(steffen_monotone_table_has_no_overshoot),
		cmocka_unit_test(steffen_impulse_equals_gsl_integral),
		cmocka_unit_test(csv_header_comments_and_blank_lines_are_skipped),
		cmocka_unit_test(csv_accepts_whitespace_and_semicolon_separators),
		cmocka_unit_test(csv_bad_files_name_path_line_and_problem),
		cmocka_unit_test(csv_missing_file_is_io_error),
		cmocka_unit_test(eng_first_motor_by_default_with_header_info),
		cmocka_unit_test(eng_multi_motor_selection_by_name),
		cmocka_unit_test(eng_unknown_motor_lists_available_names),
		cmocka_unit_test(eng_bad_files_name_path_line_and_problem),
		cmocka_unit_test(spec_table_applies_scale_and_time_scale),
		cmocka_unit_test(chapter_vii_mass_depletion_eq_7_14),
		cmocka_unit_test(burn_rate_mass_clamps_to_burn_and_step_depletes_forever),
		cmocka_unit_test(propellant_mass_spreads_over_impulse),
		cmocka_unit_test(mass_check_rejects_mass_reaching_zero),
		cmocka_unit_test(mass_check_rejects_bad_parameters),
		cmocka_unit_test(clone_is_deep_and_free_nulls_pointer),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
