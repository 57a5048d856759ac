/*
 * test_tsti.c - unit tests of src/analysis/tsti.c: the Thrust Spectral
 * Transient Intensity of Kroeger (1964) Chapter X against the closed forms
 * of the step (2), the ramp (eq. 10.7), the versed-sine front (eq. 10.8),
 * the rectangular pulse and the damped step; against a tight rk8pd
 * integration of eq. 10.5 with damping for shapes, Steffen and RASP .eng
 * tables; the band of the Chapter VII trapezoid presets against eq. 10.13;
 * the error budget of eq. 8.5; and bad input.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "model/preset.h"
#include "test-config.h"
#include "model/thrust.h"
#include "analysis/tsti.h"
#include "test-util.h"

#define PI 3.14159265358979323846

/* ---- helpers ------------------------------------------------------------ */

static fs_thrust *make_spec(const fs_thrust_spec *s)
{
	fs_thrust *th = NULL;
	fs_error err;
	if (fs_thrust_create(s, &th, &err))
		fail_msg("fs_thrust_create: %s", err.msg);
	return th;
}

static fs_thrust *make_trapezoid(double peak, double rise, double fall,
				 double burn)
{
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.shape = FS_THRUST_TRAPEZOID;
	s.peak = peak;
	s.rise_s = rise;
	s.fall_s = fall;
	s.burn_time_s = burn;
	return make_spec(&s);
}

static fs_thrust *make_preset_thrust(const char *name)
{
	static fs_config cfg;
	fs_error err;
	if (fs_preset_load(fs_test_path(FS_PRESETS_DIR, name), &cfg, &err))
		fail_msg("%s: %s", name, err.msg);
	return make_spec(&cfg.thrust);
}

static double tsti_at(fs_tsti *ts, double wn, double *t_peak)
{
	double y;
	fs_error err;
	if (fs_tsti_eval(ts, wn, &y, t_peak, &err))
		fail_msg("fs_tsti_eval: %s", err.msg);
	return y;
}

/* ---- reference: eq. 10.5 integrated with rk8pd ---------------------------- */

typedef struct {
	const fs_thrust *th;
	double w, zeta, norm;
} ode_par;

static int ode_rhs(double t, const double y[], double f[], void *p)
{
	const ode_par *o = p;
	f[0] = y[1];
	f[1] = o->w * o->w * (fs_thrust_eval(o->th, t) * o->norm - y[0]) -
	       2 * o->zeta * o->w * y[1];
	return GSL_SUCCESS;
}

static void ode_go(gsl_odeiv2_driver *d, double *t, double t1, double y[2])
{
	if (t1 > *t && gsl_odeiv2_driver_apply(d, t, t1, y) != GSL_SUCCESS)
		fail_msg("rk8pd failed at t = %g", *t);
}

/* Breakpoints: knots of a table, else the shape's breakpoints. */
static size_t ode_stops(const fs_thrust *th, const double **bp)
{
	size_t n = fs_thrust_knots(th, bp, NULL, NULL);
	return n ? n : fs_thrust_breakpoints(th, bp);
}

/* Dense resampling of the two sample steps around the best sample, from
 * the state y_a at the sample before it (t_a): 20000 substeps put the
 * sampled peak within ~1e-11 of the true one. */
static double ode_refine(gsl_odeiv2_driver *d, double t_a, const double y_a[2],
			 double span, double *t_peak)
{
	double t = t_a, y[2] = { y_a[0], y_a[1] }, best = fabs(y[0]);
	*t_peak = t_a;
	gsl_odeiv2_driver_reset(d);
	for (int i = 1; i <= 20000; i++) {
		ode_go(d, &t, t_a + span * i / 20000.0, y);
		if (fabs(y[0]) > best) {
			best = fabs(y[0]);
			*t_peak = t;
		}
	}
	return best;
}

/* max |y| sampled at 1/256 of a period up to 4 periods (or 20 zeta / w)
 * after the curve, then refined around the best sample. */
