/*
 * test_tune.c - NLopt tuning of the pre-firing balance: with a known
 * force-transducer bias, tuning e for x0_final_abs lands where a bisection
 * over e puts the zero of x0_final (Chapter VII: "prefiring balance such
 * that the servo actuator may be placed in an optimum initial position").
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "model/preset.h"
#include "sim/run.h"
#include "engines/tune.h"
#include "test-config.h"
#include "test-util.h"

static fs_config cfg;

static int load(void **state)
{
	(void)state;
	fs_error err;
	if (fs_preset_load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &cfg, &err) ||
	    fs_preset_set(&cfg, "sensors.force_bias=30", &err) ||
	    fs_preset_set(&cfg, "run.duration=2", &err) ||
	    fs_preset_finish(&cfg, &err)) {
		print_error("%s\n", err.msg);
		return -1;
	}
	return 0;
}

static double x0_final_at(double e)
{
	fs_config c = cfg;
	fs_error err;
	char buf[64];
	snprintf(buf, sizeof buf, "reference.e=%.17g", e);
	fs_run *r;
	fs_summary s;
	if (fs_preset_set(&c, buf, &err) || fs_preset_finish(&c, &err) ||
	    fs_run_create(&c, c.run.mode, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(r, &s);
	fs_run_free(&r);
	return s.x0_final;
}

static void tune_recovers_bisected_balance_with_force_bias(void **state)
{
	(void)state;
	/* bisection on the sign of x0_final over e */
	double lo = 0.99, hi = 1.02;
	assert_true(x0_final_at(lo) > 0 && x0_final_at(hi) < 0);
	while (hi - lo > 1e-7) {
		double mid = 0.5 * (lo + hi);
		if (x0_final_at(mid) > 0)
			lo = mid;
		else
			hi = mid;
	}
	fs_tune_var v = {"reference.e", 0.99, 1.02, 0.998};
	fs_tune_opts o;
	fs_tune_opts_default(&o);
	fs_tune_result r;
	fs_error err;
	if (fs_tune_run(&cfg, &v, 1, "x0_final_abs", &o, NULL, &r, &err))
		fail_msg("%s", err.msg);
	if (!(fabs(r.x_opt[0] - 0.5 * (lo + hi)) < 1e-5))
		fail_msg("tune e = %.8f, bisection %.8f", r.x_opt[0], 0.5 * (lo + hi));
	assert_true(r.evaluations <= 60);
	assert_int_equal((int)r.n_history, r.evaluations);
	/* the recorded optimum is the best of the history */
	for (size_t i = 0; i < r.n_history; i++)
		assert_true(r.history[i].objective >= r.objective);
	fs_tune_result_clear(&r);
}

static void global_algorithm_and_bad_arguments(void **state)
{
	(void)state;
	fs_tune_var v = {"reference.e", 0.99, 1.02, 1.0};
	fs_tune_opts o;
	fs_tune_opts_default(&o);
	o.algorithm = FS_TUNE_DIRECT_L;
	o.max_evals = 40;
	fs_tune_result r;
	fs_error err;
	assert_int_equal(fs_tune_run(&cfg, &v, 1, "x0_final_abs", &o, NULL, &r, &err), FS_OK);
	assert_true(r.evaluations <= 40 && r.objective < 2e-3);
	fs_tune_result_clear(&r);
	assert_int_equal(fs_tune_run(&cfg, &v, 1, "x0_nonsense", &o, NULL, &r, &err),
			 FS_ERR_INPUT);
	fs_tune_var bad = {"reference.e", 1.0, 0.9, 1.0};
	assert_int_equal(fs_tune_run(&cfg, &bad, 1, "x0_pp", &o, NULL, &r, &err),
			 FS_ERR_INPUT);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(tune_recovers_bisected_balance_with_force_bias),
		cmocka_unit_test(global_algorithm_and_bad_arguments),
	};
	return cmocka_run_group_tests(tests, load, NULL);
}
