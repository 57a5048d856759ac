/*
 * test_lint.c - thrust-curve lint: every problem of a crafted RASP and CSV
 * file reported with its line in one pass; burn time above 5 % of peak.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "files/lint.h"
#include "test-config.h"
#include "test-util.h"

static bool has(const fs_lint_report *r, int line, const char *needle)
{
	for (size_t i = 0; i < r->n; i++)
		if (r->f[i].line == line && strstr(r->f[i].msg, needle))
			return true;
	return false;
}

static void rasp_file_lists_every_problem_with_its_line(void **state)
{
	(void)state;
	fs_lint_report r;
	fs_error err;
	assert_int_equal(fs_lint_file(fs_test_path(FS_TESTDATA_DIR, "lint/many-problems.eng"),
				      &r, &err), FS_OK);
	assert_true(has(&r, 3, "header has 6 fields"));
	assert_true(has(&r, 7, "propellant_mass 0.03 kg exceeds total_mass"));
	assert_true(has(&r, 9, "duplicate time"));
	assert_true(has(&r, 10, "before the previous time"));
	assert_true(has(&r, 11, "negative thrust"));
	assert_true(has(&r, 12, "must end with zero thrust"));
	assert_int_equal(r.errors, 6);
	assert_int_equal(r.motors, 3);
}

static void csv_file_lists_every_problem_with_its_line(void **state)
{
	(void)state;
	fs_lint_report r;
	fs_error err;
	assert_int_equal(fs_lint_file(fs_test_path(FS_TESTDATA_DIR, "lint/many-problems.csv"),
				      &r, &err), FS_OK);
	assert_true(has(&r, 5, "duplicate time"));
	assert_true(has(&r, 6, "before the previous time"));
	assert_true(has(&r, 7, "negative thrust"));
	assert_true(has(&r, 8, "cannot parse 'abc'"));
	assert_true(has(&r, 9, "not zero"));
	assert_int_equal(r.errors, 4);
	assert_int_equal(r.warnings, 1);
}

/* A file that cannot be opened is bad input (exit 2) everywhere, like a
 * missing preset (docs/robustness.md: one exit code per fault class). */
static void good_files_are_clean_and_missing_is_input_error(void **state)
{
	(void)state;
	fs_lint_report r;
	fs_error err;
	assert_int_equal(fs_lint_file(fs_test_path(FS_TESTDATA_DIR, "thrust/motors.eng"),
				      &r, &err), FS_OK);
	assert_int_equal(r.errors + r.warnings, 0);
	assert_int_equal(fs_lint_file("/no/such/file.csv", &r, &err), FS_ERR_INPUT);
}

/* Burn time is the span above 5 % of peak: a trapezoid of rise and fall
 * 0.1 s and burn 1.0 s loses 0.005 s at each end. */
static void burn_time_above_5_percent_of_peak(void **state)
{
	(void)state;
	fs_thrust_spec sp;
	fs_thrust_spec_default(&sp);
	sp.shape = FS_THRUST_TRAPEZOID;
	sp.peak = 1000;
	sp.rise_s = sp.fall_s = 0.1;
	sp.burn_time_s = 1.0;
	fs_thrust *th;
	fs_error err;
	assert_int_equal(fs_thrust_create(&sp, &th, &err), FS_OK);
	assert_rel(fs_thrust_burn_time(th), 0.99, 1e-5);
	fs_thrust_free(&th);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(rasp_file_lists_every_problem_with_its_line),
		cmocka_unit_test(csv_file_lists_every_problem_with_its_line),
		cmocka_unit_test(good_files_are_clean_and_missing_is_input_error),
		cmocka_unit_test(burn_time_above_5_percent_of_peak),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
