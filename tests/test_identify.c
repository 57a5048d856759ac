/*
 * test_identify.c - know the rig before firing (src/live/identify.h,
 * docs/live.md "Identifying the rig"): on the sim rig whose strut K_om and
 * second-order servo (Chapter VIII's 100 Hz, zeta 0.7, eq. 8.2) are 10 %
 * off the preset's and whose transport delay is one sample where the
 * preset says none, the chirp at hold recovers omega_n and zeta within
 * 1 %, K_om within 0.5 % and the delay exactly; a firing of Figure 7-15
 * with the identified values then gives the motor the continuous ideal
 * stand of that rig (x0 p-p within 0.5 % and F_max within 0.1 % at 20
 * kHz, 1 % and 0.5 % at 5 kHz).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "live/identify.h"
#include "live/live.h"
#include "model/preset.h"
#include "sim/run.h"
#include "test-config.h"
#include "test-util.h"

static fs_config cfg; /* what the preset believes                        */
static fs_config rig; /* what the sim rig is                             */

static double rel(double a, double b) { return fabs(a / b - 1); }

static int setup(void **state)
{
	(void)state;
	if (fs_test_load_preset(fs_test_path(FS_PRESETS_DIR, "kroeger-ch7.yaml"), &cfg))
		return -1;
	cfg.actuator.kind = FS_ACT_SECOND_ORDER;
	cfg.actuator.bandwidth_hz = 100;
	cfg.actuator.zeta = 0.7;
	cfg.live.delay_samples = 0;
	cfg.live.rate_limit = 15; /* the command leads the servo (docs/live.md) */
	rig = cfg;
	rig.model.kom *= 1.1;
	rig.actuator.bandwidth_hz *= 1.1;
	rig.actuator.zeta *= 1.1;
	rig.live.delay_samples = 1;
	return 0;
}

static fs_identify_result id;

static void identify_recovers_the_rig(void **state)
{
	(void)state;
	fs_identify_opts o = {.rig = "sim", .rig_cfg = &rig, .rate_hz = 20000};
	fs_error err;
	assert_int_equal(fs_identify_run(&cfg, &o, &id, &err), FS_OK);
	print_message("identify: K_om %.6g +- %.2g (true %.6g), f_n %.6g +- %.2g Hz "
		      "(true %.6g), zeta %.6g +- %.2g (true %.6g), delay %ld (true %ld, "
		      "next-best error x %.3g); chirp %.3g in, %.3g..%.3g Hz\n",
		      id.kom, id.kom_ci, rig.model.kom, id.wn_hz, id.wn_ci_hz,
		      rig.actuator.bandwidth_hz, id.zeta, id.zeta_ci, rig.actuator.zeta,
		      id.delay, rig.live.delay_samples, id.delay_contrast, id.amplitude,
		      id.f_lo_hz, id.f_hi_hz);
	assert_int_equal(id.trip, FS_TRIP_NONE);
	assert_true(id.have_servo);
	assert_true(rel(id.kom, rig.model.kom) < 5e-3);
	assert_true(rel(id.wn_hz, rig.actuator.bandwidth_hz) < 1e-2);
	assert_true(rel(id.zeta, rig.actuator.zeta) < 1e-2);
	assert_int_equal(id.delay, rig.live.delay_samples);
	/* the intervals are real: finite, and they hold the truth */
	assert_true(id.kom_ci > 0 && fabs(id.kom - rig.model.kom) < id.kom_ci + 1e-3 * id.kom);
	assert_true(id.wn_ci_hz > 0 && id.zeta_ci > 0);
	/* the chirp stayed inside the limits it was made for */
	assert_true(id.amplitude <= 0.02 * cfg.live.stroke);
	assert_true(2 * 3.14159265358979 * id.f_hi_hz * id.amplitude < cfg.live.velocity_limit);
}

/* The interlocks are live: a force limit below what the chirp makes
 * trips it, and no estimate comes out. */
static void identify_trips_on_a_limit(void **state)
{
	(void)state;
	fs_config c = cfg;
	c.live.force_limit = 1;
	fs_identify_opts o = {.rig = "sim", .rig_cfg = &rig, .rate_hz = 20000,
			      .duration_s = 0.2};
	fs_identify_result r;
	fs_error err;
	assert_int_equal(fs_identify_run(&c, &o, &r, &err), FS_ERR_RANGE);
	assert_int_equal(r.trip, FS_TRIP_FORCE);
	assert_non_null(strstr(err.msg, "tripped"));
}

/* Firing against the same rig with the identified values. */
static void firing_with_identified_values(void **state)
{
	(void)state;
	/* the reference: the rig's own continuous ideal stand */
	fs_config t = rig;
	t.actuator.kind = FS_ACT_IDEAL;
	t.run.computer = FS_COMPUTER_CONTINUOUS;
	fs_run *run;
	fs_error err;
	fs_summary ref;
	if (fs_run_create(&t, FS_MODE_STAND, &run, &err) || fs_run_all(run, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(run, &ref);
	fs_run_free(&run);
	fs_config c = cfg;
	c.live.kom = id.kom;
	c.actuator.bandwidth_hz = id.wn_hz;
	c.actuator.zeta = id.zeta;
	c.live.delay_samples = id.delay;
	c.live.adc_bits = 0;
	fs_config r = rig;
	r.live.adc_bits = 0;
	static const double rate[] = {20000, 5000}, tx[] = {5e-3, 1e-2}, tf[] = {1e-3, 5e-3};
	for (int i = 0; i < 2; i++) {
		fs_live_opts o;
		fs_live_opts_default(&o);
		o.free_run = true;
		o.rate_hz = rate[i];
		o.rig_cfg = &r;
		fs_live_result res;
		if (fs_live_run(&c, &o, &res, &err))
			fail_msg("%s", err.msg);
		print_message("identified, %5.0f Hz: %s, x0_pp %.7f (%+.4f %% of %.7f), "
			      "F_max %.3f (%+.4f %% of %.3f)\n", rate[i],
			      res.armed ? "armed" : res.refusal, res.summary.x0_pp,
			      100 * (res.summary.x0_pp / ref.x0_pp - 1), ref.x0_pp,
			      res.summary.F_max, 100 * (res.summary.F_max / ref.F_max - 1),
			      ref.F_max);
		assert_true(res.armed && res.state == FS_LIVE_DONE && !res.trips);
		assert_true(rel(res.summary.x0_pp, ref.x0_pp) < tx[i]);
		assert_true(rel(res.summary.F_max, ref.F_max) < tf[i]);
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(identify_recovers_the_rig),
		cmocka_unit_test(identify_trips_on_a_limit),
		cmocka_unit_test(firing_with_identified_values),
	};
	return cmocka_run_group_tests(tests, setup, NULL);
}
