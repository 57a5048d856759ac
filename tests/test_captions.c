/*
 * test_captions.c - every Chapter VII and Appendix B preset runs the
 * conditions its figure's caption states (Kroeger 1964, List of Figures)
 * and the text around the figure: thrust shape, peak, rise, impulse, e, f,
 * the stabilizer's kind, mass and Omega, the run mode.  One test per
 * preset, named after its figure; the caption is quoted above each.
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
#include "test-config.h"
#include "test-util.h"

/* What a caption (and its text) fixes. */
typedef struct {
	const char *preset;
	fs_thrust_shape shape;
	double peak, rise, impulse; /* lbf, s, lbf*s; rise 0 = step/pulse  */
	double e, f;
	fs_stab_kind stab;
	const char *attach;         /* stabilizer mass                     */
	double omega;               /* damper: rad/s                       */
	double sk, sc;              /* simple: S_k, S_c                    */
	fs_mode mode;
} caption;

static const char *mass(const fs_config *c, int i)
{
	return c->model.masses[i].name;
}

static void check_caption(const caption *want)
{
	fs_config c;
	fs_error err;
	if (fs_preset_load(fs_test_path(FS_PRESETS_DIR, want->preset), &c, &err))
		fail_msg("%s", err.msg);
	assert_int_equal(c.thrust.shape, want->shape);
	assert_rel(c.thrust.peak, want->peak, 1e-12);
	if (want->rise > 0) {
		assert_rel(c.thrust.rise_s, want->rise, 1e-12);
		assert_rel(c.thrust.fall_s, want->rise, 1e-12);
	}
	if (want->impulse > 0) {
		fs_thrust *th;
		if (fs_thrust_create(&c.thrust, &th, &err))
			fail_msg("%s", err.msg);
		assert_rel(fs_thrust_total_impulse(th), want->impulse, 1e-9);
		fs_thrust_free(&th);
	}
	assert_rel(c.reference.e, want->e, 1e-12);
	assert_rel(c.reference.f, want->f, 1e-12);
	assert_true(c.stabilizer.enabled);
	assert_int_equal(c.stabilizer.kind, want->stab);
	assert_string_equal(mass(&c, c.stabilizer.attach), want->attach);
	if (want->stab == FS_STAB_DAMPER) {
		assert_rel(c.stabilizer.omega, want->omega, 1e-12);
	} else {
		assert_rel(c.stabilizer.sk, want->sk, 1e-12);
		assert_rel(c.stabilizer.sc, want->sc, 1e-12);
	}
	assert_int_equal(c.run.mode, want->mode);
}

/* Figure 7-11: "Response of Vehicle to Pulse: Stabilized and Balanced at
 * e = 0.998 and f = 1.000 (Stabilizer on M1)"; a pulse of rise "very nearly
 * zero", 2800 lbf, total impulse 2800 lbf*s; Omega = 20 (eq. 7.17). */
static void fig_7_11_pulse_m1(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-pulse-m1.yaml", FS_THRUST_PULSE, 2800, 0, 2800,
		     0.998, 1.000, FS_STAB_DAMPER, "M1", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

/* Figure 7-12: "... Balanced at e = 0.998 and f = 1.000 (Stabilizer on
 * M2)". */
static void fig_7_12_pulse_m2(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-pulse-m2.yaml", FS_THRUST_PULSE, 2800, 0, 2800,
		     0.998, 1.000, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

/* Figure 7-13: "Effect of f on Vehicle Response to Step Input. Stabilizer
 * on M2 and e Balanced at 0.998"; f = 0.95 from Chapter IX. */
static void fig_7_13_step_f095(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-f095.yaml", FS_THRUST_STEP, 2800, 0, 0,
		     0.998, 0.95, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

/* Figure 7-14: "Effect of e on Vehicle Response to Step Input. Stabilizer
 * on M2 and f Balanced at 1.000" (e at the 0.998 of the other captions). */
static void fig_7_14_step(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-step.yaml", FS_THRUST_STEP, 2800, 0, 0,
		     0.998, 1.000, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

/* Figures 7-15 to 7-17: "Response of Vehicle to 0.001 (0.010, 0.100)
 * Second Rise Time Thrust Curve. Stabilized and Balanced at e = 0.998 and
 * f = 1.000. Stabilizer on M2"; impulse 2800 lbf*s. */
static void fig_7_15_ramp_0_001(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7.yaml", FS_THRUST_TRAPEZOID, 2800, 0.001, 2800,
		     0.998, 1.000, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

static void fig_7_16_ramp_0_010(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-ramp010.yaml", FS_THRUST_TRAPEZOID, 2800, 0.010, 2800,
		     0.998, 1.000, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

static void fig_7_17_ramp_0_100(void **state)
{
	(void)state;
	caption c = {"kroeger-ch7-ramp100.yaml", FS_THRUST_TRAPEZOID, 2800, 0.100, 2800,
		     0.998, 1.000, FS_STAB_DAMPER, "M2", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

/* Figure B-3: "Response of Fourth Order System to Various Input.
 * (e = 1.0026, Sc = Sk = 1.012)", the 5 ms build-up of 2800 lbf, analog
 * (eq. B.1), simple stabilizer on M1. */
static void fig_b_3_analog(void **state)
{
	(void)state;
	caption c = {"kroeger-appb-analog.yaml", FS_THRUST_TRAPEZOID, 2800, 0.005, 0,
		     1.0026, 1.0, FS_STAB_SIMPLE, "M1", 0, 1.012, 1.012, FS_MODE_ANALOG};
	check_caption(&c);
}

/* Figures B-5 to B-7: "... with Tuning Coefficient e. (Sc = Sk = 1.012)";
 * B-6 "(Sc = 1.012 and Sk = 1.030)": S_c stays 1.012 while e and S_k are
 * swept. */
static void fig_b_5_to_b_7_stability(void **state)
{
	(void)state;
	caption c = {"kroeger-appb-stability.yaml", FS_THRUST_TRAPEZOID, 2800, 0.005, 0,
		     1.0026, 1.0, FS_STAB_SIMPLE, "M1", 0, 1.012, 1.012, FS_MODE_ANALOG};
	check_caption(&c);
}

/* Figures B-11/B-12: "Effect of Variation of f in Equation (B.2) for
 * Sample Problem with Step Input", "System Response to Step Input"; the
 * damper on M1 at 20 rad/s (eq. B.24), e at its theoretical 1.0000. */
static void fig_b_11_b_12_stand(void **state)
{
	(void)state;
	caption c = {"kroeger-appb-stand.yaml", FS_THRUST_STEP, 2800, 0, 0,
		     1.000, 1.000, FS_STAB_DAMPER, "M1", 20, 0, 0, FS_MODE_STAND};
	check_caption(&c);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(fig_7_11_pulse_m1),
		cmocka_unit_test(fig_7_12_pulse_m2),
		cmocka_unit_test(fig_7_13_step_f095),
		cmocka_unit_test(fig_7_14_step),
		cmocka_unit_test(fig_7_15_ramp_0_001),
		cmocka_unit_test(fig_7_16_ramp_0_010),
		cmocka_unit_test(fig_7_17_ramp_0_100),
		cmocka_unit_test(fig_b_3_analog),
		cmocka_unit_test(fig_b_5_to_b_7_stability),
		cmocka_unit_test(fig_b_11_b_12_stand),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
