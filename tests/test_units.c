/*
 * test_units.c - files from outside are converted to the model's units on
 * load (docs/design.md §3): RASP .eng thrust in N and masses in kg (the format of
 * thrustcurve.org's RASP files), a CSV's units from its header or
 * thrust.units, a table with unknown units refused for an N-m-s model;
 * and the one burn-time definition.  The C6 of tests/data/thrust/motors.eng
 * has total impulse 8.8172 N*s (the trapezoid sum of its points), which is
 * 1.9822 lbf*s at 1 lbf = 4.4482216152605 N.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "test-config.h"
#include "test-util.h"

#include "files/lint.h"
#include "model/thrust.h"
#include "base/units.h"

static const char *eng(void)
{
	return fs_test_path(FS_TESTDATA_DIR, "thrust/motors.eng");
}

static const char *units_file(const char *name)
{
	return fs_test_path(FS_TESTDATA_DIR "/units", name);
}

static fs_status load(const char *path, fs_units u, const char *declared,
		      fs_thrust **th, fs_thrust_source *src, fs_error *err)
{
	fs_thrust_file_opts o;
	fs_thrust_file_opts_default(&o);
	o.system = u;
	o.g = u == FS_UNITS_N_M_S ? FS_G_M_PER_S2 : FS_G_IN_PER_S2;
	o.units = declared;
	return fs_thrust_load_file(path, &o, th, src, err);
}

static void c6_impulse_is_8_8172_ns_and_1_9822_lbfs(void **state)
{
	(void)state;
	fs_thrust *n = NULL, *lb = NULL;
	fs_thrust_source src;
	fs_error err;
	assert_int_equal(load(eng(), FS_UNITS_N_M_S, NULL, &n, &src, &err), FS_OK);
	assert_rel(fs_thrust_total_impulse(n), 8.8172, 5e-5);
	assert_rel(fs_thrust_peak(n), 14.09, 1e-14);
	assert_string_equal(src.file_force, "N");
	assert_int_equal(load(eng(), FS_UNITS_LBF_IN_S, NULL, &lb, &src, &err), FS_OK);
	assert_rel(fs_thrust_total_impulse(lb), 1.9822, 5e-5);
	assert_rel(fs_thrust_total_impulse(lb) * FS_N_PER_LBF,
		   fs_thrust_total_impulse(n), 1e-14);
	assert_rel(fs_thrust_peak(lb), 14.09 / 4.4482216152605, 1e-14);
	assert_rel(src.factor, 1 / 4.4482216152605, 1e-15);
	/* masses: 0.0108 kg weighs 0.0238099 lbf; over g = 386.08858 in/s^2 */
	assert_rel(src.prop_mass, 0.0108 * 2.2046226218487757 / 386.08858, 1e-14);
	assert_rel(src.eng.prop_mass_kg, 0.0108, 0);
	fs_thrust_free(&n);
	fs_thrust_free(&lb);
}

static void csv_header_units_are_converted(void **state)
{
	(void)state;
	fs_thrust *a = NULL, *b = NULL, *c = NULL;
	fs_thrust_source src;
	fs_error err;
	assert_int_equal(load(eng(), FS_UNITS_LBF_IN_S, NULL, &a, NULL, &err), FS_OK);
	/* time_s,thrust_lbf: already lbf */
	assert_int_equal(load(units_file("c6_lbf.csv"), FS_UNITS_LBF_IN_S, NULL,
			      &b, &src, &err), FS_OK);
	assert_string_equal(src.file_force, "lbf");
	assert_rel(fs_thrust_total_impulse(b), fs_thrust_total_impulse(a), 1e-12);
	/* time [ms], thrust [N] */
	assert_int_equal(load(units_file("c6_ms_N.csv"), FS_UNITS_LBF_IN_S, NULL,
			      &c, &src, &err), FS_OK);
	assert_rel(fs_thrust_total_impulse(c), fs_thrust_total_impulse(a), 1e-12);
	assert_rel(fs_thrust_burn_end(c), 1.86, 1e-12);
	fs_thrust_free(&a);
	fs_thrust_free(&b);
	fs_thrust_free(&c);
}

