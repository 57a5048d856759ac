/*
 * bench_run.c - wall time and peak memory of one Figure 7-15 firing (3 s at
 * 10 kHz output), the speed figure of docs/hacking.md.  A benchmark, not a test:
 *   build/bench/bench-run [PRESET] [REPEATS]
 */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "model/preset.h"
#include "sim/run.h"

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
	const char *path = argc > 1 ? argv[1] : "presets/kroeger-ch7.yaml";
	int reps = argc > 2 ? atoi(argv[2]) : 20;
	if (reps < 1 || reps > 10000)
		reps = 20;
	static fs_config cfg;
	fs_error err;
	if (fs_preset_load(path, &cfg, &err)) {
		fprintf(stderr, "bench-run: %s\n", err.msg);
		return 2;
	}
	double *ms = malloc(sizeof(double) * (size_t)reps);
	fs_summary s = {0};
	for (int i = 0; i < reps; i++) {
		double t0 = now_ms();
		fs_run *r;
		if (fs_run_create(&cfg, cfg.run.mode, &r, &err) ||
		    fs_run_all(r, NULL, &err)) {
			fprintf(stderr, "bench-run: %s\n", err.msg);
			return 3;
		}
		fs_run_summary(r, &s);
		fs_run_free(&r);
		ms[i] = now_ms() - t0;
	}
	qsort(ms, (size_t)reps, sizeof *ms, cmp);
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	printf("%s: %zu samples, %ld steps, %ld rhs evals, %ld error-test failures, %ld LU setups, x0_pp %.5f\n", path,
	       s.samples, s.stats.steps, s.stats.rhs_evals, s.stats.err_test_fails, s.stats.lin_setups, s.x0_pp);
	printf("wall per run (create + integrate + summary), %d runs: min %.2f ms, "
	       "median %.2f ms, max %.2f ms\n", reps, ms[0], ms[reps / 2], ms[reps - 1]);
	printf("peak resident memory: %.1f MiB\n", ru.ru_maxrss / 1024.0);
	free(ms);
	return 0;
}
