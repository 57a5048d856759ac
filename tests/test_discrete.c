/*
 * test_discrete.c - the exact discrete steppers (discrete.h) and the shared
 * matrix exponential (expm.h): closed forms, CVODE at tight tolerances,
 * the burning-mass bound, and the computer side of live mode.
 */
#define _GNU_SOURCE /* mkstemps, RTLD_NEXT */
#include <dlfcn.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "sim/discrete.h"
#include "sim/expm.h"
#include "model/preset.h"
#include "sim/run.h"
#include "engines/sweep.h"
#include "test-config.h"
#include "test-util.h"

/* ---- a counting allocator: every malloc family call of the process goes
   through these while the test runs (glibc's __libc_* are the real ones) */
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
static volatile long alloc_calls, fopen_calls;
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
/* and every fopen: a run, a sweep point or the computer side must not
   open a file (item 5) */
FILE *fopen(const char *path, const char *mode)
{
	static FILE *(*real)(const char *, const char *);
	if (!real)
		real = (FILE * (*)(const char *, const char *))dlsym(RTLD_NEXT, "fopen");
	if (counting)
		fopen_calls++;
	return real(path, mode);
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
	cfg.live.computer = FS_LIVE_COMPUTER_HELD; /* the hold's lag */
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

/* ---- the whole system against CVODE ---------------------------------- */

typedef struct {
	const char *name;
	double rel;      /* relative agreement                              */
	double floor;    /* absolute floor, as a fraction of a scale below  */
	char scale;      /* 'x': x0_pp, 'T': peak thrust, 0: none           */
} metric_tol;

/* The four at 1e-4 relative; the rest of the metric table with
 * floors where the reference value is a near-zero difference (T_ind error
 * of a balanced f = 1 is rounding; the final x0 is ~1e-3 of x0_pp). */
static const metric_tol metrics[] = {
	{"x0_pp", 1e-4, 0, 0},
	{"x0_max_abs", 1e-4, 0, 0},
	{"F_max", 1e-4, 0, 0},
	{"T_ind_err_max", 1e-4, 1e-9, 'T'},
	{"T_ind_err_rel", 1e-4, 1e-9, 0},
	{"xm_pp", 1e-4, 0, 0},
	{"drift_amplitude", 1e-4, 1e-5, 'x'},
	{"x0_final", 1e-4, 1e-5, 'x'},
	{"x0_final_abs", 1e-4, 1e-5, 'x'},
	{"duration", 1e-12, 0, 0},
	{"samples", 0, 0, 0},
};

static void summarise(fs_config *c, fs_integrator integ, fs_summary *s, fs_run **keep)
{
	c->run.integrator = integ;
	if (integ == FS_INTEGRATOR_CVODE) {
		c->run.rtol = 1e-9;
		c->run.atol = 1e-12;
		c->run.max_steps = 1000000;
	}
	fs_run *r = simulate(c);
	fs_run_summary(r, s);
	if (keep)
		*keep = r;
	else
		fs_run_free(&r);
}

/* Discrete at 10 kHz and CVODE at rtol 1e-9 agree on every metric. */
static void compare_integrators(fs_config *c, const char *what)
{
	fs_summary sd, sc;
	summarise(c, FS_INTEGRATOR_DISCRETE, &sd, NULL);
	summarise(c, FS_INTEGRATOR_CVODE, &sc, NULL);
	double peak = 2800;
	for (size_t i = 0; i < sizeof metrics / sizeof metrics[0]; i++) {
		const metric_tol *m = &metrics[i];
		double a, b;
		assert_true(fs_summary_metric(&sd, m->name, &a));
		assert_true(fs_summary_metric(&sc, m->name, &b));
		double scale = m->scale == 'T' ? peak : m->scale == 'x' ? sc.x0_pp : 1;
		double tol = m->rel * fabs(b) + m->floor * scale;
		if (!(fabs(a - b) <= tol))
			fail_msg("%s (%s): %s discrete %.10g, CVODE %.10g (|diff| %.3g > %.3g)",
				 what, fs_mode_name(c->run.mode), m->name, a, b,
				 fabs(a - b), tol);
	}
	print_message("%-28s %-6s x0_pp %.6f in  rel diff %.1e  F_max rel %.1e  "
		      "(%d mass nodes, %d off grid)\n", what, fs_mode_name(c->run.mode),
		      sd.x0_pp, fabs(sd.x0_pp - sc.x0_pp) / sc.x0_pp,
		      fabs(sd.F_max - sc.F_max) / sc.F_max, sd.mass_nodes, sd.off_grid);
}

static void compare_preset_modes(const char *preset)
{
	static const fs_mode modes[] = {FS_MODE_STAND, FS_MODE_FLIGHT, FS_MODE_ANALOG};
	for (int i = 0; i < 3; i++) {
		fs_config c;
		load(preset, &c);
		c.run.output_rate_hz = 10000;
		c.run.mode = modes[i];
		compare_integrators(&c, preset);
	}
}

/* Chapter VII ramps tau = 0.001, 0.01, 0.1 s (Figures 7-15 to 7-17: e =
 * 0.998, f = 1, stabilizer on M2), in stand, flight and analog mode. */
static void test_ramps_match_cvode(void **state)
{
	(void)state;
	compare_preset_modes("kroeger-ch7.yaml");
	compare_preset_modes("kroeger-ch7-ramp010.yaml");
	compare_preset_modes("kroeger-ch7-ramp100.yaml");
}

/* The step and pulse presets (Figures 7-12 to 7-14), and f = 0.95 (the
 * 5 % T_ind error of Chapter VII), in every mode. */
static void test_step_pulse_match_cvode(void **state)
{
	(void)state;
	compare_preset_modes("kroeger-ch7-step.yaml");
	compare_preset_modes("kroeger-ch7-pulse-m1.yaml");
	compare_preset_modes("kroeger-ch7-pulse-m2.yaml");
	compare_preset_modes("kroeger-ch7-f095.yaml");
}

/* Breakpoints off the sample grid: the Figure 7-15 ramp started at
 * 1.23456 ms, so that all four corners fall inside samples, at 10 kHz and
 * at 1 kHz (where the 1 ms rise is shorter than one sample). */
static void test_off_grid_breakpoints(void **state)
{
	(void)state;
	static const double rates[] = {10000, 1000};
	for (int i = 0; i < 2; i++) {
		fs_config c;
		load("kroeger-ch7.yaml", &c);
		set(&c, "thrust.start=0.00123456");
		c.run.output_rate_hz = rates[i];
		fs_summary sd;
		summarise(&c, FS_INTEGRATOR_DISCRETE, &sd, NULL);
		assert_int_equal(sd.off_grid, 4);
		compare_integrators(&c, rates[i] > 5000 ? "ramp at 1.23456 ms, 10 kHz"
						       : "ramp at 1.23456 ms, 1 kHz");
	}
}

/* A thrust table whose knots fall between samples, linear and Steffen
 * (cubic between knots: the stepper's third-degree hold is exact). */
static void test_tables_match_cvode(void **state)
{
	(void)state;
	char path[] = "/tmp/fs-test-discrete-XXXXXX.csv";
	int fd = mkstemps(path, 4);
	assert_true(fd >= 0);
	FILE *fp = fdopen(fd, "w");
	fprintf(fp, "time,thrust\n0,0\n0.00237,1900\n0.0151,2800\n0.31337,2650\n"
		"0.6071,2900\n0.90123,2500\n0.95555,600\n0.99991,0\n");
	fclose(fp);
	static const char *interps[] = {"linear", "steffen"};
	for (int i = 0; i < 2; i++) {
		fs_config c;
		load("kroeger-ch7.yaml", &c);
		char a[600], b[64];
		snprintf(a, sizeof a, "thrust.file=%s", path);
		snprintf(b, sizeof b, "thrust.interp=%s", interps[i]);
		fs_error err;
		if (fs_preset_set(&c, "thrust.shape=table", &err) ||
		    fs_preset_set(&c, a, &err) || fs_preset_set(&c, b, &err) ||
		    fs_preset_finish(&c, &err))
			fail_msg("%s", err.msg);
		c.run.duration_s = 1.5;
		compare_integrators(&c, interps[i]);
	}
	remove(path);
}

/* A run stopped after an odd number of steps (a cancelled sweep point)
 * frees cleanly: the stepper's state buffers swap every step. */
static void test_partial_run_frees(void **state)
{
	(void)state;
	fs_config c;
	load("kroeger-ch7.yaml", &c);
	fs_run *r;
	fs_error err;
	assert_int_equal(fs_run_create(&c, c.run.mode, &r, &err), FS_OK);
	for (int i = 0; i < 4; i++)
		assert_int_equal(fs_run_step(r, &err), FS_OK);
	assert_int_equal(fs_run_trace(r)->n_samples, 4);
	volatile int stop = 1;
	assert_int_equal(fs_run_all(r, &stop, &err), FS_ERR_CANCELLED);
	fs_run_free(&r);
	assert_null(r);
}

/* ---- tables read once (item 5) ---------------------------------------- */

static void write_table(const char *path, double peak)
{
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fprintf(fp, "time,thrust\n0,0\n0.002,%g\n0.5,%g\n0.9,%g\n0.95,0\n",
		0.7 * peak, peak, 0.9 * peak);
	fclose(fp);
}

static double x0_pp_of(const fs_config *c)
{
	fs_summary s;
	fs_run *r = simulate(c);
	fs_run_summary(r, &s);
	fs_run_free(&r);
	return s.x0_pp;
}

/* A preset's thrust table is read when the preset is loaded: runs, sweep
 * points and the computer side open no file (a counting fopen sees none),
 * and an edit of the file after loading changes no result until the
 * preset is loaded again. */
static void test_table_read_once(void **state)
{
	(void)state;
	char csv[] = "/tmp/fs-test-table-XXXXXX.csv", yaml[] = "/tmp/fs-test-preset-XXXXXX.yaml";
	int f1 = mkstemps(csv, 4), f2 = mkstemps(yaml, 5);
	assert_true(f1 >= 0 && f2 >= 0);
	close(f1);
	write_table(csv, 2800);
	FILE *fp = fdopen(f2, "w");
	fprintf(fp, "model: %s/kroeger-ch7.yaml\nthrust: {shape: table, file: %s}\n"
		"stabilizer: {kind: damper, attach: M2, omega: 20}\n"
		"reference: {e: 0.998, f: 1.0}\nrun: {duration: 1.2, output_rate: 5000}\n",
		FS_MODELS_DIR, csv);
	fclose(fp);
	fs_config c;
	fs_error err;
	if (fs_preset_load(yaml, &c, &err))
		fail_msg("%s", err.msg);
	fopen_calls = 0;
	counting = 1;
	double a = x0_pp_of(&c);
	fs_sweep_axis ax;
	fs_sweep *sw = NULL;
	const char *metric[] = {"x0_pp"};
	fs_status st = fs_sweep_axis_parse("reference.e=0.998,1.0,1.002", &ax, &err);
	if (!st)
		st = fs_sweep_create(&c, &ax, 1, metric, 1, &sw, &err);
	if (!st)
		st = fs_sweep_run(sw, 2, NULL, NULL, NULL, &err);
	fs_computer *cp = NULL;
	if (!st)
		st = fs_computer_create(&c, 1e-4, &cp, &err);
	counting = 0;
	if (st)
		fail_msg("%s", err.msg);
	if (FS_TEST_COUNTING)
		assert_int_equal(fopen_calls, 0);
	assert_rel(fs_sweep_metric(sw, 0, 0), a, 1e-12);
	/* the file changes under a loaded preset: nothing follows it */
	write_table(csv, 1400);
	assert_rel(x0_pp_of(&c), a, 1e-12);
	fs_config copy = c; /* a sweep point's copy shares the same points */
	assert_rel(x0_pp_of(&copy), a, 1e-12);
	/* loading again reads the new file: half the thrust, about half x0 */
	fs_config c2;
	if (fs_preset_load(yaml, &c2, &err))
		fail_msg("%s", err.msg);
	double b = x0_pp_of(&c2);
	print_message("table: x0_pp %.6f in as loaded, %.6f in after the edit and a "
		      "reload\n", a, b);
	assert_true(b < 0.6 * a && b > 0.4 * a);
	fs_computer_free(&cp);
	fs_sweep_free(&sw);
	fs_sweep_axis_clear(&ax);
	remove(csv);
	remove(yaml);
}

/* ---- the burning-mass bound (item 2) ---------------------------------- */

/* A motor that loses half its mass over the burn (I_sp chosen for it):
 * the per-step transition error of the mass update, checked when the
 * stepper is built, is within mass_tol / N_burn, and the trajectory error
 * it causes stays within the stated bound mass_tol max|x0| (K = 1),
 * against CVODE at rtol 1e-11 (whose own error is far below); also at a
 * tolerance 10 times tighter. */
static void test_half_mass_bound(void **state)
{
	(void)state;
	fs_config c;
	load("kroeger-ch7.yaml", &c);
	c.run.duration_s = 1.5;
	double m0 = c.model.motor.m0, g = c.model.motor.g;
	c.model.motor.kind = FS_DEPLETE_ISP;
	c.model.motor.isp_s = 2800.0 / (0.5 * m0 * g);
	fs_summary sd, sc;
	fs_run *rd, *rc;
	summarise(&c, FS_INTEGRATOR_DISCRETE, &sd, &rd);
	c.run.rtol = 1e-11;
	c.run.atol = 1e-14;
	c.run.max_steps = 1000000;
	c.run.integrator = FS_INTEGRATOR_CVODE;
	rc = simulate(&c);
	fs_run_summary(rc, &sc);
	double mend = fs_system_motor_mass(fs_run_system(rd), 1.2);
	assert_rel(mend, 0.5 * m0, 1e-9);
	assert_true(sd.mass_err <= sd.mass_step_tol);
	assert_rel(sd.mass_step_tol, c.run.mass_tol / 10000, 1e-3);
	int cx = chan_index(rd, "x0");
	const fs_trace *tr = fs_run_trace(rd);
	double worst = 0, big = 0;
	for (size_t i = 0; i < tr->n_samples; i++) {
		worst = fmax(worst, fabs(chan(rd, i, cx) - chan(rc, i, cx)));
		big = fmax(big, fabs(chan(rc, i, cx)));
	}
	double bound = c.run.mass_tol * big;
	print_message("half-mass burn: %d mass nodes, checked step error %.2g "
		      "(tol %.1e); x0 error %.3g in, bound %.3g in\n", sd.mass_nodes,
		      sd.mass_err, sd.mass_step_tol, worst, bound);
	assert_true(worst <= bound);
	assert_rel(sd.x0_pp, sc.x0_pp, 1e-5);
	/* 10 times tighter: more nodes or sub-steps, still within its bound */
	fs_run_free(&rd);
	c.run.integrator = FS_INTEGRATOR_DISCRETE;
	c.run.mass_tol *= 0.1;
	rd = simulate(&c);
	fs_run_summary(rd, &sd);
	double worst2 = 0;
	tr = fs_run_trace(rd);
	for (size_t i = 0; i < tr->n_samples; i++)
		worst2 = fmax(worst2, fabs(chan(rd, i, cx) - chan(rc, i, cx)));
	print_message("half-mass burn at mass_tol %.0e: %d nodes, %ld steps, x0 "
		      "error %.3g in\n", c.run.mass_tol, sd.mass_nodes, sd.stats.steps, worst2);
	assert_true(worst2 <= c.run.mass_tol * big + 1e-10);
	fs_run_free(&rd);
	fs_run_free(&rc);
}

/* ---- the computer side against the offline stand ---------------------- */

/* The offline stand with its computer sampled at 10 kHz (run.computer
 * sampled): fed that run's F and xdd_m, the computer-side stepper
 * reproduces its x0 to 1e-6 in (the x0 channel at t_{k+1} is the actuator
 * holding the command of sample k). */
static void test_computer_reproduces_sampled_stand(void **state)
{
	(void)state;
	fs_config c;
	load("kroeger-ch7.yaml", &c);
	set(&c, "run.computer=sampled");
	set(&c, "live.computer=held"); /* folded into the stepper's state */
	/* the first 0.5 s: at 10 kHz this loop is unstable (see below) and
	   x0 leaves the seed's range after about 1 s */
	c.run.duration_s = 0.5;
	fs_run *r = simulate(&c);
	fs_computer *cp;
	fs_error err;
	if (fs_computer_create(&c, 1.0 / c.run.output_rate_hz, &cp, &err))
		fail_msg("%s", err.msg);
	int cF = chan_index(r, "F"), ca = chan_index(r, "xdd_m");
	int cx = chan_index(r, "x0"), cT = chan_index(r, "T");
	const fs_trace *tr = fs_run_trace(r);
	double worst = 0, cmd = 0, mass = 0, x0pp_lo = 0, x0pp_hi = 0;
	for (size_t i = 0; i < tr->n_samples; i++) {
		fs_computer_out o;
		assert_int_equal(fs_computer_step(cp, chan(r, i, cF), chan(r, i, ca), &o), FS_OK);
		if (i + 1 < tr->n_samples)
			worst = fmax(worst, fabs(o.x0_cmd - chan(r, i + 1, cx)));
		cmd = fmax(cmd, fabs(o.x0_cmd - o.x0));
		double m_true = fs_system_motor_mass(fs_run_system(r), (double)i / c.run.output_rate_hz);
		mass = fmax(mass, fabs(o.mass_est - m_true) / m_true);
		x0pp_lo = fmin(x0pp_lo, o.x0);
		x0pp_hi = fmax(x0pp_hi, o.x0);
		(void)cT;
	}
	print_message("computer vs sampled stand: x0 %.3g in, M_est rel %.2g, "
		      "x0_pp %.6f in\n", worst, mass, x0pp_hi - x0pp_lo);
	assert_true(worst < 1e-6);
	assert_true(cmd == 0);
	assert_true(mass < 1e-5);
	fs_summary s;
	fs_run_summary(r, &s);
	assert_true(s.x0_pp > 0.01 && s.x0_pp < 0.1);
	fs_computer_free(&cp);
	fs_run_free(&r);
}

/* The sampled computer tends to the continuous analog as h -> 0, error
 * falling as h (x0_pp of Figure 7-15 over 0.5 s).  At 10 kHz the same
 * loop is unstable: the sample-and-hold of F adds half a sample of lag
 * to the one of the command hold, and the lightly damped vehicle modes
 * (zeta ~ 0.01) go negative; the margins analysis (analysis/
 * standloop.c), which samples only the command, does not see it. */
static void test_sampled_stand_converges(void **state)
{
	(void)state;
	fs_config c;
	load("kroeger-ch7.yaml", &c);
	c.run.duration_s = 0.5;
	fs_summary ref;
	summarise(&c, FS_INTEGRATOR_DISCRETE, &ref, NULL);
	static const double rates[] = {20000, 100000};
	double err[2];
	for (int i = 0; i < 2; i++) {
		fs_config s = c;
		s.run.computer = FS_COMPUTER_SAMPLED;
		s.live.computer = FS_LIVE_COMPUTER_HELD;
		s.run.output_rate_hz = rates[i];
		fs_summary sm;
		summarise(&s, FS_INTEGRATOR_DISCRETE, &sm, NULL);
		err[i] = fabs(sm.x0_pp - ref.x0_pp) / ref.x0_pp;
	}
	print_message("sampled computer: x0_pp off by %.1f %% at 20 kHz, %.1f %% at "
		      "100 kHz\n", 100 * err[0], 100 * err[1]);
	assert_true(err[1] < 0.1);
	assert_true(err[1] < 0.35 * err[0]);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_expm_oscillator),
		cmocka_unit_test(test_computer_no_alloc),
		cmocka_unit_test(test_computer_converges),
		cmocka_unit_test(test_ramps_match_cvode),
		cmocka_unit_test(test_step_pulse_match_cvode),
		cmocka_unit_test(test_off_grid_breakpoints),
		cmocka_unit_test(test_tables_match_cvode),
		cmocka_unit_test(test_partial_run_frees),
		cmocka_unit_test(test_table_read_once),
		cmocka_unit_test(test_half_mass_bound),
		cmocka_unit_test(test_computer_reproduces_sampled_stand),
		cmocka_unit_test(test_sampled_stand_converges),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