static void undeclared_units_lbf_only_and_thrust_units(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_thrust_source src;
	fs_error err;
	const char *raw = units_file("c6_as_lbf.csv");
	/* lbf model: taken as lbf, and said so */
	assert_int_equal(load(raw, FS_UNITS_LBF_IN_S, NULL, &th, &src, &err), FS_OK);
	assert_string_equal(src.file_force, "");
	assert_rel(fs_thrust_total_impulse(th), 8.8172, 5e-5);
	fs_thrust_free(&th);
	/* N-m-s model: refused, naming the fixes */
	assert_int_equal(load(raw, FS_UNITS_N_M_S, NULL, &th, &src, &err), FS_ERR_INPUT);
	assert_null(th);
	assert_non_null(strstr(err.msg, "does not say its units"));
	assert_non_null(strstr(err.msg, "thrust.units"));
	/* thrust.units = N declares them */
	assert_int_equal(load(raw, FS_UNITS_LBF_IN_S, "N", &th, &src, &err), FS_OK);
	assert_rel(fs_thrust_total_impulse(th), 1.9822, 5e-5);
	fs_thrust_free(&th);
	/* contradicting the header, or unknown */
	assert_int_equal(load(units_file("c6_lbf.csv"), FS_UNITS_LBF_IN_S, "N", &th,
			      &src, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "contradicts"));
	assert_int_equal(load(raw, FS_UNITS_LBF_IN_S, "stone", &th, &src, &err),
			 FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "N, kN, lbf"));
	assert_int_equal(load(units_file("bad_unit.csv"), FS_UNITS_LBF_IN_S, NULL,
			      &th, &src, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "bad_unit.csv:1:8: thrust column"));
	assert_int_equal(load(units_file("c6.txt"), FS_UNITS_LBF_IN_S, NULL, &th,
			      &src, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "unknown file type"));
}

/* One burn time: the span above 5 % of peak, exact on each piece.  The
 * C6's last point above 0.7045 N (5 % of 14.09) is inside 1.847 ... 1.860
 * and its first inside 0.031 ... 0.092. */
static void burn_time_one_definition(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	assert_int_equal(load(eng(), FS_UNITS_N_M_S, NULL, &th, NULL, &err), FS_OK);
	double lvl = 0.05 * 14.09;
	double on = 0.0 + 0.031 * lvl / 0.946; /* (0,0)-(0.031,0.946) */
	double off = 1.847 + 0.013 * (1.325 - lvl) / 1.325;
	assert_rel(fs_thrust_burn_time(th), off - on, 1e-12);
	fs_thrust_free(&th);
	fs_thrust_spec sp;
	fs_thrust_spec_default(&sp);
	sp.shape = FS_THRUST_PULSE;
	sp.peak = 10;
	sp.duration_s = 0.25;
	assert_int_equal(fs_thrust_create(&sp, &th, &err), FS_OK);
	assert_rel(fs_thrust_burn_time(th), 0.25, 1e-15);
	fs_thrust_free(&th);
	sp.shape = FS_THRUST_STEP;
	assert_int_equal(fs_thrust_create(&sp, &th, &err), FS_OK);
	assert_true(isinf(fs_thrust_burn_time(th)));
	fs_thrust_free(&th);
}

/* Loader and lint read a file with one parser: the loader's error is the
 * lint's first. */
static void loader_error_is_the_lints_first(void **state)
{
	(void)state;
	const char *p = fs_test_path(FS_TESTDATA_DIR, "lint/many-problems.eng");
	fs_lint_report r;
	fs_thrust *th = NULL;
	fs_error err, e2;
	assert_int_equal(fs_lint_file(p, &r, &err), FS_OK);
	assert_int_equal(load(p, FS_UNITS_N_M_S, NULL, &th, NULL, &e2), FS_ERR_INPUT);
	assert_true(r.n > 0);
	assert_non_null(strstr(e2.msg, r.f[0].msg));
	char where[64];
	snprintf(where, sizeof where, ":%d:", r.f[0].line);
	assert_non_null(strstr(e2.msg, where));
	assert_int_equal(fs_lint_file(units_file("c6.txt"), &r, &err), FS_ERR_INPUT);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(c6_impulse_is_8_8172_ns_and_1_9822_lbfs),
		cmocka_unit_test(csv_header_units_are_converted),
		cmocka_unit_test(undeclared_units_lbf_only_and_thrust_units),
		cmocka_unit_test(burn_time_one_definition),
		cmocka_unit_test(loader_error_is_the_lints_first),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