static double ode_tsti(const fs_thrust *th, double w, double zeta,
		       double *t_peak)
{
	ode_par o = { th, w, zeta, 1 / fs_thrust_peak(th) };
	gsl_odeiv2_system sys = { ode_rhs, NULL, 2, &o };
	double per = 2 * PI / w;
	gsl_odeiv2_driver *d = gsl_odeiv2_driver_alloc_y_new(
		&sys, gsl_odeiv2_step_rk8pd, per / 1000, 1e-13, 1e-12);
	const double *bp;
	size_t nb = ode_stops(th, &bp);
	double t = bp[0], y[2] = { 0, 0 }, dt = per / 256;
	double t_stop = bp[nb - 1] + fmax(4 * per, 20 * zeta / w);
	double best = 0, t_prev = t, y_prev[2] = { 0, 0 };
	double t_a = t, y_a[2] = { 0, 0 };
	size_t k = 1;
	while (t < t_stop) {
		double t1 = fmin(t + dt, t_stop);
		if (k < nb && bp[k] <= t1)
			t1 = bp[k++];
		ode_go(d, &t, t1, y);
		if (fabs(y[0]) > best) {
			best = fabs(y[0]);
			t_a = t_prev;
			memcpy(y_a, y_prev, sizeof y_a);
		}
		t_prev = t;
		memcpy(y_prev, y, sizeof y_prev);
	}
	double r = ode_refine(d, t_a, y_a, fmin(2 * dt, t_stop - t_a), t_peak);
	gsl_odeiv2_driver_free(d);
	return fmax(best, r);
}

static void check_vs_ode(const fs_thrust *th, const double *zeta, int nz,
			 const double *f_hz, int nf)
{
	fs_tsti *ts = NULL;
	fs_error err;
	double worst = 0;
	assert_int_equal(fs_tsti_create(th, &ts, &err), FS_OK);
	for (int i = 0; i < nz; i++) {
		assert_int_equal(fs_tsti_set_zeta(ts, zeta[i], &err), FS_OK);
		for (int j = 0; j < nf; j++) {
			double w = 2 * PI * f_hz[j], tp, tp_ode;
			double y = tsti_at(ts, w, &tp);
			double want = ode_tsti(th, w, zeta[i], &tp_ode);
			if (!(fabs(y - want) <= 1e-5 * want))
				fail_msg("zeta %g f %g Hz: TSTI %.10g, rk8pd %.10g",
					 zeta[i], f_hz[j], y, want);
			worst = fmax(worst, fabs(y - want) / want);
			/* the time may differ between equal maxima */
			assert_true(isfinite(tp));
		}
	}
	print_message("  largest |TSTI - rk8pd| / rk8pd: %.2e\n", worst);
	fs_tsti_free(&ts);
}

/* ---- closed forms ----------------------------------------------------------- */

/* Step (eq. 10.6, "design manuals call for a factor of two"): TSTI = 2 at
 * every frequency, undamped, peak half a period after ignition. */
static void test_step_is_two_eq_10_6(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.peak = 2800;
	s.start_s = 0.25;
	fs_thrust *th = make_spec(&s);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	for (double f = 0.01; f < 1e5; f *= 1.7) {
		double tp, y = tsti_at(ts, 2 * PI * f, &tp);
		assert_rel(y, 2.0, 1e-15);
		assert_rel(tp, 0.25 + 0.5 / f, 1e-12);
	}
	fs_tsti_free(&ts);
	fs_thrust_free(&th);

	th = make_preset_thrust("kroeger-ch7-step.yaml");
	double w[3] = { 3, 300, 30000 }, y[3];
	assert_int_equal(fs_tsti_compute(th, 0, 0, w, 3, y, NULL, NULL), FS_OK);
	for (int i = 0; i < 3; i++)
		assert_rel(y[i], 2.0, 1e-15);
	fs_thrust_free(&th);
}

/* Damped step: 1 + exp(-zeta pi / sqrt(1 - zeta^2)) at t = pi / w_d; at
 * zeta >= 1 the response only approaches 1 (t = +inf). */
