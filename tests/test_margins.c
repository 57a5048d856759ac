/*
 * test_margins.c - every gain and phase crossing, the margins and the
 * stability verdict of margins.h (SADSAP, seed 001 §3.2) against published
 * examples (python-control, GNU Octave control, MATLAB allmargin), closed
 * forms, the closed-loop poles and a brute-force scan.
 */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "test-util.h"

#include "analysis/loop.h"
#include "analysis/margins.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* The Octave test and the MATLAB page print 3-5 significant digits. */
#define DIGITS3 5e-3
#define DIGITS4 5e-4
/* Our own refinement: Brent to 1e-12 in w. */
#define EXACT 1e-9

static fs_loop *tf(const double *num, int nn, const double *den, int nd)
{
	fs_loop *l = NULL;
	fs_error err;
	if (fs_loop_create_tf(num, nn, den, nd, &l, &err))
		fail_msg("fs_loop_create_tf: %s", err.msg);
	return l;
}

static fs_loop *zpk(const double *z, int nz, const double *p, int np, double k)
{
	fs_loop *l = NULL;
	fs_error err;
	if (fs_loop_create_zpk(z, nz, p, np, k, &l, &err))
		fail_msg("fs_loop_create_zpk: %s", err.msg);
	return l;
}

static void margins(const fs_loop *l, fs_margins *m)
{
	fs_error err;
	if (fs_margins_compute(l, NULL, m, &err))
		fail_msg("fs_margins_compute: %s", err.msg);
}

static double mag(const fs_loop *l, double w)
{
	double re, im;
	fs_loop_response(l, w, &re, &im);
	return hypot(re, im);
}

/* Unstable closed-loop poles counted directly (continuous or sampled). */
static int cl_unstable(const fs_loop *l)
{
	double *p;
	size_t n;
	fs_error err;
	if (fs_loop_closed_loop_poles(l, &p, &n, &err))
		fail_msg("closed-loop poles: %s", err.msg);
	int bad = 0;
	for (size_t i = 0; i < n; i++)
		bad += fs_loop_is_sampled(l) ? hypot(p[2 * i], p[2 * i + 1]) >= 1
					     : p[2 * i] >= 0;
	free(p);
	return bad;
}

/* python-control test suite (margin_test.py): 1/(s^3 + 2 s^2 + 3 s + 4)
 * has GM 2 (6.02 dB) at sqrt(3) rad/s and |L| < 1 everywhere. */
static void python_control_s3_2s2_3s_4_has_gm_2_at_sqrt3(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 2, 3, 4 };
	fs_loop *l = tf(num, 1, den, 4);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_gm, 1);
	assert_rel(m.gm[0].ratio, 2.0, EXACT);
	assert_rel(m.gm[0].db, 20 * log10(2.0), EXACT);
	assert_rel(m.gm[0].w_rad_s, sqrt(3.0), EXACT);
	assert_rel(m.gm_db, 6.0206, 1e-4);
	assert_int_equal(m.n_pm, 0);
	assert_true(isnan(m.pm_deg));
	assert_true(isinf(m.delay_margin_s));
	assert_true(m.closed_loop_stable);
	assert_true(m.stability_from_poles);
	assert_false(m.open_loop_unstable);
	assert_string_equal(m.note, "");
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* GNU Octave control, margin.m test: 24/((s+1)(s+2)(s+3)): GM 2.50 at
 * 3.317 rad/s (exactly 2.5 at sqrt 11), PM 35.43 deg at 2.064 rad/s; with a
 * ZOH at T = 0.3 s: GM 1.41 at 2.48 rad/s, PM 18.60 deg at 2.04 rad/s. */
