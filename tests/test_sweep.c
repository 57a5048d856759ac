/*
 * test_sweep.c - parameter grids: the same numbers whatever the thread
 * count, Figure 7-14's monotone effect of e on the drift, cancellation that
 * keeps the finished points, and the axis syntax.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "model/preset.h"
#include "engines/sweep.h"
#include "test-config.h"
#include "test-util.h"

static fs_config cfg;

static int load(void **state)
{
	(void)state;
	fs_error err;
	if (fs_preset_load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &cfg, &err)) {
		print_error("%s\n", err.msg);
		return -1;
	}
	cfg.run.duration_s = 1.0;
	cfg.run.output_rate_hz = 500;
	return 0;
}

static fs_sweep *make(const char *axis, const char *metric)
{
	fs_sweep_axis ax;
	fs_error err;
	if (fs_sweep_axis_parse(axis, &ax, &err))
		fail_msg("%s", err.msg);
	const char *m[] = {metric};
	fs_sweep *sw;
	if (fs_sweep_create(&cfg, &ax, 1, m, 1, &sw, &err))
		fail_msg("%s", err.msg);
	fs_sweep_axis_clear(&ax);
	return sw;
}

static void results_identical_for_1_2_and_3_threads(void **state)
{
	(void)state;
	double first[9];
	for (int threads = 1; threads <= 3; threads++) {
		fs_sweep *sw = make("reference.e=0.996:1.004:9", "x0_final");
		fs_error err;
		assert_int_equal(fs_sweep_run(sw, threads, NULL, NULL, NULL, &err), FS_OK);
		for (size_t i = 0; i < 9; i++) {
			double v = fs_sweep_metric(sw, i, 0);
			if (threads == 1)
				first[i] = v;
			else
				assert_true(v == first[i]); /* bit for bit */
		}
		fs_sweep_free(&sw);
	}
}

/* Figure 7-14: e below 1 drifts the vehicle up, above 1 down; x0_final
 * falls monotonically with e. */
static void e_sweep_moves_drift_monotonically_fig_7_14(void **state)
{
	(void)state;
	fs_sweep *sw = make("reference.e=0.99:1.01:11", "x0_final");
	fs_error err;
	assert_int_equal(fs_sweep_run(sw, 0, NULL, NULL, NULL, &err), FS_OK);
	for (size_t i = 1; i < 11; i++)
		assert_true(fs_sweep_metric(sw, i, 0) < fs_sweep_metric(sw, i - 1, 0));
	assert_true(fabs(fs_sweep_param(sw, 5, 0) - 1.0) < 1e-15);
	fs_sweep_free(&sw);
}

static volatile int stop;

static void stop_after_three(size_t done, size_t total, void *ud)
{
	(void)total, (void)ud;
	if (done >= 3)
		stop = 1;
}

static void cancel_keeps_finished_points(void **state)
{
	(void)state;
	fs_sweep *sw = make("reference.e=0.99,0.995,1,1.005,1.01,1.015,1.02,1.025", "x0_pp");
	fs_error err;
	stop = 0;
	assert_int_equal(fs_sweep_run(sw, 1, &stop, stop_after_three, NULL, &err),
			 FS_ERR_CANCELLED);
	size_t done = 0;
	for (size_t i = 0; i < fs_sweep_n_points(sw); i++)
		if (fs_sweep_point_done(sw, i)) {
			done++;
			assert_true(isfinite(fs_sweep_metric(sw, i, 0)));
		} else {
			assert_true(isnan(fs_sweep_metric(sw, i, 0)));
		}
	assert_true(done >= 3 && done < 8);
	fs_sweep_free(&sw);
}

static void axis_syntax_and_errors(void **state)
{
	(void)state;
	fs_sweep_axis ax;
	fs_error err;
	assert_int_equal(fs_sweep_axis_parse("stabilizer.omega=10,20,40", &ax, &err), FS_OK);
	assert_int_equal(ax.n, 3);
	assert_rel(ax.values[2], 40, 1e-15);
	fs_sweep_axis_clear(&ax);
	assert_int_equal(fs_sweep_axis_parse("reference.e=1:2:0", &ax, &err), FS_ERR_INPUT);
	assert_int_equal(fs_sweep_axis_parse("reference.e", &ax, &err), FS_ERR_INPUT);
	assert_int_equal(fs_sweep_axis_parse("reference.e=1,x", &ax, &err), FS_ERR_INPUT);
	assert_int_equal(fs_sweep_axis_parse("no.such=1:2:3", &ax, &err), FS_OK);
	const char *m[] = {"x0_pp"};
	fs_sweep *sw;
	assert_int_equal(fs_sweep_create(&cfg, &ax, 1, m, 1, &sw, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "no.such"));
	const char *bad[] = {"x0_peak"};
	fs_sweep_axis_clear(&ax);
	assert_int_equal(fs_sweep_axis_parse("reference.e=1:2:3", &ax, &err), FS_OK);
	assert_int_equal(fs_sweep_create(&cfg, &ax, 1, bad, 1, &sw, &err), FS_ERR_INPUT);
	fs_sweep_axis_clear(&ax);
}

/* Figures B-5 to B-7: on the Appendix B two-mass model with the simple
 * stabilizer, the low-frequency amplitude falls to zero and reverses sense
 * as e passes the tuned value, for each S_k (an e x S_k grid). */
static void appb_amplitude_reverses_sense_through_tuned_e_figs_b5_b7(void **state)
{
	(void)state;
	fs_config c;
	fs_error err;
	if (fs_preset_load(FS_PRESETS_DIR "/kroeger-appb-stability.yaml", &c, &err))
		fail_msg("%s", err.msg);
	c.run.duration_s = 1.5;
	fs_sweep_axis ax[2];
	assert_int_equal(fs_sweep_axis_parse("stabilizer.sk=1.01,1.03", &ax[0], &err), FS_OK);
	assert_int_equal(fs_sweep_axis_parse("reference.e=0.995:1.005:11", &ax[1], &err), FS_OK);
	const char *m[] = {"drift_signed"};
	fs_sweep *sw;
	assert_int_equal(fs_sweep_create(&c, ax, 2, m, 1, &sw, &err), FS_OK);
	assert_int_equal(fs_sweep_run(sw, 0, NULL, NULL, NULL, &err), FS_OK);
	for (int k = 0; k < 2; k++) {
		double prev = -INFINITY;
		int changes = 0;
		for (size_t j = 0; j < 11; j++) {
			double a = fs_sweep_metric(sw, (size_t)k * 11 + j, 0);
			assert_true(a > prev); /* monotone in e */
			if (j && (a > 0) != (prev > 0))
				changes++;
			prev = a;
		}
		assert_int_equal(changes, 1);
	}
	fs_sweep_free(&sw);
	fs_sweep_axis_clear(&ax[0]);
	fs_sweep_axis_clear(&ax[1]);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(results_identical_for_1_2_and_3_threads),
		cmocka_unit_test(e_sweep_moves_drift_monotonically_fig_7_14),
		cmocka_unit_test(cancel_keeps_finished_points),
		cmocka_unit_test(axis_syntax_and_errors),
		cmocka_unit_test(appb_amplitude_reverses_sense_through_tuned_e_figs_b5_b7),
	};
	return cmocka_run_group_tests(tests, load, NULL);
}
