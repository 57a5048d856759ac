/*
 * test_pulse.c - the pulse case of Figures 7-11 and 7-12 (docs/physics.md,
 * "The pulse case"): Kroeger's text says "the excursion of x0 was never
 * greater than 0.04 inches peak to peak", flightstand gives 0.0487 in for
 * the ideal pulse with the stabilizer on M1 at the caption's e = 0.998.
 * Each hypothesis that could close the gap is run with flightstand's own
 * sweep (fs_sweep, as `flightstand sweep` runs it) and the parameter at
 * which x0_pp crosses 0.04 in is found, printed and checked.
 */
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "model/preset.h"
#include "sim/run.h"
#include "engines/sweep.h"
#include "test-config.h"
#include "test-util.h"

#define KROEGER_BOUND 0.04 /* in, "never greater than 0.04 inches p-p" */

static void set(fs_config *c, const char *a)
{
	fs_error err;
	if (fs_preset_set(c, a, &err) || fs_preset_finish(c, &err))
		fail_msg("%s: %s", a, err.msg);
}

/* Figure 7-11 as its preset has it, on 2 s (the pulse ends at 1 s and the
 * largest swing after it is over by 1.2 s). */
static void load_m1(fs_config *c)
{
	if (fs_test_load_preset(FS_PRESETS_DIR "/kroeger-ch7-pulse-m1.yaml", c))
		fail_msg("cannot load the Figure 7-11 preset");
	set(c, "run.duration=2.0");
}

/* The pulse as a trapezoid whose two edges take `rise` each, impulse kept
 * at 2800 lbf*s ("very nearly zero" becomes a number). */
static void as_trapezoid(fs_config *c)
{
	const char *a[] = {"thrust.shape=trapezoid", "thrust.rise=thrust.fall=0.001",
			   "thrust.impulse=2800"};
	fs_error err;
	for (int i = 0; i < 3; i++)
		if (fs_preset_set(c, a[i], &err))
			fail_msg("%s: %s", a[i], err.msg);
	if (fs_preset_finish(c, &err))
		fail_msg("%s", err.msg);
}

/* Runs base over one axis; values[i] = metric at point i (NAN if the
 * point failed).  Returns the number of points. */
static size_t sweep1(const fs_config *base, const char *axis, const char *metric,
		     double *x, double *values, size_t cap)
{
	fs_error err;
	fs_sweep_axis ax;
	if (fs_sweep_axis_parse(axis, &ax, &err))
		fail_msg("%s", err.msg);
	assert_true(ax.n <= cap);
	const char *m[] = {metric};
	fs_sweep *sw;
	if (fs_sweep_create(base, &ax, 1, m, 1, &sw, &err) ||
	    fs_sweep_run(sw, 0, NULL, NULL, NULL, &err))
		fail_msg("%s", err.msg);
	size_t n = fs_sweep_n_points(sw);
	for (size_t i = 0; i < n; i++) {
		x[i] = fs_sweep_param(sw, i, 0);
		values[i] = fs_sweep_metric(sw, i, 0);
	}
	fs_sweep_free(&sw);
	fs_sweep_axis_clear(&ax);
	return n;
}

/* First x where y falls through level, by linear interpolation; NAN if it
 * never does. */
static double first_fall_through(const double *x, const double *y, size_t n,
				 double level)
{
	for (size_t i = 1; i < n; i++)
		if (y[i - 1] > level && y[i] <= level)
			return x[i - 1] + (x[i] - x[i - 1]) * (y[i - 1] - level) /
					      (y[i - 1] - y[i]);
	return NAN;
}

/* Hypothesis 1, a finite rise of the "very nearly zero" pulse: x0_pp falls
 * steadily as both edges lengthen (the 49.4 Hz mode's step response is
 * cut by the ramp, zero at one period, 20.2 ms) and crosses 0.04 in at
 * edges of 13.8 ms, longer than the 10 ms ramp of Figure 7-16. */
