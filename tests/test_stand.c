/*
 * test_stand.c - the stand, analog and flight simulations against the seed
 * figures of Chapter VII and against closed forms.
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
#include <cmocka.h>

#include "model/preset.h"
#include "sim/run.h"
#include "test-config.h"
#include "test-util.h"

static void load(const char *path, fs_config *c)
{
	fs_error err;
	if (fs_preset_load(path, c, &err))
		fail_msg("%s", err.msg);
}

static void set(fs_config *c, const char *a)
{
	fs_error err;
	if (fs_preset_set(c, a, &err) || fs_preset_finish(c, &err))
		fail_msg("%s", err.msg);
}

static void simulate(const fs_config *c, fs_summary *s, fs_run **keep)
{
	fs_run *r;
	fs_error err;
	if (fs_run_create(c, c->run.mode, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(r, s);
	if (keep)
		*keep = r;
	else
		fs_run_free(&r);
}

static double chan(const fs_run *r, size_t i, const char *name)
{
	const fs_trace *tr = fs_run_trace(r);
	int j = fs_system_channel_index(fs_run_system(r), name);
	if (j < 0)
		fail_msg("no channel %s", name);
	return tr->data[i * (size_t)tr->n_ch + (size_t)j];
}

/* Chapter VII, "the excursion of x0 was never greater than 0.04 inches peak
 * to peak" for the 0.001, 0.010 and 0.100 s ramps (Figures 7-15 to 7-17). */
static void ramp_presets_keep_x0_under_0_04_in_figs_7_15_to_7_17(void **state)
{
	(void)state;
	const char *ramps[] = {"kroeger-ch7.yaml", "kroeger-ch7-ramp010.yaml",
			       "kroeger-ch7-ramp100.yaml"};
	for (int i = 0; i < 3; i++) {
		char path[512];
		snprintf(path, sizeof path, "%s/%s", FS_PRESETS_DIR, ramps[i]);
		fs_config c;
		fs_summary s;
		load(path, &c);
		simulate(&c, &s, NULL);
		if (!(s.x0_pp < 0.04))
			fail_msg("%s: x0_pp = %g in", ramps[i], s.x0_pp);
		assert_true(s.x0_pp > 0.01); /* the actuator does move */
	}
}

/* Figure 7-15: the maximum excursion of x0 is 0.035 in. */
static void fig_7_15_max_x0_within_15_percent_of_0_035_in(void **state)
{
	(void)state;
	fs_config c;
	fs_summary s;
	load(FS_PRESETS_DIR "/kroeger-ch7.yaml", &c);
	simulate(&c, &s, NULL);
	if (!(fabs(s.x0_max_abs - 0.035) <= 0.15 * 0.035))
		fail_msg("max |x0| = %g in, Figure 7-15 reads 0.035 in", s.x0_max_abs);
}

/* Chapter IX on Figure 7-13: at f = 0.95 T_ind is off by 5 % of peak. */
static void step_with_f_0_95_gives_5_percent_T_ind_error_ch_ix(void **state)
{
	(void)state;
	fs_config c;
	fs_summary s;
	load(FS_PRESETS_DIR "/kroeger-ch7-f095.yaml", &c);
	simulate(&c, &s, NULL);
	if (!(fabs(s.T_ind_err_rel - 0.05) < 0.005))
		fail_msg("T_ind error = %g of peak, want 0.05", s.T_ind_err_rel);
	set(&c, "reference.f=1.0");
	simulate(&c, &s, NULL);
	assert_true(s.T_ind_err_rel < 1e-9); /* balanced f: T_ind = T */
}

/* Chapter V / eq. 6.9: with e = f = 1 and no stabilizer the analog vehicle's
 * sum of M_i q_i'' balances -M_m x_m'': the stand's centre of mass holds
 * still.  Checked on the state at every output sample through the core's
 * right-hand side. */