static void octave_24_over_s1_s2_s3_continuous_and_zoh_0_3(void **state)
{
	(void)state;
	const double p[] = { -1, 0, -2, 0, -3, 0 };
	fs_loop *l = zpk(NULL, 0, p, 3, 24);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_gm, 1);
	assert_int_equal(m.n_pm, 1);
	assert_rel(m.gm[0].ratio, 2.5, EXACT);
	assert_rel(m.gm[0].w_rad_s, sqrt(11.0), EXACT);
	assert_rel(m.pm[0].deg, 35.43, DIGITS4);
	assert_rel(m.pm[0].w_rad_s, 2.064, DIGITS4);
	assert_true(m.closed_loop_stable);
	assert_int_equal(m.nyquist_unstable, 0);
	fs_margins_clear(&m);

	fs_error err;
	assert_int_equal(fs_loop_set_sampling(l, 0.3, true, &err), FS_OK);
	margins(l, &m);
	assert_int_equal(m.n_gm, 1);
	assert_int_equal(m.n_pm, 1);
	assert_rel(m.gm[0].ratio, 1.41, DIGITS3);
	assert_rel(m.gm[0].w_rad_s, 2.48, DIGITS3);
	assert_rel(m.pm[0].deg, 18.60, DIGITS3);
	assert_rel(m.pm[0].w_rad_s, 2.04, DIGITS3);
	assert_rel(m.delay_margin_samples, m.delay_margin_s / 0.3, 1e-14);
	assert_true(m.closed_loop_stable);
	assert_true(m.stability_from_poles);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* The same sampled loop is stable, and unstable with its gain times 1.5
 * (above the GM of 1.41); poles and the margins' verdict agree. */
