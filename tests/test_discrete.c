/*
 * test_discrete.c - the exact discrete steppers (discrete.h) and the shared
 * matrix exponential (expm.h): closed forms, CVODE at tight tolerances,
 * the burning-mass bound, and the computer side of live mode.
 */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "discrete.h"
#include "expm.h"
#include "preset.h"
#include "run.h"
#include "test-config.h"
#include "test-util.h"

/* ---- a counting allocator: every malloc family call of the process goes
   through these while the test runs (glibc's __libc_* are the real ones) */
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
static volatile long alloc_calls;
static volatile int counting;
#ifndef __SANITIZE_ADDRESS__
void *malloc(size_t n)
{
	if (counting)
		alloc_calls++;
	return __libc_malloc(n);
}
void *calloc(size_t a, size_t b)
{
	if (counting)
		alloc_calls++;
	return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n)
{
	if (counting)
		alloc_calls++;
	return __libc_realloc(p, n);
}
void free(void *p)
{
	if (counting && p)
		alloc_calls++;
	__libc_free(p);
}
#define FS_TEST_COUNTING 1
#else
#define FS_TEST_COUNTING 0
#endif

static void load(const char *name, fs_config *c)
{
	fs_error err;
	if (fs_preset_load(fs_test_path(FS_PRESETS_DIR, name), c, &err))
		fail_msg("%s", err.msg);
}

static void set(fs_config *c, const char *a)
{
	fs_error err;
	if (fs_preset_set(c, a, &err) || fs_preset_finish(c, &err))
		fail_msg("%s", err.msg);
}