static void centre_of_mass_holds_still_with_e_f_1_ch_v(void **state)
{
	(void)state;
	fs_config c;
	load(FS_PRESETS_DIR "/kroeger-ch7.yaml", &c);
	set(&c, "stabilizer.enabled=false");
	set(&c, "reference.e=1");
	fs_system *sys;
	fs_error err;
	if (fs_system_create(&c, FS_MODE_STAND, &sys, &err))
		fail_msg("%s", err.msg);
	int n = fs_system_dim(sys);
	fs_integ_opts o = {1e-8, 1e-12, 0, 100000, 0};
	fs_integ *in;
	const double *bp;
	size_t nbp = fs_thrust_breakpoints(fs_system_thrust(sys), &bp);
	double y[64], yd[64];
	fs_system_initial_state(sys, y);
	assert_int_equal(fs_integ_create(n, fs_system_rhs, fs_system_jacobian,
					 fs_system_segment, sys, &o, &in, &err), FS_OK);
	assert_int_equal(fs_integ_init(in, 0, y, bp, nbp, &err), FS_OK);
	int ivm = fs_system_state_index(sys, "v_m");
	double worst = 0, scale = 0;
	for (int k = 1; k <= 1500; k++) {
		double t = k * 1e-3;
		assert_int_equal(fs_integ_advance(in, t, y, &err), FS_OK);
		fs_system_rhs(t, y, yd, sys);
		double sum = fs_system_motor_mass(sys, t) * yd[ivm];
		scale = fmax(scale, fabs(sum));
		for (int i = 0; i < c.model.n_masses; i++) {
			char name[80];
			snprintf(name, sizeof name, "p_%s", c.model.masses[i].name);
			sum += c.model.masses[i].m * yd[fs_system_state_index(sys, name)];
		}
		worst = fmax(worst, fabs(sum));
	}
	if (!(worst <= 1e-9 * scale))
		fail_msg("sum M_i q_i'' + M_m x_m'' = %g lbf (scale %g)", worst, scale);
	fs_integ_free(&in);
	fs_system_free(&sys);
}

/* Chapter V: with e != 1 the unstabilized stand drifts without bound (the
 * neutral rigid mode), roughly as t^2 under a step; Figure 7-14 / B-12: with
 * the stabilizer in, the excursion stays bounded. */
static void drift_unbounded_without_stabilizer_bounded_with_fig_7_14(void **state)
{
	(void)state;
	fs_config c;
	fs_run *r;
	fs_summary s;
	load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &c);
	set(&c, "reference.e=1.002");
	set(&c, "stabilizer.enabled=false");
	simulate(&c, &s, &r);
	double x1 = fabs(chan(r, 1000, "x0")), x2 = fabs(chan(r, 2000, "x0")),
	       x3 = fabs(chan(r, 3000, "x0"));
	fs_run_free(&r);
	assert_true(x1 < x2 && x2 < x3);
	assert_true(x3 / x1 > 6.0); /* ~ (3/1)^2 = 9 for a t^2 drift */
	set(&c, "stabilizer.enabled=true");
	simulate(&c, &s, &r);
	double late = 0;
	for (size_t i = 2000; i <= 3000; i++)
		late = fmax(late, fabs(chan(r, i, "x0")));
	fs_run_free(&r);
	assert_true(s.x0_max_abs < 0.1);
	assert_true(late < 0.05);
}

/* Two masses on an undamped spring, thrust step T at t0 on the motor:
 *   delta = x_m - x_1 = T/(m_m w^2) (1 - cos w t'),  w^2 = k (1/m_m + 1/m_1)
 *   x_cm = T t'^2 / (2 M);  x_m = x_cm + m_1 delta / M;  x_1 = x_cm - m_m delta / M
 * The step is stepped over exactly, so the error stays at the solver's. */