static void fig_7_11_x0_pp_falls_as_the_pulse_edges_lengthen(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	as_trapezoid(&c);
	double x[32], y[32];
	size_t n = sweep1(&c, "thrust.rise=thrust.fall=0.0005:0.0195:20", "x0_pp",
			  x, y, 32);
	/* the shortest edge is the ideal pulse to 0.1 % (0.0487 in) */
	assert_rel(y[0], 0.04874, 2e-3);
	for (size_t i = 1; i < n; i++)
		if (!(y[i] < y[i - 1]))
			fail_msg("x0_pp %g at %g s is not below %g at %g s", y[i], x[i],
				 y[i - 1], x[i - 1]);
	double cross = first_fall_through(x, y, n, KROEGER_BOUND);
	print_message("Figure 7-11: x0_pp crosses 0.04 in at pulse edges of %.2f ms\n",
		      1e3 * cross);
	if (!(cross > 0.0133 && cross < 0.0143))
		fail_msg("crossing at %g s, expected 13.8 ms", cross);
	/* one slow edge alone never suffices: at best 0.0418 in (near 20 ms) */
	set(&c, "thrust.fall=1e-6");
	n = sweep1(&c, "thrust.rise=0.005:0.030:6", "x0_pp", x, y, 32);
	for (size_t i = 0; i < n; i++)
		assert_true(y[i] > KROEGER_BOUND);
}

/* Hypothesis 2, an output filter (the recorder, outside the loop):
 * x0_pp_rec is the first-order filter of the trace, checked against an
 * independent RK4 integration of tau y' + y = x0(t); it needs a corner of
 * 21 Hz in problem time to read 0.04 in, where Kroeger's recorder (4 ms to
 * 90 %, 92 Hz, in machine time tau = 100 t) sits at 9.2 kHz. */