static void test_damped_step_overshoot(void **state)
{
	(void)state;
	fs_thrust_spec s;
	fs_thrust_spec_default(&s);
	s.peak = 10;
	fs_thrust *th = make_spec(&s);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	const double z[4] = { 0.03, 0.3, 0.7, 0.999 };
	for (int i = 0; i < 4; i++) {
		assert_int_equal(fs_tsti_set_zeta(ts, z[i], NULL), FS_OK);
		double w = 123.4, tp, y = tsti_at(ts, w, &tp);
		double r = sqrt(1 - z[i] * z[i]);
		assert_rel(y, 1 + exp(-z[i] * PI / r), 1e-12);
		assert_rel(tp, PI / (w * r), 1e-10);
	}
	const double zo[3] = { 1.0, 1.5, 40.0 };
	for (int i = 0; i < 3; i++) {
		assert_int_equal(fs_tsti_set_zeta(ts, zo[i], NULL), FS_OK);
		double tp, y = tsti_at(ts, 50, &tp);
		assert_rel(y, 1.0, 1e-15);
		assert_true(isinf(tp));
	}
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* Ramp of rise tau on a long plateau (eq. 10.7, read with the absolute
 * value the side lobes need): 1 + |sin(w tau / 2) / (w tau / 2)|.  The slow
 * fall cannot raise the peak (its residual adds at most |sinc| <= 1). */
static void test_ramp_eq_10_7(void **state)
{
	(void)state;
	double tau = 0.01;
	fs_thrust *th = make_trapezoid(2800, tau, 2.0, 12.0);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	for (int i = 0; i < 400; i++) {
		double w = 5 * pow(2000.0, i / 399.0), x = w * tau / 2;
		double tp, y = tsti_at(ts, w, &tp);
		assert_rel(y, 1 + fabs(sin(x) / x), 1e-6);
		assert_true(tp >= tau && tp < 10);
	}
	/* the nulls of the sinc: exactly 1 at w tau = 2 pi k */
	for (int k = 1; k <= 5; k++)
		assert_rel(tsti_at(ts, 2 * PI * k / tau, NULL), 1.0, 1e-12);
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* Rectangular pulse of length D (the Chapter VII pulse preset): the shock
 * spectrum 2 |sin(w D / 2)| for w D < pi, 2 above; both ends are jumps. */
static void test_pulse_shock_spectrum(void **state)
{
	(void)state;
	fs_thrust *th = make_preset_thrust("kroeger-ch7-pulse-m1.yaml");
	double D = fs_thrust_burn_end(th) - fs_thrust_burn_start(th);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	for (double w = 0.05; w < 1e4; w *= 1.37) {
		double want = w * D < PI ? 2 * fabs(sin(w * D / 2)) : 2.0;
		assert_rel(tsti_at(ts, w, NULL), want, 1e-12);
	}
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* Versed-sine front T = (1 - cos(pi t / tau)) / 2, then 1.  Own closed form:
 * on the front, with W = pi / tau,
 *   y = 1/2 - (w^2 cos Wt - W^2 cos wt) / (2 (w^2 - W^2)),
 * after it y oscillates about 1 with amplitude R = |pi^2 cos(w tau / 2) /
 * (pi^2 - w^2 tau^2)| (eq. 10.8 with the sign of its denominator turned,
 * as w -> 0 must give the step's 2, and an absolute value). */
static double versine_y(double w, double tau, double t)
{
	double W = PI / tau;
	return 0.5 - (w * w * cos(W * t) - W * W * cos(w * t)) /
			     (2 * (w * w - W * W));
}

static double versine_peak(double w, double tau)
{
	double x = w * tau, R = fabs(PI * PI * cos(x / 2) / (PI * PI - x * x));
	double m = 1 + R;
	for (int i = 0; i <= 20000; i++)
		m = fmax(m, fabs(versine_y(w, tau, tau * i / 20000.0)));
	return m;
}

static void test_versed_sine_eq_10_8(void **state)
{
	(void)state;
	double tau = 0.02;
	/* the front on a dense linear table, then a long plateau and a slow
	 * linear fall (which cannot raise the peak, as for the ramp) */
	enum { NF = 4001 };
	static double t[NF + 2], f[NF + 2];
	for (int i = 0; i < NF; i++) {
		t[i] = tau * i / (NF - 1);
		f[i] = 0.5 * (1 - cos(PI * t[i] / tau));
	}
	t[NF] = 10;
	f[NF] = 1;
	t[NF + 1] = 12;
	f[NF + 1] = 0;
	fs_thrust *th = NULL;
	assert_int_equal(fs_thrust_create_table(t, f, NF + 2, FS_INTERP_LINEAR,
						&th, NULL), FS_OK);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	for (int i = 0; i < 120; i++) {
		double w = 3 * pow(1000.0, i / 119.0), x = w * tau;
		if (fabs(x - PI) < 1e-3)
			continue; /* the closed form's 0/0 */
		double want = versine_peak(w, tau);
		/* the exact peak is eq. 10.8 (corrected): it comes after the front */
		assert_rel(want, 1 + fabs(PI * PI * cos(x / 2) / (PI * PI - x * x)),
			   1e-12);
		/* linear interpolation of the front errs by <= pi^2 / (16 N^2) =
		 * 3.9e-8 of the peak, which the undamped oscillator carries
		 * into y by at most w tau times: 1e-5 covers w tau <= 60 */
		assert_rel(tsti_at(ts, w, NULL), want, 1e-5);
	}
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* ---- damping against rk8pd ------------------------------------------------ */

/* Figure 7-16 trapezoid (0.010 s ramp) at zeta = 0.05, 0.3 (Kroeger's
 * stands have zeta ~ 0.03) and the critical and overdamped cases. */
static void test_damped_trapezoid_vs_rk8pd(void **state)
{
	(void)state;
	fs_thrust *th = make_preset_thrust("kroeger-ch7-ramp010.yaml");
	const double z[5] = { 0.0, 0.05, 0.3, 1.0, 2.5 };
	const double f[4] = { 2.0, 13.0, 47.0, 150.0 };
	check_vs_ode(th, z, 5, f, 4);
	fs_thrust_free(&th);
}

/* A Steffen table: cubic pieces (Appendix C, eq. C.2). */
static void test_damped_steffen_vs_rk8pd(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	if (fs_test_load_curve(fs_test_path(FS_TESTDATA_DIR "/tsti",
					    "motor_steffen.csv"), NULL, FS_INTERP_STEFFEN, &th, NULL, &err))
		fail_msg("%s", err.msg);
	const double z[5] = { 0.0, 0.05, 0.3, 1.0, 2.5 };
	const double f[5] = { 3.0, 20.0, 90.0, 300.0, 700.0 };
	check_vs_ode(th, z, 5, f, 5);
	fs_thrust_free(&th);
}

/* A RASP .eng motor (linear table of the C6). */
static void test_damped_eng_vs_rk8pd(void **state)
{
	(void)state;
	fs_thrust *th = NULL;
	fs_error err;
	if (fs_test_load_curve(fs_test_path(FS_TESTDATA_DIR "/thrust",
					    "motors.eng"),
			       "C6", FS_INTERP_LINEAR, &th, NULL, &err))
		fail_msg("%s", err.msg);
	const double z[3] = { 0.0, 0.05, 0.3 };
	const double f[3] = { 5.0, 40.0, 160.0 };
	check_vs_ode(th, z, 3, f, 3);
	fs_thrust_free(&th);
}

/* ---- Chapter VII presets: band against eq. 10.13 -------------------------- */

/* Root of sin(u)/u = c on [a, b] by bisection. */
static double sinc_root(double c, double a, double b)
{
	double fa = sin(a) / a - c;
	for (int i = 0; i < 200; i++) {
		double m = 0.5 * (a + b), fm = sin(m) / m - c;
		if ((fm < 0) == (fa < 0))
			a = m, fa = fm;
		else
			b = m;
	}
	return 0.5 * (a + b);
}

static void check_band(const char *preset, double tau)
{
	fs_thrust *th = make_preset_thrust(preset);
	fs_tsti *ts = NULL;
	fs_error err;
	assert_int_equal(fs_tsti_create(th, &ts, &err), FS_OK);
	enum { N = 400 };
	double w[N], y[N];
	for (int i = 0; i < N; i++) {
		w[i] = 2 * PI * (0.06 / tau) * pow(100 / 0.06, i / (N - 1.0));
		y[i] = tsti_at(ts, w[i], NULL);
	}
	/* about 2 at the low end (step-like front), about 1 for a rigid stand */
	assert_true(y[0] > 1.99);
	assert_true(y[N - 1] < 1.01 && y[N - 1] > 1 - 1e-12);

	fs_tsti_cross r;
	double w_lo, w_hi;
	assert_int_equal(fs_tsti_crossing(ts, w, y, N, FS_TSTI_BAND_LO_LEVEL, &r,
					  &w_lo, &err), FS_OK);
	assert_int_equal(r, FS_TSTI_CROSS_FOUND);
	assert_int_equal(fs_tsti_crossing(ts, w, y, N, FS_TSTI_BAND_HI_LEVEL, &r,
					  &w_hi, &err), FS_OK);
	assert_int_equal(r, FS_TSTI_CROSS_FOUND);
	/* the trapezoid's front is the ramp of eq. 10.7: main lobe through 1.9,
	 * the second side lobe (max 1.128) the last through 1.1 */
	double x_lo = 2 * sinc_root(0.9, 1e-6, PI);
	double x_hi = 2 * sinc_root(0.1, 7.7253, 3 * PI);
	assert_rel(w_lo * tau, x_lo, 1e-8);
	assert_rel(w_hi * tau, x_hi, 1e-8);

	/* eq. 10.13 in Hz: 1/(10 tau) and 1/tau */
	fs_tsti_eq_10_13 k;
	fs_tsti_kroeger_band(ts, &k);
	assert_rel(k.tau_s, tau, 1e-12);
	assert_rel(k.lo_hz, 0.1 / tau, 1e-12);
	assert_rel(k.hi_hz, 1.0 / tau, 1e-12);
	/* ... which puts the TSTI at 1.984 ("very near 2") and exactly 1 */
	assert_rel(tsti_at(ts, 2 * PI * k.lo_hz, NULL), 1 + sin(0.1 * PI) /
		   (0.1 * PI), 1e-9);
	assert_rel(tsti_at(ts, 2 * PI * k.hi_hz, NULL), 1.0, 1e-9);
	/* measured band in Hz: [0.253, 2.72] / tau, about eq. 10.13's */
	double lo_hz = w_lo / (2 * PI), hi_hz = w_hi / (2 * PI);
	assert_true(lo_hz > k.lo_hz && lo_hz < k.hi_hz);
	assert_true(hi_hz > k.hi_hz && hi_hz < 3 * k.hi_hz);
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

static void test_ch7_presets_band_eq_10_13(void **state)
{
	(void)state;
	check_band("kroeger-ch7.yaml", 0.001);
	check_band("kroeger-ch7-ramp010.yaml", 0.010);
	check_band("kroeger-ch7-ramp100.yaml", 0.100);

	/* below 1/burn the 1 s firing acts as an impulse: TSTI ~ w I / T_max */
	fs_thrust *th = make_preset_thrust("kroeger-ch7.yaml");
	double w = 2 * PI * 0.05, y;
	assert_int_equal(fs_tsti_compute(th, 0, 0, &w, 1, &y, NULL, NULL), FS_OK);
	assert_rel(y, w * 1.0, 1e-2);
	fs_thrust_free(&th);

	/* a step has no finite rise time: eq. 10.13's band is at infinity */
	th = make_preset_thrust("kroeger-ch7-step.yaml");
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	fs_tsti_eq_10_13 k;
	fs_tsti_kroeger_band(ts, &k);
	assert_true(k.tau_s == 0 && isinf(k.lo_hz) && isinf(k.hi_hz));
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* ---- error budget, eq. 8.5 --------------------------------------------------- */

static void test_budget_eq_8_5(void **state)
{
	(void)state;
	fs_tsti_budget b = { .eps_f = 0.001, .eps_a = 0.01, .eps_m = 0.02,
			     .mu = 0.5 };
	assert_int_equal(fs_tsti_budget_check(&b, NULL), FS_OK);
	/* eps_f + (TSTI - 1)(eps_a + mu eps_m) = 0.001 + 0.5 * 0.02 */
	assert_rel(fs_tsti_eps_max(&b, 1.5), 0.011, 1e-15);
	assert_rel(fs_tsti_eps_max(&b, 2.0), 0.021, 1e-15);
	assert_rel(fs_tsti_eps_max(&b, 1.0), 0.001, 1e-15);
	assert_rel(fs_tsti_allowed(&b, 0.003), 1.1, 1e-14);

	/* the ramp: target 0.3 % allows TSTI 1.1, reached at the band's top */
	double tau = 0.01;
	fs_thrust *th = make_trapezoid(1000, tau, 1.0, 12.0);
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(th, &ts, NULL), FS_OK);
	enum { N = 300 };
	double w[N], y[N];
	for (int i = 0; i < N; i++) {
		w[i] = 10 * pow(1000.0, i / (N - 1.0));
		y[i] = tsti_at(ts, w[i], NULL);
	}
	fs_tsti_cross r;
	double w_min;
	assert_int_equal(fs_tsti_min_wn(ts, w, y, N, &b, 0.003, &r, &w_min, NULL),
			 FS_OK);
	assert_int_equal(r, FS_TSTI_CROSS_FOUND);
	assert_rel(fs_tsti_eps_max(&b, tsti_at(ts, w_min, NULL)), 0.003, 1e-6);
	assert_rel(w_min * tau, 2 * sinc_root(0.1, 7.7253, 3 * PI), 1e-8);
	/* and above it every grid point passes */
	for (int i = 0; i < N; i++)
		if (w[i] > w_min)
			assert_true(fs_tsti_eps_max(&b, y[i]) <= 0.003);

	/* a target below eps_f: no stand; a loose one: the whole grid */
	assert_int_equal(fs_tsti_min_wn(ts, w, y, N, &b, 0.0005, &r, &w_min, NULL),
			 FS_OK);
	assert_int_equal(r, FS_TSTI_CROSS_ABOVE);
	assert_true(isnan(w_min));
	assert_int_equal(fs_tsti_min_wn(ts, w, y, N, &b, 0.5, &r, &w_min, NULL),
			 FS_OK);
	assert_int_equal(r, FS_TSTI_CROSS_BELOW);
	assert_rel(w_min, w[0], 0);
	/* no inertial error terms: any TSTI passes */
	fs_tsti_budget b0 = { .eps_f = 0.001 };
	assert_true(isinf(fs_tsti_allowed(&b0, 0.002)));
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
}

/* ---- bad input ----------------------------------------------------------- */

static void test_bad_input(void **state)
{
	(void)state;
	fs_error err;
	fs_tsti *ts = NULL;
	assert_int_equal(fs_tsti_create(NULL, &ts, &err), FS_ERR_INPUT);
	assert_null(ts);
	fs_thrust *th = make_trapezoid(10, 0.1, 0.1, 1);
	assert_int_equal(fs_tsti_create(th, NULL, &err), FS_ERR_INPUT);
	assert_int_equal(fs_tsti_create(th, &ts, &err), FS_OK);
	assert_int_equal(fs_tsti_set_zeta(ts, -0.1, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "zeta"));
	assert_int_equal(fs_tsti_set_zeta(ts, NAN, &err), FS_ERR_INPUT);
	assert_int_equal(fs_tsti_set_zeta(ts, INFINITY, &err), FS_ERR_INPUT);
	assert_int_equal(fs_tsti_set_rated(ts, -5, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "rated"));
	double y;
	assert_int_equal(fs_tsti_eval(ts, 0, &y, NULL, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "natural frequency"));
	assert_int_equal(fs_tsti_eval(ts, -3, &y, NULL, &err), FS_ERR_INPUT);
	assert_int_equal(fs_tsti_eval(ts, NAN, &y, NULL, &err), FS_ERR_INPUT);
	assert_int_equal(fs_tsti_eval(ts, INFINITY, &y, NULL, &err), FS_ERR_INPUT);
	fs_tsti_options o;
	fs_tsti_options_default(&o);
	o.scan_per_period = 0.5;
	assert_int_equal(fs_tsti_set_options(ts, &o, &err), FS_ERR_INPUT);

	double w[3] = { 10, 5, 20 }, v[3] = { 1, 1, 1 }, out;
	fs_tsti_cross r;
	assert_int_equal(fs_tsti_crossing(ts, w, v, 3, 1.5, &r, &out, &err),
			 FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "ascending"));
	assert_int_equal(fs_tsti_crossing(ts, w, v, 0, 1.5, &r, &out, &err),
			 FS_ERR_INPUT);
	fs_tsti_budget b = { .eps_f = 0.01, .eps_a = -0.01 };
	assert_int_equal(fs_tsti_budget_check(&b, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "eps_a"));
	b.eps_a = 0.01;
	b.mu = NAN;
	assert_int_equal(fs_tsti_budget_check(&b, &err), FS_ERR_INPUT);
	assert_non_null(strstr(err.msg, "mu"));
	assert_int_equal(fs_tsti_compute(th, -1, 0, w, 1, &y, NULL, &err),
			 FS_ERR_INPUT);
	fs_tsti_free(&ts);
	assert_null(ts);
	fs_tsti_free(&ts); /* twice is harmless */
	fs_thrust_free(&th);

	/* a curve of zero thrust has no rated thrust unless one is given */
	double t[2] = { 0, 1 }, f[2] = { 0, 0 };
	assert_int_equal(fs_thrust_create_table(t, f, 2, FS_INTERP_LINEAR, &th,
						NULL), FS_OK);
	double wn = 10;
	assert_int_equal(fs_tsti_compute(th, 0, 0, &wn, 1, &y, NULL, &err),
			 FS_ERR_INPUT);
	assert_int_equal(fs_tsti_compute(th, 0, 1, &wn, 1, &y, NULL, &err), FS_OK);
	assert_true(y == 0);
	fs_thrust_free(&th);
}

/* fs_thrust_knots: the accessor tsti.c needs for Steffen pieces. */
static void test_thrust_knots_accessor(void **state)
{
	(void)state;
	double t[3] = { 0, 1, 2 }, f[3] = { 0, 5, 0 };
	fs_thrust *th = NULL;
	assert_int_equal(fs_thrust_create_table(t, f, 3, FS_INTERP_STEFFEN, &th,
						NULL), FS_OK);
	const double *kt, *kf;
	fs_interp ip;
	assert_int_equal(fs_thrust_knots(th, &kt, &kf, &ip), 3);
	assert_int_equal(ip, FS_INTERP_STEFFEN);
	assert_true(kt[1] == 1 && kf[1] == 5);
	fs_thrust_free(&th);
	th = make_trapezoid(10, 0.1, 0.1, 1);
	assert_int_equal(fs_thrust_knots(th, &kt, &kf, NULL), 0);
	assert_null(kt);
	fs_thrust_free(&th);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_step_is_two_eq_10_6),
		cmocka_unit_test(test_damped_step_overshoot),
		cmocka_unit_test(test_ramp_eq_10_7),
		cmocka_unit_test(test_pulse_shock_spectrum),
		cmocka_unit_test(test_versed_sine_eq_10_8),
		cmocka_unit_test(test_damped_trapezoid_vs_rk8pd),
		cmocka_unit_test(test_damped_steffen_vs_rk8pd),
		cmocka_unit_test(test_damped_eng_vs_rk8pd),
		cmocka_unit_test(test_ch7_presets_band_eq_10_13),
		cmocka_unit_test(test_budget_eq_8_5),
		cmocka_unit_test(test_bad_input),
		cmocka_unit_test(test_thrust_knots_accessor),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
