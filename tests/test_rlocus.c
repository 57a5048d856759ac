/*
 * test_rlocus.c - root locus crossings agree with the gain margins
 * (GNU Octave control's 24/((s+1)(s+2)(s+3)) example, continuous and ZOH
 * sampled at 0.3 s), and the stand's own loop (Chapter VIII, eq. 8.1-8.2):
 * closing it gives back the stand's modes, and the sample period at which
 * the sampled loop loses stability is confirmed by a time simulation.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <cmocka.h>

#include "analysis/modes.h"
#include "model/preset.h"
#include "analysis/rlocus.h"
#include "analysis/standloop.h"
#include "test-config.h"
#include "test-util.h"

static fs_loop *octave_loop(double ts)
{
	const double num[] = {24}, den[] = {1, 6, 11, 6};
	fs_loop *l;
	fs_error err;
	if (fs_loop_create_tf(num, 1, den, 4, &l, &err))
		fail_msg("%s", err.msg);
	if (ts > 0 && fs_loop_set_sampling(l, ts, true, &err))
		fail_msg("%s", err.msg);
	return l;
}

static void crossing_gains_equal_gain_margins_octave(void **state)
{
	(void)state;
	const double ts[] = {0, 0.3};
	const double gm[] = {2.5, 1.41205}, w[] = {3.31662, 2.47751};
	for (int i = 0; i < 2; i++) {
		fs_loop *l = octave_loop(ts[i]);
		fs_rlocus r;
		fs_error err;
		assert_int_equal(fs_rlocus_compute(l, 0.1, 10, 100, 1e-8, &r, &err), FS_OK);
		assert_int_equal((int)r.n_cross, 1);
		assert_true(r.cross[0].into_unstable);
		assert_rel(r.cross[0].gain, gm[i], 1e-5);
		assert_rel(r.cross[0].freq, w[i], 1e-4);
		assert_int_equal(r.unstable[0], 0);
		assert_int_equal(r.unstable[99], 2);
		assert_rel(fs_loop_gain(l), 1.0, 0); /* the caller's gain is back */
		fs_rlocus_clear(&r);
		fs_loop_free(&l);
	}
}

static fs_config cfg;

static int load(void **state)
{
	(void)state;
	return fs_test_load_preset(FS_PRESETS_DIR "/kroeger-ch7.yaml", &cfg);
}

static int by_re_im(const void *a, const void *b)
{
	const double *x = a, *y = b;
	if (x[0] != y[0])
		return x[0] < y[0] ? -1 : 1;
	return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Closing the stand loop broken at the actuator command restores the
 * stand: its closed-loop poles are the stand's modes. */
static void closed_stand_loop_poles_are_the_stand_modes_eq_8_1(void **state)
{
	(void)state;
	fs_loop *l;
	fs_error err;
	assert_int_equal(fs_standloop_create(&cfg, 0, &l, &err), FS_OK);
	double *p;
	size_t n;
	assert_int_equal(fs_loop_closed_loop_poles(l, &p, &n, &err), FS_OK);
	fs_mode_list m;
	assert_int_equal(fs_modes_compute(&cfg, FS_MODE_STAND, 0, 1e-6, &m, &err), FS_OK);
	qsort(p, n, 2 * sizeof(double), by_re_im);
	for (size_t i = 0; i < m.n; i++) {
		double best = INFINITY;
		for (size_t j = 0; j < n; j++)
			best = fmin(best, hypot(p[2 * j] - m.mode[i].re,
						fabs(p[2 * j + 1]) - m.mode[i].im));
		if (!(best < 1e-6 * hypot(m.mode[i].re, m.mode[i].im) + 1e-9))
			fail_msg("mode %g%+gi not among the closed-loop poles (%g off)",
				 m.mode[i].re, m.mode[i].im, best);
	}
	free(p);
	fs_modes_clear(&m);
	fs_loop_free(&l);
}

/* docs/physics.md: the sample period below which the live loop must run, found
 * from the sampled loop's poles and confirmed by a time simulation of the
 * sampled loop (CVODE between samples, command held). */
static void critical_sample_period_confirmed_by_simulation(void **state)
{
	(void)state;
	double tc, g_lo, g_hi;
	fs_error err;
	assert_int_equal(fs_standloop_critical_period(&cfg, true, 0, 1e-5, 1e-2, 1e-4,
						      &tc, &err), FS_OK);
	assert_true(tc > 1e-4 && tc < 2e-3);
	assert_int_equal(fs_standloop_simulate(&cfg, 0.8 * tc, 0, 4000, &g_lo, &err), FS_OK);
	assert_int_equal(fs_standloop_simulate(&cfg, 1.25 * tc, 0, 4000, &g_hi, &err), FS_OK);
	if (!(g_lo < 1 && g_hi > 1))
		fail_msg("T_c = %g s: growth %g below, %g above", tc, g_lo, g_hi);
	/* one whole sample of computation lag costs stability margin */
	double tcd;
	assert_int_equal(fs_standloop_critical_period(&cfg, true, 1.0, 1e-6, 1e-2, 1e-4,
						      &tcd, &err), FS_OK);
	assert_true(tcd < tc);
}

/* Eq. 8.1-8.2: at low frequency the motor follows the actuator, H -> 1,
 * and the actuator nearly follows the motor: J(0) = K I(0)/(K I(0) + 1)
 * with I(0) the analog's static compliance, set by the stabilizer's
 * spring (S_k − 1) K_s = 835 lbf/in, so K_om I(0) is about 845 and
 * |J H| is 1 − 1/846; near the strut resonance M_m w^2 = K (H undamped)
 * it is large. */
static void kroeger_jh_tends_to_one_at_low_frequency_eq_8_2(void **state)
{
	(void)state;
	double w[2] = {0.1, 1163.0}, ai[2], ag[2], ah[2], ajh[2];
	fs_error err;
	assert_int_equal(fs_standloop_kroeger(&cfg, 0, w, 2, ai, ag, ah, ajh, &err), FS_OK);
	assert_rel(ajh[0], 1.0 - 1.0 / 846, 2e-4);
	assert_rel(ag[0], 1.0, 1e-12); /* ideal servo */
	assert_true(ah[1] > 10);       /* near sqrt(K_om / M_m) = 1167 rad/s */
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(crossing_gains_equal_gain_margins_octave),
		cmocka_unit_test(closed_stand_loop_poles_are_the_stand_modes_eq_8_1),
		cmocka_unit_test(critical_sample_period_confirmed_by_simulation),
		cmocka_unit_test(kroeger_jh_tends_to_one_at_low_frequency_eq_8_2),
	};
	return cmocka_run_group_tests(tests, load, NULL);
}