static void sampled_24_loop_goes_unstable_at_1_5_times_gain(void **state)
{
	(void)state;
	const double p[] = { -1, 0, -2, 0, -3, 0 };
	fs_loop *l = zpk(NULL, 0, p, 3, 24);
	fs_error err;
	assert_int_equal(fs_loop_set_sampling(l, 0.3, true, &err), FS_OK);
	assert_int_equal(cl_unstable(l), 0);
	assert_int_equal(fs_loop_set_gain(l, 1.5, &err), FS_OK);
	assert_int_equal(cl_unstable(l), 2);
	fs_margins m;
	margins(l, &m);
	assert_false(m.closed_loop_stable);
	assert_int_equal(m.closed_loop_unstable_poles, 2);
	assert_true(m.gm_db < 0);
	assert_true(m.pm_deg < 0);
	/* an unstable closed loop has no delay margin (docs/units.md) */
	assert_true(isnan(m.delay_margin_s));
	assert_true(isnan(m.delay_margin_samples));
	assert_non_null(strstr(m.note, "no delay margin"));
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* MATLAB allmargin documentation: 25/(s^3 + 10 s^2 + 10 s + 10): GM 3.6
 * at 3.1623 rad/s, PM 29.1104 deg at 1.7844 rad/s, delay margin
 * 0.2847 s. */
static void matlab_allmargin_25_over_s3_10s2_10s_10(void **state)
{
	(void)state;
	const double num[] = { 25 }, den[] = { 1, 10, 10, 10 };
	fs_loop *l = tf(num, 1, den, 4);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_gm, 1);
	assert_int_equal(m.n_pm, 1);
	assert_rel(m.gm[0].ratio, 3.6, EXACT);
	assert_rel(m.gm[0].w_rad_s, 3.1623, DIGITS4);
	assert_rel(m.pm[0].deg, 29.1104, 1e-5);
	assert_rel(m.pm[0].w_rad_s, 1.7844, DIGITS4);
	assert_rel(m.delay_margin_s, 0.2847, DIGITS4);
	assert_rel(m.pm[0].delay_s, m.delay_margin_s, 1e-15);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* With a transport lag the closed loop has no finite pole set: the Nyquist
 * count decides.  25/(s^3 + 10 s^2 + 10 s + 10) e^{-0.1 s}: the PM loses
 * 0.1 w_c rad exactly, the phase crossovers repeat, and the verdict flips
 * between 0.99 and 1.01 times the smallest GM. */
static void continuous_lag_stability_from_nyquist_flips_at_gm(void **state)
{
	(void)state;
	const double num[] = { 25 }, den[] = { 1, 10, 10, 10 };
	fs_loop *l = tf(num, 1, den, 4);
	fs_error err;
	assert_int_equal(fs_loop_set_delay(l, 0.1, &err), FS_OK);
	fs_margins m;
	margins(l, &m);
	assert_false(m.stability_from_poles);
	assert_true(m.closed_loop_stable);
	assert_int_equal(m.n_pm, 1);
	assert_rel(m.pm[0].deg, 29.1104 - 0.1 * m.pm[0].w_rad_s * 180 / M_PI,
		   1e-4);
	assert_true(m.n_gm > 5);
	for (size_t i = 1; i < m.n_gm; i++)
		assert_true(m.gm[i].w_rad_s > m.gm[i - 1].w_rad_s);
	double gm = m.gm_ratio;
	fs_margins_clear(&m);
	assert_int_equal(fs_loop_set_gain(l, 0.99 * gm, &err), FS_OK);
	margins(l, &m);
	assert_true(m.closed_loop_stable);
	fs_margins_clear(&m);
	assert_int_equal(fs_loop_set_gain(l, 1.01 * gm, &err), FS_OK);
	margins(l, &m);
	assert_false(m.closed_loop_stable);
	assert_int_equal(m.closed_loop_unstable_poles, 2);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* 0.5/(s (s + 1)) * 100/(s^2 + 0.02 s + 100): the resonance at 10 rad/s
 * (zeta = 0.001) lifts |L| above 1 again: three gain crossovers, all
 * reported ascending, and none missed by a 10^6-point brute-force scan. */
static void resonance_gives_three_gain_crossovers_ascending(void **state)
{
	(void)state;
	const double p[] = { 0, 0, -1, 0, -0.01, sqrt(100 - 1e-4), -0.01,
			     -sqrt(100 - 1e-4) };
	fs_loop *l = zpk(NULL, 0, p, 4, 50);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_pm, 3);
	for (size_t i = 0; i < m.n_pm; i++) {
		assert_rel(mag(l, m.pm[i].w_rad_s), 1.0, 1e-9);
		if (i)
			assert_true(m.pm[i].w_rad_s > m.pm[i - 1].w_rad_s);
	}
	assert_true(m.pm[1].w_rad_s > 9.9 && m.pm[2].w_rad_s < 10.1);
	int brute = 0;
	double prev = log(mag(l, 1e-2));
	for (int i = 1; i <= 1000000; i++) {
		double f = log(mag(l, 1e-2 * pow(1e4, i / 1e6)));
		brute += (f > 0) != (prev > 0);
		prev = f;
	}
	assert_int_equal(brute, 3);
	assert_int_equal(m.closed_loop_unstable_poles, cl_unstable(l));
	assert_int_equal(m.nyquist_unstable, m.closed_loop_unstable_poles);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* K/(s (s + 1)), K = 2: one gain crossover at w_c^2 = (sqrt(1 + 4 K^2) -
 * 1)/2, PM = 90 - atan(w_c), no phase crossover (GM +inf), stable; the
 * Nichols phase starts at -90 deg. */
static void integrator_k_over_s_s_plus_1(void **state)
{
	(void)state;
	const double p[] = { 0, 0, -1, 0 };
	fs_loop *l = zpk(NULL, 0, p, 2, 2);
	fs_margins m;
	margins(l, &m);
	double wc = sqrt((sqrt(17.0) - 1) / 2);
	assert_int_equal(m.n_pm, 1);
	assert_rel(m.pm[0].w_rad_s, wc, EXACT);
	assert_rel(m.pm[0].deg, 90 - atan(wc) * 180 / M_PI, EXACT);
	assert_int_equal(m.n_gm, 0);
	assert_true(isinf(m.gm_db) && m.gm_db > 0);
	assert_true(m.closed_loop_stable);
	assert_int_equal(m.nyquist_unstable, 0);
	double w[3], g[3], ph[3];
	fs_error err;
	assert_int_equal(fs_margins_nichols(l, 1e-3, 1e3, 3, w, g, ph, &err),
			 FS_OK);
	assert_rel(ph[0], -90 - atan(1e-3) * 180 / M_PI, 1e-12);
	assert_rel(ph[2], -90 - atan(1e3) * 180 / M_PI, 1e-12);
	assert_rel(g[1], 20 * log10(2 / sqrt(2.0)), 1e-12);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* 10/((s - 1)(s + 5)): open loop unstable (flagged, with the note), L(0) =
 * -2 is a phase crossover at w = 0 with GM 0.5 (-6.02 dB, a lower limit);
 * closed loop s^2 + 4 s + 5 stable, and unstable at gain 0.4 (below it),
 * the poles and the Nyquist count agreeing both times. */
static void unstable_open_loop_is_flagged_with_lower_gm(void **state)
{
	(void)state;
	const double p[] = { 1, 0, -5, 0 };
	fs_loop *l = zpk(NULL, 0, p, 2, 10);
	fs_margins m;
	margins(l, &m);
	assert_true(m.open_loop_unstable);
	assert_int_equal(m.open_loop_unstable_poles, 1);
	assert_non_null(strstr(m.note, "lower"));
	assert_int_equal(m.n_gm, 1);
	assert_true(m.gm[0].w_rad_s == 0);
	assert_rel(m.gm[0].ratio, 0.5, 1e-13);
	assert_rel(m.gm_db, -6.0206, 1e-4);
	assert_true(m.closed_loop_stable);
	assert_int_equal(cl_unstable(l), 0);
	assert_int_equal(m.nyquist_unstable, 0);
	fs_margins_clear(&m);
	fs_error err;
	assert_int_equal(fs_loop_set_gain(l, 0.4, &err), FS_OK);
	margins(l, &m);
	assert_false(m.closed_loop_stable);
	assert_int_equal(cl_unstable(l), 1);
	assert_int_equal(m.closed_loop_unstable_poles, 1);
	assert_int_equal(m.nyquist_unstable, 1);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* |L(0)| = 1 exactly (1/(s + 1)): a gain crossover at w = 0 with PM 180
 * and no delay margin; nothing else, nothing crashes. */
static void unity_dc_gain_is_a_crossover_at_w_0(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 1 };
	fs_loop *l = tf(num, 1, den, 2);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_pm, 1);
	assert_true(m.pm[0].w_rad_s == 0);
	assert_rel(m.pm[0].deg, 180, 1e-12);
	assert_true(isinf(m.delay_margin_s));
	assert_int_equal(m.n_gm, 0);
	assert_true(m.closed_loop_stable);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* ZOH + 1/(s + 1), T = 0.3: L(-1) = -(1 - a)/(1 + a) < 0, so the Nyquist
 * frequency pi/T itself is the phase crossover, GM (1 + a)/(1 - a). */
static void phase_crossover_at_nyquist_frequency(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 1 }, T = 0.3, a = exp(-T);
	fs_loop *l = tf(num, 1, den, 2);
	fs_error err;
	assert_int_equal(fs_loop_set_sampling(l, T, true, &err), FS_OK);
	fs_margins m;
	margins(l, &m);
	assert_int_equal(m.n_gm, 1);
	assert_true(m.gm[0].w_rad_s == M_PI / T);
	assert_rel(m.gm[0].ratio, (1 + a) / (1 - a), 1e-12);
	assert_true(m.closed_loop_stable);
	fs_margins_clear(&m);
	fs_loop_free(&l);
}

/* The Nichols phase of e^{-s}/(s + 1) is -atan w - w (in degrees) without
 * a single wrap, though 50 points over 0.01 ... 100 rad/s step by up to
 * 2000 deg (the refinement runs between them). */
static void nichols_phase_of_lag_is_unwrapped(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 1 };
	fs_loop *l = tf(num, 1, den, 2);
	fs_error err;
	assert_int_equal(fs_loop_set_delay(l, 1.0, &err), FS_OK);
	double w[50], g[50], ph[50];
	assert_int_equal(fs_margins_nichols(l, 1e-2, 1e2, 50, w, g, ph, &err),
			 FS_OK);
	for (int i = 0; i < 50; i++) {
		assert_rel(w[i], 1e-2 * pow(1e4, i / 49.0), 1e-13);
		assert_rel(ph[i], -(atan(w[i]) + w[i]) * 180 / M_PI, 1e-10);
		assert_rel(g[i], -10 * log10(1 + w[i] * w[i]), 1e-10);
	}
	assert_int_equal(fs_margins_nichols(l, 1, 1, 50, w, g, ph, &err),
			 FS_ERR_INPUT);
	fs_loop_free(&l);
}

static void bad_options_are_fs_err_input(void **state)
{
	(void)state;
	const double num[] = { 1 }, den[] = { 1, 1 };
	fs_loop *l = tf(num, 1, den, 2);
	fs_margins_opts o;
	fs_margins_opts_default(&o);
	assert_int_equal(o.n_points, 2000);
	o.n_points = 1;
	fs_margins m;
	fs_error err;
	assert_int_equal(fs_margins_compute(l, &o, &m, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "grid points"));
	assert_null(m.gm);
	fs_margins_opts_default(&o);
	o.w_min_rad_s = 10, o.w_max_rad_s = 1;
	assert_int_equal(fs_margins_compute(l, &o, &m, &err), FS_ERR_INPUT);
	fs_margins_clear(&m);
	fs_margins_clear(NULL);
	fs_loop_free(&l);
}

/* The 49.44 Hz mode of the Chapter VII stand (zeta = 0.00867) as a lone
 * second-order loop: 200 log-spaced points jump across its resonance
 * (the figure's straight-edged polygon); the adaptive locus keeps every
 * step within 0.5 dB and 1 deg, keeps the base points, and each point's
 * gain and phase equal the closed form of w_n^2 / (w_n^2 - w^2 + 2 j zeta
 * w_n w). */
/* The Nyquist plot of the same light mode (w_n^2 / (s^2 + 2 zeta w_n s +
 * w_n^2), a circle of diameter 1 / (2 zeta) = 57.7 through the origin):
 * with the chord criterion every step of L inside |L| <= 4 is at most
 * 4/150 long in the plane, the 0.5 dB / 1 deg grid alone has longer ones
 * there, and outside the view the chord does not refine. */
static void response_adaptive_bounds_the_nyquist_chord(void **state)
{
	(void)state;
	const double wn = 2 * M_PI * 49.44, z = 0.00867;
	const double num[] = { wn * wn }, den[] = { 1, 2 * z * wn, wn * wn };
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_tf(num, 1, den, 3, &l, &err), FS_OK);
	double longest[2] = { 0, 0 };
	size_t count[2] = { 0, 0 };
	for (int k = 0; k < 2; k++) {
		fs_margins_refine r = { .max_db = 0.5, .max_deg = 1, .max_n = 100000,
					.max_chord = k ? 4.0 / 150 : 0, .chord_radius = 4 };
		double *w, *g, *p;
		size_t n;
		assert_int_equal(fs_margins_response_adaptive(l, NULL, 1, 1e4, 200, &r, &w,
							      &g, &p, &n, &err), FS_OK);
		for (size_t i = 1; i < n; i++) {
			double m0 = pow(10, g[i - 1] / 20), m1 = pow(10, g[i] / 20);
			double complex a = m0 * cexp(I * p[i - 1] * M_PI / 180);
			double complex b = m1 * cexp(I * p[i] * M_PI / 180);
			if (m0 <= 4 || m1 <= 4)
				longest[k] = fmax(longest[k], cabs(b - a));
		}
		count[k] = n;
		free(w);
	}
	assert_true(longest[0] > 4.0 / 150);
	assert_true(longest[1] <= 4.0 / 150 * (1 + 1e-12));
	assert_true(count[1] > count[0]);
	fs_margins_refine bad = { .max_db = 0.5, .max_deg = 1, .max_n = 1000,
				  .max_chord = -1 };
	double *w;
	double *g, *p;
	size_t n;
	assert_int_equal(fs_margins_response_adaptive(l, NULL, 1, 1e4, 200, &bad, &w, &g,
						      &p, &n, &err), FS_ERR_INPUT);
	fs_loop_free(&l);
}