static void two_mass_undamped_matches_closed_form(void **state)
{
	(void)state;
	const double T = 1000, mm = 0.5, m1 = 2.0, k = 1e5, t0 = 0.01;
	const double M = mm + m1, w = sqrt(k * (1 / mm + 1 / m1));
	const double amp = T / (mm * w * w);
	fs_config c;
	load(FS_TESTDATA_DIR "/stand/two-mass.yaml", &c);
	for (int mode = 0; mode < 2; mode++) {
		set(&c, mode ? "run.mode=analog" : "run.mode=flight");
		fs_run *r;
		fs_summary s;
		simulate(&c, &s, &r);
		double worst = 0;
		for (size_t i = 0; i < s.samples; i++) {
			double t = chan(r, i, "t"), tp = fmax(0, t - t0);
			double d = amp * (1 - cos(w * tp));
			double xcm = T * tp * tp / (2 * M);
			worst = fmax(worst, fabs(chan(r, i, "F") - k * d) / (k * amp));
			worst = fmax(worst, fabs(chan(r, i, "x_m") - m1 * d / M) / amp);
			worst = fmax(worst, fabs(chan(r, i, "x_M1") + mm * d / M) / amp);
			if (mode == 0) {
				double xa = xcm + m1 * d / M;
				worst = fmax(worst, fabs(chan(r, i, "x_m_abs") - xa) /
						     fmax(fabs(xa), amp));
			}
		}
		fs_run_free(&r);
		if (!(worst < 1e-6))
			fail_msg("%s mode: worst relative error %g",
				 mode ? "analog" : "flight", worst);
	}
}

/* Stand, flight and analog modes of one preset share the model: the motor
 * on the stand and in flight feel the same strut force in steady thrust. */
static void modes_agree_on_steady_strut_force(void **state)
{
	(void)state;
	fs_config c;
	load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &c);
	set(&c, "run.duration=1.0");
	set(&c, "reference.e=1");
	for (int mode = 0; mode < 3; mode++) {
		const char *m[] = {"run.mode=stand", "run.mode=flight", "run.mode=analog"};
		set(&c, m[mode]);
		fs_run *r;
		fs_summary s;
		simulate(&c, &s, &r);
		/* F -> T * (M_v / (M_v + M_m)) in flight; on the stand the motor
		 * is held, F -> T.  Check each against its own balance. */
		double F = chan(r, s.samples - 1, "F");
		double mm = fs_system_motor_mass(fs_run_system(r), 1.0);
		double want = mode == 0 ? 2800 : 2800 * 5.18 / (5.18 + mm);
		fs_run_free(&r);
		if (!(fabs(F - want) < 0.02 * want))
			fail_msg("mode %d: F(1 s) = %g lbf, want about %g", mode, F, want);
	}
}

/* Appendix B (after Table B-1): with the simple stabilizer of eq. 6.12 the
 * unbalanced reference (e != 1) starts the low-frequency stabilizer mode,
 * omega_n = sqrt(K (S_k - 1) / (M1 + M2)), about the static offset the
 * stabilizer spring needs, (e - 1) P / ((S_k - 1) K) behind the reference. */
static void analog_simple_stabilizer_mode_matches_appendix_b(void **state)
{
	(void)state;
	fs_config c;
	load(FS_PRESETS_DIR "/kroeger-appb-analog.yaml", &c);
	set(&c, "thrust.shape=step");
	set(&c, "run.duration=2.0");
	fs_run *r;
	fs_summary s;
	simulate(&c, &s, &r);
	const double K = 5e5, sk = 1.012, e = 1.0026, P = 2800;
	const double M = 2000 / 386.0, wn = sqrt(K * (sk - 1) / M);
	double mean = 0;
	size_t i0 = s.samples / 4, n = s.samples - i0;
	for (size_t i = i0; i < s.samples; i++)
		mean += chan(r, i, "x_M1") / (double)n;
	double first = -1, last = -1;
	int crossings = 0;
	for (size_t i = i0 + 1; i < s.samples; i++) {
		double a = chan(r, i - 1, "x_M1") - mean, b = chan(r, i, "x_M1") - mean;
		if (a < 0 && b >= 0) {
			double t = chan(r, i - 1, "t") + (chan(r, i, "t") - chan(r, i - 1, "t")) * (-a) / (b - a);
			if (first < 0)
				first = t;
			last = t;
			crossings++;
		}
	}
	fs_run_free(&r);
	assert_true(crossings >= 5);
	double period = (last - first) / (crossings - 1);
	if (!(fabs(period - 2 * M_PI / wn) < 0.02 * 2 * M_PI / wn))
		fail_msg("period %g s, Appendix B gives %g s", period, 2 * M_PI / wn);
	double offset = -(e - 1) * P / ((sk - 1) * K);
	if (!(fabs(mean - offset) < 0.1 * fabs(offset)))
		fail_msg("mean x_M1 %g in, stabilizer bias %g in", mean, offset);
}

