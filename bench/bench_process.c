/*
 * bench_process.c - what a pipeline pays for one `flightstand` process:
 * the whole-process figures of docs/cli.md ("A process floor a pipeline
 * does not notice") with the machine's own floor beside them, and the
 * in-process split of a Figure 7-15 `run` that says where the time goes.
 * A benchmark, not a test:
 *   build/bench/bench-process FLIGHTSTAND [REPEATS]
 * run from the source root (it reads presets/).  Each figure is the median
 * of REPEATS (default 10) runs after one warm-up run; CPU is user + system
 * time of the child; faults are its minor page faults.
 */
#define _DEFAULT_SOURCE /* wait4 */
#include <fcntl.h>
#include <glob.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "model/preset.h"
#include "sim/run.h"

extern char **environ;

static double now_ms(int clock)
{
	struct timespec ts;
	clock_gettime(clock, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp);
	return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* argv as a child (posix_spawn), output to /dev/null: wall ms; CPU ms and
 * minor faults through the pointers.  An exit above 1 is a broken bench. */
static double child(char *const *argv, double *cpu, double *faults)
{
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
	fflush(stdout);
	double t0 = now_ms(CLOCK_MONOTONIC);
	pid_t pid;
	int st = 0;
	struct rusage ru;
	if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) ||
	    wait4(pid, &st, 0, &ru) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) > 1) {
		fprintf(stderr, "bench-process: %s %s failed\n", argv[0],
			argv[1] ? argv[1] : "");
		exit(3);
	}
	double ms = now_ms(CLOCK_MONOTONIC) - t0;
	posix_spawn_file_actions_destroy(&fa);
	*cpu = (double)(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
	       (double)(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
	*faults = (double)ru.ru_minflt;
	return ms;
}

static void whole(const char *label, char *const *argv, int reps)
{
	double *w = malloc(sizeof(double) * (size_t)reps * 3), *c = w + reps,
	       *f = c + reps, cpu, flt;
	child(argv, &cpu, &flt); /* warm the page cache */
	for (int i = 0; i < reps; i++)
		w[i] = child(argv, &c[i], &f[i]);
	double wmin = w[0];
	for (int i = 1; i < reps; i++)
		wmin = w[i] < wmin ? w[i] : wmin;
	printf("  %-34s wall median %6.2f ms (min %6.2f)  CPU %6.2f ms  faults %5.0f\n",
	       label, median(w, reps), wmin, median(c, reps), median(f, reps));
	free(w);
}

/* Where a `run` of PATH spends its time inside one process: CPU ms of the
 * preset's load (YAML, model file, thrust curve, checks), the run's
 * creation (matrices at the mass nodes), the firing and the summary,
 * keeping the summary only, as `run` does (this process has the default
 * heap: main.c's huge pages are the binary's). */
static void split(const char *path, int reps)
{
	static fs_config cfg;
	double *v = malloc(sizeof(double) * (size_t)reps * 4);
	double *load = v, *create = v + reps, *fire = v + 2 * reps, *sum = v + 3 * reps;
	for (int i = 0; i < reps; i++) {
		fs_error err;
		fs_run *r = NULL;
		fs_summary s;
		double t0 = now_ms(CLOCK_THREAD_CPUTIME_ID);
		if (fs_preset_load(path, &cfg, &err)) {
			fprintf(stderr, "bench-process: %s\n", err.msg);
			exit(2);
		}
		double t1 = now_ms(CLOCK_THREAD_CPUTIME_ID);
		if (fs_run_create_keep(&cfg, cfg.run.mode, FS_RUN_KEEP_SUMMARY, &r, &err)) {
			fprintf(stderr, "bench-process: %s\n", err.msg);
			exit(2);
		}
		double t2 = now_ms(CLOCK_THREAD_CPUTIME_ID);
		if (fs_run_all(r, NULL, &err)) {
			fprintf(stderr, "bench-process: %s\n", err.msg);
			exit(3);
		}
		double t3 = now_ms(CLOCK_THREAD_CPUTIME_ID);
		fs_run_summary(r, &s);
		fs_run_free(&r);
		double t4 = now_ms(CLOCK_THREAD_CPUTIME_ID);
		load[i] = t1 - t0, create[i] = t2 - t1, fire[i] = t3 - t2, sum[i] = t4 - t3;
	}
	printf("  in process, the first (as in a `run` process): load %.3f ms, "
	       "create %.3f ms, firing %.3f ms, summary and free %.3f ms\n",
	       load[0], create[0], fire[0], sum[0]);
	printf("  in process, CPU median of %d: load %.3f ms, create %.3f ms, "
	       "firing %.3f ms, summary and free %.3f ms\n", reps, median(load, reps),
	       median(create, reps), median(fire, reps), median(sum, reps));
	free(v);
}

int main(int argc, char **argv)
{
	if (argc < 2) {
		fprintf(stderr, "usage: bench-process FLIGHTSTAND [REPEATS]\n");
		return 2;
	}
	char *fs = argv[1];
	int reps = argc > 2 ? atoi(argv[2]) : 10;
	if (reps < 1)
		reps = 1;
	char load[64] = "?";
	FILE *la = fopen("/proc/loadavg", "r");
	if (la) {
		if (!fgets(load, sizeof load, la))
			strcpy(load, "?\n");
		fclose(la);
		load[strcspn(load, "\n")] = 0;
	}
	printf("bench-process: %s, median of %d (load average %s)\n", fs, reps, load);
	glob_t g;
	if (glob("presets/*.yaml", 0, NULL, &g) || g.gl_pathc == 0) {
		fprintf(stderr, "bench-process: run from the source root (no presets/*.yaml)\n");
		return 2;
	}
	char *floor_true[] = {"/bin/true", NULL};
	char *ver[] = {fs, "--version", NULL};
	char *run[] = {fs, "run", "presets/kroeger-ch7.yaml", NULL};
	char **chk = calloc(g.gl_pathc + 3, sizeof *chk);
	chk[0] = fs;
	chk[1] = "check";
	for (size_t i = 0; i < g.gl_pathc; i++)
		chk[2 + i] = g.gl_pathv[i];
	char label[64];
	snprintf(label, sizeof label, "check presets/*.yaml (%zu)", g.gl_pathc);
	whole("/bin/true (the machine's floor)", floor_true, reps);
	whole("flightstand --version", ver, reps);
	whole("run presets/kroeger-ch7.yaml", run, reps);
	whole(label, chk, reps);
	split("presets/kroeger-ch7.yaml", reps);
	free(chk);
	globfree(&g);
	return 0;
}