static fs_run *simulate(const fs_config *c)
{
	fs_run *r;
	fs_error err;
	if (fs_run_create(c, c->run.mode, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	return r;
}

static int chan_index(const fs_run *r, const char *name)
{
	int j = fs_system_channel_index(fs_run_system(r), name);
	if (j < 0)
		fail_msg("no channel %s", name);
	return j;
}

static double chan(const fs_run *r, size_t i, int j)
{
	const fs_trace *tr = fs_run_trace(r);
	return tr->data[i * (size_t)tr->n_ch + (size_t)j];
}

/* ---- expm ------------------------------------------------------------ */

/* A damped oscillator x'' + 2 z w x' + w^2 x = w^2 u: Phi and the ZOH/FOH
 * columns against their closed forms (e.g. Franklin, Powell & Workman,
 * Digital Control, §4.3: Gam = A^-1 (Phi - I) B). */
static void test_expm_oscillator(void **state)
{
	(void)state;
	double w = 300.0, z = 0.05, h = 1e-3;
	double A[4] = {0, 1, -w * w, -2 * z * w}, B[2] = {0, w * w};
	double phi[4], gam[4];
	assert_int_equal(fs_expm_hold(2, 1, A, B, h, 1, phi, gam), FS_OK);
	double wd = w * sqrt(1 - z * z), ex = exp(-z * w * h);
	double c = cos(wd * h), s = sin(wd * h);
	double p00 = ex * (c + z * w / wd * s), p01 = ex * s / wd;
	double p10 = -w * w * ex * s / wd, p11 = ex * (c - z * w / wd * s);
	assert_rel(phi[0], p00, 1e-13);
	assert_rel(phi[1], p01, 1e-13);
	assert_rel(phi[2], p10, 1e-12);
	assert_rel(phi[3], p11, 1e-13);
	/* ZOH: A Gam0 = (Phi - I) B  ->  Gam0 = [1 - p00, -p10]  (B = [0, w^2]) */
	assert_rel(gam[0], 1 - p00, 1e-11);
	assert_rel(gam[1], -p10, 1e-11);
	/* FOH ramp u = s/h, by parts: A Gam1 = (Gam0 - B h) / h, with
	   A^-1 = [[-2 z w, -1], [w^2, 0]] / w^2 */
	double r0 = gam[0] - B[0] * h, r1 = gam[1] - B[1] * h;
	double g0 = (-2 * z * w * r0 - r1) / (w * w), g1 = r0;
	assert_rel(gam[2], g0 / h, 1e-9);
	assert_rel(gam[3], g1 / h, 1e-9);
}

/* ---- the computer side ----------------------------------------------- */

/* A step allocates nothing: a counting allocator sees no call over 30,000
 * steps, and the object's footprint does not change. */
static void test_computer_no_alloc(void **state)
{
	(void)state;
	fs_config cfg;
	load("kroeger-ch7.yaml", &cfg);
	fs_computer *c;
	fs_error err;
	assert_int_equal(fs_computer_create(&cfg, 1e-4, &c, &err), FS_OK);
	size_t bytes = fs_computer_footprint(c);
	fs_computer_out o;
	alloc_calls = 0;
	counting = 1;
	for (int k = 0; k < 30000; k++)
		fs_computer_step(c, 2800.0 * (k > 10), 10.0 * sin(k * 1e-3), &o);
	counting = 0;
	if (FS_TEST_COUNTING)
		assert_int_equal(alloc_calls, 0);
	assert_int_equal(fs_computer_footprint(c), bytes);
	assert_int_equal(fs_computer_samples(c), 30000);
	assert_true(isfinite(o.x0_cmd));
	/* a non-finite input is refused and changes nothing */
	const double x0 = fs_computer_state(c)[0];
	assert_int_equal(fs_computer_step(c, NAN, 0, &o), FS_ERR_INPUT);
	assert_int_equal(fs_computer_samples(c), 30000);
	assert_true(fs_computer_state(c)[0] == x0);
	fs_computer_reset(c);
	assert_int_equal(fs_computer_samples(c), 0);
	fs_computer_free(&c);
	assert_null(c);
}

/* Fed the F and xdd_m of a CVODE stand run, the computer's x0 follows the
 * run's, the error falling as h (the zero-order hold's half-sample lag):
 * halving h halves it. */
static double computer_vs_cvode(const fs_config *base, double rate)
{
	fs_config cfg = *base;
	cfg.run.output_rate_hz = rate;
	cfg.run.duration_s = 0.3;
	cfg.run.rtol = 1e-10;
	cfg.run.atol = 1e-13;
	fs_run *r = simulate(&cfg);
	fs_computer *c;
	fs_error err;
	if (fs_computer_create(&cfg, 1.0 / rate, &c, &err))
		fail_msg("%s", err.msg);
	int cF = chan_index(r, "F"), ca = chan_index(r, "xdd_m");
	int cx = chan_index(r, "x0"), cm = chan_index(r, "T_ind");
	double worst = 0, tworst = 0;
	const fs_trace *tr = fs_run_trace(r);
	for (size_t i = 0; i < tr->n_samples; i++) {
		fs_computer_out o;
		fs_computer_step(c, chan(r, i, cF), chan(r, i, ca), &o);
		worst = fmax(worst, fabs(o.x0 - chan(r, i, cx)));
		tworst = fmax(tworst, fabs(o.T_ind - chan(r, i, cm)));
	}
	/* T_ind = F + M_est xdd_m: the estimate of eq. 7.14 is the true mass
	   up to the trapezoid rule on the thrust's corners */
	assert_true(tworst < 1e-3 * 2800);
	fs_computer_free(&c);
	fs_run_free(&r);
	return worst;
}

static void test_computer_converges(void **state)
{
	(void)state;
	fs_config cfg;
	load("kroeger-ch7.yaml", &cfg);
	double e1 = computer_vs_cvode(&cfg, 10000), e2 = computer_vs_cvode(&cfg, 20000);
	print_message("computer vs CVODE: x0 error %.3g in at 10 kHz, %.3g at 20 kHz\n",
		      e1, e2);
	assert_true(e1 < 1e-3);
	assert_true(e2 < 0.6 * e1 && e2 > 0.4 * e1);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_expm_oscillator),
		cmocka_unit_test(test_computer_no_alloc),
		cmocka_unit_test(test_computer_converges),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