/* Chapter VIII eq. 8.3-8.4: the analog and T_ind see the instruments, not
 * the truth.  A 1 % force-transducer scale error shows as about 1 % of peak
 * in T_ind (steady F = T); a 2 % motor-mass error with a 2 % accelerometer
 * error inflates the inertial term by 4.04 %, all of T at the step instant
 * when F is still zero; the vehicle analog is
 * driven by the same measured force, so x0 changes too. */
static void sensor_errors_reach_T_ind_and_the_analog_eq_8_4(void **state)
{
	(void)state;
	fs_config c;
	fs_summary s0, s1, s2;
	load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &c);
	set(&c, "run.duration=0.5");
	simulate(&c, &s0, NULL);
	set(&c, "sensors.force_scale=0.01");
	simulate(&c, &s1, NULL);
	if (!(fabs(s1.T_ind_err_rel - 0.01) < 0.0035))
		fail_msg("T_ind error %g of peak, want about 0.01", s1.T_ind_err_rel);
	assert_true(fabs(s1.x0_final - s0.x0_final) > 1e-5);
	set(&c, "sensors.force_scale=0");
	set(&c, "sensors.mass_error=0.02");
	set(&c, "sensors.accel_scale=0.02");
	simulate(&c, &s2, NULL);
	/* at the step instant F = 0 and the whole thrust is inertial, so the
	   error peaks at (1.02 x 1.02 − 1) of T */
	double want = 1.02 * 1.02 - 1;
	if (!(fabs(s2.T_ind_err_rel - want) < 0.2 * want))
		fail_msg("T_ind error %g of peak, want about %g", s2.T_ind_err_rel, want);
}

/* Figure 7-13 / Chapter VII: "the fifty percent change in f caused only
 * approximately a five percent change in the x0 amplitude", while T_ind
 * carries the full error.  At the caption's e = 0.998 x0_pp (set by the
 * step's first swing) moves 0.1 %, the low-frequency swing drift_amplitude
 * 6.7 %: both "only" a few percent against T_ind's 50 %. */
static void f_halved_moves_x0_a_few_percent_T_ind_fully_fig_7_13(void **state)
{
	(void)state;
	fs_config c;
	fs_summary s1, s05;
	load(FS_PRESETS_DIR "/kroeger-ch7-f095.yaml", &c);
	set(&c, "reference.f=1.0");
	simulate(&c, &s1, NULL);
	set(&c, "reference.f=0.5");
	simulate(&c, &s05, NULL);
	double dx = fabs(s05.x0_pp - s1.x0_pp) / s1.x0_pp;
	double dd = fabs(s05.drift_amplitude - s1.drift_amplitude) / s1.drift_amplitude;
	if (!(dx < 0.08))
		fail_msg("x0_pp changed by %g, want at most a few percent", dx);
	if (!(dd > 0.02 && dd < 0.10))
		fail_msg("x0 drift amplitude changed by %g, want about 5 %%", dd);
	assert_rel(s05.T_ind_err_rel, 0.5, 1e-6);
}