static void nichols_adaptive_locus_is_smooth_at_a_light_mode(void **state)
{
	(void)state;
	const double wn = 2 * M_PI * 49.44, z = 0.00867;
	const double num[] = { wn * wn }, den[] = { 1, 2 * z * wn, wn * wn };
	fs_loop *l = NULL;
	fs_error err;
	assert_int_equal(fs_loop_create_tf(num, 1, den, 3, &l, &err), FS_OK);
	double w[200], g[200], ph[200];
	assert_int_equal(fs_margins_nichols(l, 1, 1e4, 200, w, g, ph, &err), FS_OK);
	double jump = 0;
	for (int i = 1; i < 200; i++)
		jump = fmax(jump, fabs(g[i] - g[i - 1]));
	assert_true(jump > 10); /* the fixed grid steps over the peak */
	double *aw, *ag, *ap;
	size_t n = 0;
	assert_int_equal(fs_margins_nichols_adaptive(l, NULL, 1, 1e4, 200, 0.5, 1.0,
						     20000, &aw, &ag, &ap, &n, &err), FS_OK);
	assert_true(n > 200 && n < 20000);
	assert_true(aw[0] == w[0] && aw[n - 1] == w[199]);
	size_t k = 0;
	for (size_t i = 0; i < n; i++) {
		if (i > 0) {
			assert_true(aw[i] > aw[i - 1]);
			assert_true(fabs(ag[i] - ag[i - 1]) <= 0.5);
			assert_true(fabs(ap[i] - ap[i - 1]) <= 1.0);
		}
		double complex L = wn * wn / (wn * wn - aw[i] * aw[i] + 2 * I * z * wn * aw[i]);
		assert_true(fabs(ag[i] - 20 * log10(cabs(L))) < 1e-9);
		assert_true(fabs(ap[i] - carg(L) * 180 / M_PI) < 1e-9);
		if (k < 200 && aw[i] == w[k])
			k++;
	}
	assert_int_equal(k, 200); /* every base point is there */
	free(aw);
	fs_loop_free(&l);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(python_control_s3_2s2_3s_4_has_gm_2_at_sqrt3),
		cmocka_unit_test(octave_24_over_s1_s2_s3_continuous_and_zoh_0_3),
		cmocka_unit_test(sampled_24_loop_goes_unstable_at_1_5_times_gain),
		cmocka_unit_test(matlab_allmargin_25_over_s3_10s2_10s_10),
		cmocka_unit_test(continuous_lag_stability_from_nyquist_flips_at_gm),
		cmocka_unit_test(resonance_gives_three_gain_crossovers_ascending),
		cmocka_unit_test(integrator_k_over_s_s_plus_1),
		cmocka_unit_test(unstable_open_loop_is_flagged_with_lower_gm),
		cmocka_unit_test(unity_dc_gain_is_a_crossover_at_w_0),
		cmocka_unit_test(phase_crossover_at_nyquist_frequency),
		cmocka_unit_test(nichols_phase_of_lag_is_unwrapped),
		cmocka_unit_test(bad_options_are_fs_err_input),
		cmocka_unit_test(nichols_adaptive_locus_is_smooth_at_a_light_mode),
		cmocka_unit_test(response_adaptive_bounds_the_nyquist_chord),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
