/*
 * bench_analysis.c - the speed figures of the analyses (docs/physics.md): modes of
 * the Chapter VII stand, a Routh array of order 30, margins of a 20th-order
 * sampled loop with a delay over 2,000 frequencies (docs/physics.md); TSTI and the
 * Fourier fit (docs/physics.md).  A benchmark, not a test:
 * build/bench/bench-analysis [PRESETS_DIR]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "analysis/fourier.h"
#include "analysis/loop.h"
#include "analysis/margins.h"
#include "analysis/modes.h"
#include "model/preset.h"
#include "analysis/routh.h"
#include "analysis/tsti.h"

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* Median of reps timings of f(arg). */
static double time_median(void (*f)(void *), void *arg, int reps)
{
	double t[101];
	if (reps > 101)
		reps = 101;
	for (int i = 0; i < reps; i++) {
		double t0 = now_ms();
		f(arg);
		t[i] = now_ms() - t0;
	}
	for (int i = 1; i < reps; i++) /* insertion sort */
		for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
			double x = t[j];
			t[j] = t[j - 1];
			t[j - 1] = x;
		}
	return t[reps / 2];
}

static void run_modes(void *arg)
{
	fs_mode_list l;
	fs_error err;
	if (!fs_modes_compute(arg, FS_MODE_STAND, 0, 1e-6, &l, &err))
		fs_modes_clear(&l);
}

static double routh_coef[31];

static void run_routh(void *arg)
{
	(void)arg;
	fs_routh *r;
	fs_error err;
	if (!fs_routh_create(routh_coef, 30, &r, &err))
		fs_routh_free(&r);
}

static void run_margins(void *arg)
{
	fs_margins m;
	fs_error err;
	if (!fs_margins_compute(arg, NULL, &m, &err))
		fs_margins_clear(&m);
}

/* prod over 15 roots spread over decades, poles (s + r) */
static void order30_poly(void)
{
	double p[31] = {1};
	int d = 0;
	for (int i = 0; i < 15; i++) {
		double r = pow(10, -2 + 5.0 * i / 14), w = 1.5 * r; /* s^2 + r s + w^2 */
		double q[3] = {w * w, r, 1};
		for (int k = d + 2; k >= 0; k--) {
			double acc = 0;
			for (int j = 0; j <= 2; j++)
				if (k - j >= 0 && k - j <= d)
					acc += q[j] * p[k - j];
			p[k] = acc;
		}
		d += 2;
	}
	for (int k = 0; k <= 30; k++)
		routh_coef[k] = p[30 - k];
}

static fs_loop *order20_sampled(void)
{
	double poles[40], zeros[4] = {-3, 0, -30, 0};
	for (int i = 0; i < 10; i++) {
		double wn = 0.5 * pow(100, i / 9.0), z = 0.05 + 0.05 * i;
		poles[4 * i] = poles[4 * i + 2] = -z * wn;
		poles[4 * i + 1] = wn * sqrt(1 - z * z);
		poles[4 * i + 3] = -poles[4 * i + 1];
	}
	fs_loop *l;
	fs_error err;
	if (fs_loop_create_zpk(zeros, 2, poles, 20, 1.0, &l, &err) ||
	    fs_loop_set_sampling(l, 0.02, true, &err) ||
	    fs_loop_set_delay(l, 0.05, &err))
		return NULL;
	return l;
}

typedef struct {
	fs_thrust *th;
	double wn[500], out[500];
} tsti_job;

static void run_tsti(void *arg)
{
	tsti_job *j = arg;
	fs_error err;
	fs_tsti_compute(j->th, 0.05, 0, j->wn, 500, j->out, NULL, &err);
}

static double fx[100], fy[100];

static void run_fit(void *arg)
{
	(void)arg;
	fs_fourier *f;
	fs_error err;
	if (!fs_fourier_create(fx, fy, 100, 52, 0, &f, &err))
		fs_fourier_free(&f);
}

/* TSTI of a 1,000-segment table at 500 frequencies; a 52-term fit of 100
 * unequally spaced points (docs/physics.md). */
static void bench_thrust_tools(void)
{
	static double t[1001], T[1001];
	for (int i = 0; i <= 1000; i++) {
		t[i] = 0.002 * i;
		T[i] = i == 1000 ? 0 : 1000 * (1 - exp(-t[i] / 0.05)) * (1 + 0.1 * sin(40 * t[i]));
	}
	tsti_job j;
	fs_error err;
	if (fs_thrust_create_table(t, T, 1001, FS_INTERP_LINEAR, &j.th, &err))
		return;
	for (int i = 0; i < 500; i++)
		j.wn[i] = 2 * M_PI * pow(10, 3.0 * i / 499); /* 1 Hz .. 1 kHz */
	printf("TSTI, 1000-segment table, 500 frequencies:      %.3f ms (target 50 ms)\n",
	       time_median(run_tsti, &j, 11));
	fs_thrust_free(&j.th);
	for (int k = 0; k < 100; k++) {
		fx[k] = k + 0.3 * sin(1.7 * k);
		fy[k] = sin(0.2 * k) + 0.1 * k;
	}
	printf("Fourier fit, 52 terms of 100 points:            %.3f ms (target 1 ms)\n",
	       time_median(run_fit, NULL, 51));
}

int main(int argc, char **argv)
{
	const char *dir = argc > 1 ? argv[1] : "presets";
	char path[1024];
	snprintf(path, sizeof path, "%s/kroeger-ch7.yaml", dir);
	static fs_config cfg;
	fs_error err;
	if (fs_preset_load(path, &cfg, &err)) {
		fprintf(stderr, "bench-analysis: %s\n", err.msg);
		return 2;
	}
	printf("modes of the Chapter VII stand (15 states):      %.3f ms (target 1 ms)\n",
	       time_median(run_modes, &cfg, 51));
	order30_poly();
	printf("Routh array of order 30, roots over 5 decades:  %.3f ms (target 1 ms)\n",
	       time_median(run_routh, NULL, 51));
	fs_loop *l = order20_sampled();
	if (!l)
		return 3;
	printf("margins, 20th-order sampled loop with delay,\n"
	       "  2000 frequencies:                             %.3f ms (target 5 ms)\n",
	       time_median(run_margins, l, 21));
	fs_loop_free(&l);
	bench_thrust_tools();
	return 0;
}