/* A run that keeps only what the summary needs (FS_RUN_KEEP_SUMMARY: the
 * x0 column and a running reduction) gives the summary of the whole trace
 * to the last bit, with a record filter and in every mode; and the
 * summary of a whole trace by fs_trace_summary (the live loop's) agrees
 * with the run's on every metric the run does not override. */
static void summary_only_run_equals_whole_trace_summary(void **state)
{
	(void)state;
	static const char *const modes[] = {"stand", "flight", "analog"};
	for (int m = 0; m < 3; m++) {
		fs_config c;
		load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml", &c);
		char buf[64];
		snprintf(buf, sizeof buf, "run.mode=%s", modes[m]);
		set(&c, buf);
		set(&c, "run.record_filter=20");
		fs_summary whole, part, tr;
		fs_run *r;
		fs_error err;
		simulate(&c, &whole, &r);
		const int ch[5] = {
			fs_system_channel_index(fs_run_system(r), "x0"),
			fs_system_channel_index(fs_run_system(r), "x_m"),
			fs_system_channel_index(fs_run_system(r), "F"),
			fs_system_channel_index(fs_run_system(r), "T"),
			fs_system_channel_index(fs_run_system(r), "T_ind"),
		};
		fs_trace_summary(fs_run_trace(r), ch, 1.0 / c.run.output_rate_hz,
				 fs_thrust_peak(fs_system_thrust(fs_run_system(r))), &tr);
		fs_run_free(&r);
		if (fs_run_create(&c, c.run.mode, &r, &err) ||
		    fs_run_set_keep(r, FS_RUN_KEEP_SUMMARY, &err) ||
		    fs_run_all(r, NULL, &err))
			fail_msg("%s", err.msg);
		fs_run_summary(r, &part);
		assert_int_equal(fs_run_trace(r)->n_samples, 1);
		fs_run_free(&r);
		size_t n;
		const fs_metric_info *mt = fs_metrics(&n);
		for (size_t i = 0; i < n; i++) {
			double a, b, t;
			if (!mt[i].from_summary || !strcmp(mt[i].name, "wall_ms"))
				continue;
			fs_summary_metric(&whole, mt[i].name, &a);
			fs_summary_metric(&part, mt[i].name, &b);
			if (memcmp(&a, &b, sizeof a))
				fail_msg("%s mode: %s %.17g kept whole, %.17g summary only",
					 modes[m], mt[i].name, a, b);
			fs_summary_metric(&tr, mt[i].name, &t);
			if (strcmp(mt[i].name, "impulse") && strcmp(mt[i].name, "x0_pp_rec") &&
			    memcmp(&a, &t, sizeof a))
				fail_msg("%s mode: %s %.17g run, %.17g fs_trace_summary",
					 modes[m], mt[i].name, a, t);
		}
		assert_true(whole.x0_pp_rec < whole.x0_pp); /* the filter acted */
	}
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(ramp_presets_keep_x0_under_0_04_in_figs_7_15_to_7_17),
		cmocka_unit_test(fig_7_15_max_x0_within_15_percent_of_0_035_in),
		cmocka_unit_test(step_with_f_0_95_gives_5_percent_T_ind_error_ch_ix),
		cmocka_unit_test(centre_of_mass_holds_still_with_e_f_1_ch_v),
		cmocka_unit_test(drift_unbounded_without_stabilizer_bounded_with_fig_7_14),
		cmocka_unit_test(two_mass_undamped_matches_closed_form),
		cmocka_unit_test(modes_agree_on_steady_strut_force),
		cmocka_unit_test(analog_simple_stabilizer_mode_matches_appendix_b),
		cmocka_unit_test(sensor_errors_reach_T_ind_and_the_analog_eq_8_4),
		cmocka_unit_test(f_halved_moves_x0_a_few_percent_T_ind_fully_fig_7_13),
		cmocka_unit_test(summary_only_run_equals_whole_trace_summary),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
