/*
 * bench_fidelity.c - the speed figure of docs/fidelity.md: `flightstand fidelity`
 * on Figure 7-15 (both 3 s runs at 10 kHz output and the comparison) as a
 * whole process, and fs_fidelity_compute alone in this process.  A
 * benchmark, not a test:
 *   build/bench/bench-fidelity [FLIGHTSTAND [PRESET [REPEATS]]]
 */
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <time.h>

#include "engines/fidelity.h"
#include "model/preset.h"

extern char **environ;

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

/* Wall time of one `FS fidelity PRESET --json /dev/null`, or -1. */
static double one_process(const char *fs, const char *preset)
{
	char *argv[] = {(char *)fs, "fidelity", (char *)preset, "--json", "/dev/null", NULL};
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", 1 /* O_WRONLY */, 0);
	double t0 = now_ms();
	pid_t pid;
	int st = 0;
	if (posix_spawn(&pid, fs, &fa, NULL, argv, environ) != 0 ||
	    waitpid(pid, &st, 0) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
		return -1;
	posix_spawn_file_actions_destroy(&fa);
	return now_ms() - t0;
}

static void report(const char *what, double *ms, int n)
{
	qsort(ms, (size_t)n, sizeof *ms, cmp);
	printf("%s, %d runs: min %.1f ms, median %.1f ms, max %.1f ms\n", what, n,
	       ms[0], ms[n / 2], ms[n - 1]);
}

int main(int argc, char **argv)
{
	const char *fs = argc > 1 ? argv[1] : "build/ui/cli/flightstand";
	const char *path = argc > 2 ? argv[2] : "presets/kroeger-ch7.yaml";
	int reps = argc > 3 ? atoi(argv[3]) : 20;
	if (reps < 1 || reps > 10000)
		reps = 20;
	static fs_config cfg;
	static fs_fidelity f;
	fs_error err;
	if (fs_preset_load(path, &cfg, &err)) {
		fprintf(stderr, "bench-fidelity: %s\n", err.msg);
		return 2;
	}
	double *ms = malloc(sizeof(double) * (size_t)reps);
	if (!ms)
		return 3;
	for (int i = 0; i < reps; i++) {
		double t0 = now_ms();
		if (fs_fidelity_compute(&cfg, NULL, &f, &err)) {
			fprintf(stderr, "bench-fidelity: %s\n", err.msg);
			return 3;
		}
		ms[i] = now_ms() - t0;
	}
	printf("%s: F_interface stand/flight peak %.5f, predicted %.5f\n", path,
	       f.ch[0].ratio_peak, f.predicted_ratio);
	report("fs_fidelity_compute (two runs on two threads + comparison)", ms, reps);
	for (int i = 0; i < reps; i++)
		if ((ms[i] = one_process(fs, path)) < 0) {
			fprintf(stderr, "bench-fidelity: %s fidelity %s failed\n", fs, path);
			return 3;
		}
	report("whole process `flightstand fidelity PRESET --json /dev/null`", ms, reps);
	free(ms);
	return 0;
}