static void fig_7_11_recorder_needs_a_21_hz_corner(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	set(&c, "run.record_filter=20");
	fs_run *r;
	fs_error err;
	fs_summary s;
	if (fs_run_create(&c, c.run.mode, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(r, &s);
	const fs_trace *tr = fs_run_trace(r);
	int cx = fs_system_channel_index(fs_run_system(r), "x0");
	double tau = 1 / (2 * M_PI * 20.0), h = 1 / c.run.output_rate_hz;
	double yv = 0, lo = 0, hi = 0;
	const int sub = 8; /* RK4 sub-steps per sample on the linear x0 */
	for (size_t i = 1; i < tr->n_samples; i++) {
		double u0 = tr->data[(i - 1) * (size_t)tr->n_ch + (size_t)cx];
		double u1 = tr->data[i * (size_t)tr->n_ch + (size_t)cx];
		for (int k = 0; k < sub; k++) {
			double a = (double)k / sub, b = (k + 0.5) / sub, e = (k + 1.0) / sub;
			double ua = u0 + (u1 - u0) * a, ub = u0 + (u1 - u0) * b;
			double ue = u0 + (u1 - u0) * e, dt = h / sub;
			double k1 = (ua - yv) / tau, k2 = (ub - (yv + dt / 2 * k1)) / tau;
			double k3 = (ub - (yv + dt / 2 * k2)) / tau, k4 = (ue - (yv + dt * k3)) / tau;
			yv += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
		}
		lo = fmin(lo, yv);
		hi = fmax(hi, yv);
	}
	fs_run_free(&r);
	assert_rel(s.x0_pp_rec, hi - lo, 1e-6);
	double x[16], y[16];
	size_t n = sweep1(&c, "run.record_filter=5,10,15,20,25,30,50,92,9200",
			  "x0_pp_rec", x, y, 16);
	for (size_t i = 1; i < n; i++)
		assert_true(y[i] > y[i - 1]); /* a lower corner reads less */
	double cross = NAN;
	for (size_t i = 1; i < n; i++)
		if (y[i - 1] <= KROEGER_BOUND && y[i] > KROEGER_BOUND)
			cross = x[i - 1] + (x[i] - x[i - 1]) * (KROEGER_BOUND - y[i - 1]) /
						   (y[i] - y[i - 1]);
	print_message("Figure 7-11: a first-order recorder reads 0.04 in at a %.1f Hz corner\n",
		      cross);
	if (!(cross > 19 && cross < 23))
		fail_msg("crossing at %g Hz, expected about 21 Hz", cross);
	assert_true(y[n - 2] > KROEGER_BOUND);     /* 92 Hz: unscaled recorder */
	assert_rel(y[n - 1], 0.04874, 1e-3);       /* 9.2 kHz: as Kroeger ran  */
}

/* Hypothesis 3, the analog's bandwidth in the loop (a servo lag on the x0
 * command): a lag destabilises the stand below about 1.5 kHz, and above
 * that x0_pp stays over 0.0464 in; it never reaches 0.04. */
static void fig_7_11_a_lag_in_the_loop_never_reaches_0_04(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	set(&c, "actuator.kind=second_order");
	set(&c, "actuator.zeta=0.7");
	double x[16], y[16], st[16];
	size_t n = sweep1(&c, "actuator.bandwidth=1000,1500,3000,10000,100000", "x0_pp",
			  x, y, 16);
	sweep1(&c, "actuator.bandwidth=1000,1500,3000,10000,100000", "stable", x, st, 16);
	assert_true(st[0] == 0); /* 1 kHz: the loop is unstable */
	for (size_t i = 1; i < n; i++) {
		assert_true(st[i] == 1);
		if (!(y[i] > 0.046 && y[i] < 0.0488))
			fail_msg("x0_pp %g at %g Hz", y[i], x[i]);
	}
}

/* Hypothesis 4, a different Omega or stabilizer gain on M1: over Omega =
 * 5..60 rad/s and M_vm = 2..20 (K and S_k K in proportion; 5.18 gives
 * Table 7-1's 2276.7 x1) x0_pp stays over 0.045 in. */
static void fig_7_11_no_omega_or_gain_brings_it_under(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	double x[16], y[16];
	size_t n = sweep1(&c, "stabilizer.omega=5,10,15,20,26,30,40,60", "x0_pp", x, y, 16);
	double lo = INFINITY;
	for (size_t i = 0; i < n; i++)
		lo = fmin(lo, y[i]);
	print_message("Figure 7-11: least x0_pp over Omega = 5..60 rad/s: %.4f in\n", lo);
	assert_true(lo > 0.045);
	n = sweep1(&c, "stabilizer.mvm=2,3,4,5.18,5.698,7,9,12,20", "x0_pp", x, y, 16);
	for (size_t i = 0; i < n; i++)
		assert_true(y[i] > 0.045);
	assert_rel(y[3], 0.04923, 2e-3); /* Table 7-1's F_out = 2276.7 x1 - ... */
}

/* ... but S_k can: with zeta = 1 the design keeps eq. 7.17's x_s'' =
 * 1200 (x_in - x_s) - 69.282 x_s' for any S_k, and S_k in about [1.15,
 * 1.195] (F_out near 2250 x_in - 1920 x_s) reads under 0.04 in; Table
 * 7-1's F_out = 2276.7 x1 - 1571.8 x_s is S_k = 1.45 (1.5 if 1571.8 is
 * 1517.8 transposed), where it is 0.048 in. */
static void fig_7_11_s_k_window(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	double x[32], y[32];
	size_t n = sweep1(&c, "stabilizer.sk=1.10:1.30:21", "x0_pp", x, y, 32);
	double in = first_fall_through(x, y, n, KROEGER_BOUND), out = NAN;
	for (size_t i = 1; i < n; i++)
		if (y[i - 1] <= KROEGER_BOUND && y[i] > KROEGER_BOUND)
			out = x[i - 1] + (x[i] - x[i - 1]) * (KROEGER_BOUND - y[i - 1]) /
						 (y[i] - y[i - 1]);
	print_message("Figure 7-11: x0_pp <= 0.04 in for S_k in [%.4f, %.4f]\n", in, out);
	if (!(in > 1.145 && in < 1.155 && out > 1.19 && out < 1.20))
		fail_msg("window [%g, %g], expected [1.15, 1.195]", in, out);
	n = sweep1(&c, "stabilizer.sk=1.45,1.5", "x0_pp", x, y, 32);
	assert_true(y[0] > 0.046 && y[1] > 0.046);
}

/* The caption's e as a dial setting: if the analog's effective reference
 * gain was higher than its e pot read (Appendix B balanced at 1.0023 where
 * theory says 1.0000), x0_pp is under 0.04 in for effective e in about
 * [1.0015, 1.0027]. */
static void fig_7_11_effective_e_window(void **state)
{
	(void)state;
	fs_config c;
	load_m1(&c);
	double x[32], y[32];
	size_t n = sweep1(&c, "reference.e=0.998:1.004:25", "x0_pp", x, y, 32);
	double in = first_fall_through(x, y, n, KROEGER_BOUND), out = NAN;
	for (size_t i = 1; i < n; i++)
		if (y[i - 1] <= KROEGER_BOUND && y[i] > KROEGER_BOUND)
			out = x[i - 1] + (x[i] - x[i - 1]) * (KROEGER_BOUND - y[i - 1]) /
						 (y[i] - y[i - 1]);
	print_message("Figure 7-11: x0_pp <= 0.04 in for e in [%.5f, %.5f]\n", in, out);
	if (!(in > 1.0014 && in < 1.0016 && out > 1.0026 && out < 1.0028))
		fail_msg("window [%g, %g], expected [1.0015, 1.0027]", in, out);
}

/* Figure 7-12: the same pulse with the stabilizer on M2 is under the bound
 * at the caption's e, by 0.0003 in; below e = 0.9979 it is over. */
static void fig_7_12_under_the_bound_by_a_hair(void **state)
{
	(void)state;
	fs_config c;
	if (fs_test_load_preset(FS_PRESETS_DIR "/kroeger-ch7-pulse-m2.yaml", &c))
		fail_msg("cannot load the Figure 7-12 preset");
	set(&c, "run.duration=2.0");
	double x[8], y[8];
	size_t n = sweep1(&c, "reference.e=0.9975,0.998", "x0_pp", x, y, 8);
	assert_int_equal(n, 2);
	assert_true(y[0] > KROEGER_BOUND);
	assert_rel(y[1], 0.03974, 2e-3);
}

/* "PATH=PATH2=VALUE" sets both, or neither when one is refused. */
static void chained_set_moves_both_edges_or_neither(void **state)
{
	(void)state;
	fs_config c;
	fs_error err;
	load_m1(&c);
	as_trapezoid(&c);
	set(&c, "thrust.rise=thrust.fall=0.004");
	assert_rel(c.thrust.rise_s, 0.004, 1e-15);
	assert_rel(c.thrust.fall_s, 0.004, 1e-15);
	assert_int_equal(fs_preset_set(&c, "thrust.rise=thrust.peek=0.002", &err),
			 FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "thrust.peek"));
	assert_rel(c.thrust.rise_s, 0.004, 1e-15); /* unchanged */
	assert_int_equal(fs_preset_set(&c, "thrust.rise==0.002", &err), FS_ERR_INPUT);
}

/* A check's note and run.record_filter survive fs_preset_save. */
static void notes_and_record_filter_survive_save(void **state)
{
	(void)state;
	fs_config c, back;
	fs_error err;
	load_m1(&c);
	set(&c, "run.record_filter=92");
	char path[] = "/tmp/fs-test-pulse-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	if (fs_preset_save(&c, path, &err) || fs_preset_load(path, &back, &err)) {
		remove(path);
		fail_msg("%s", err.msg);
	}
	remove(path);
	assert_int_equal(back.n_checks, 2);
	assert_non_null(strstr(back.checks[0].note, "never greater than 0.04"));
	assert_string_equal(back.checks[0].note, c.checks[0].note);
	assert_string_equal(back.checks[1].note, c.checks[1].note);
	assert_rel(back.run.record_filter_hz, 92, 1e-15);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(fig_7_11_x0_pp_falls_as_the_pulse_edges_lengthen),
		cmocka_unit_test(fig_7_11_recorder_needs_a_21_hz_corner),
		cmocka_unit_test(fig_7_11_a_lag_in_the_loop_never_reaches_0_04),
		cmocka_unit_test(fig_7_11_no_omega_or_gain_brings_it_under),
		cmocka_unit_test(fig_7_11_s_k_window),
		cmocka_unit_test(fig_7_11_effective_e_window),
		cmocka_unit_test(fig_7_12_under_the_bound_by_a_hair),
		cmocka_unit_test(chained_set_moves_both_edges_or_neither),
		cmocka_unit_test(notes_and_record_filter_survive_save),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
