/*
 * bench_discrete.c - the speed figures of docs/discrete.md: the exact discrete
 * stepper against CVODE on one Figure 7-15 firing (in process and as a
 * whole `flightstand run` process, with peak memory), one step of the
 * computer side, and the 21 x 21 Appendix B and 41-point e sweeps on both
 * integrators.  A benchmark, not a test:
 *   build/bench/bench-discrete FLIGHTSTAND [REPEATS]
 * run from the source root (it reads presets/).
 */
#define _DEFAULT_SOURCE /* wait4 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

extern char **environ;

#include "sim/discrete.h"
#include "model/preset.h"
#include "sim/run.h"

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* CPU time of this thread: on a shared, loaded machine it is the steadier
 * figure (wall time includes waiting for a core). */
static double cpu_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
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
	return v[n / 2];
}

/* One firing in process: create + integrate + summary, ms of wall time
 * (its CPU time into *cpu), keeping the trace or the summary only. */
static double firing(const fs_config *cfg, fs_run_keep keep, fs_summary *s,
		     double *cpu)
{
	fs_error err;
	fs_run *r;
	double c0 = cpu_ms();
	double t0 = now_ms();
	if (fs_run_create(cfg, cfg->run.mode, &r, &err) ||
	    fs_run_set_keep(r, keep, &err) || fs_run_all(r, NULL, &err)) {
		fprintf(stderr, "bench-discrete: %s\n", err.msg);
		exit(3);
	}
	fs_run_summary(r, s);
	fs_run_free(&r);
	*cpu = cpu_ms() - c0;
	return now_ms() - t0;
}

/* argv as a child process (posix_spawn: no copy of this process's page
 * tables is charged to it), stdout and stderr to /dev/null: wall ms, and
 * its peak resident memory in KiB through *rss, CPU ms through *cpu. */
static double child(char *const *argv, long *rss, double *cpu)
{
	fflush(stdout);
	posix_spawn_file_actions_t fa;
	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
	double t0 = now_ms();
	pid_t pid;
	int st = 0;
	struct rusage ru;
	if (posix_spawn(&pid, argv[0], &fa, NULL, argv, environ) ||
	    wait4(pid, &st, 0, &ru) < 0 || !WIFEXITED(st) || WEXITSTATUS(st) > 1) {
		fprintf(stderr, "bench-discrete: %s failed\n", argv[0]);
		exit(3);
	}
	double ms = now_ms() - t0;
	posix_spawn_file_actions_destroy(&fa);
	if (rss)
		*rss = ru.ru_maxrss;
	if (cpu)
		*cpu = (ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) * 1e3 +
		       (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) / 1e3;
	return ms;
}

static void in_process(const char *path, int reps)
{
	static fs_config cfg;
	fs_error err;
	if (fs_preset_load(path, &cfg, &err)) {
		fprintf(stderr, "bench-discrete: %s\n", err.msg);
		exit(2);
	}
	double *ms = malloc(sizeof(double) * (size_t)reps);
	double *cpu = malloc(sizeof(double) * (size_t)reps);
	double med[2][2], cmed[2][2];
	fs_summary s[2];
	static const char *const kept[2] = {"summary only (run, check, sweep)",
					    "whole trace (--csv, --plot)"};
	for (int keep = 0; keep < 2; keep++) {
		printf("in process, %s:\n", kept[keep]);
		for (int k = 0; k < 2; k++) {
			cfg.run.integrator = k ? FS_INTEGRATOR_CVODE : FS_INTEGRATOR_DISCRETE;
			for (int i = 0; i < reps; i++)
				ms[i] = firing(&cfg, keep ? FS_RUN_KEEP_TRACE : FS_RUN_KEEP_SUMMARY,
					       &s[k], &cpu[i]);
			double first = ms[0];
			med[keep][k] = median(ms, reps);
			cmed[keep][k] = median(cpu, reps);
			printf("  %-8s %s: wall median %.2f ms (min %.2f, first %.2f), CPU "
			       "median %.2f ms over %d runs, %ld steps, x0_pp %.7f in\n",
			       fs_integrator_name(cfg.run.integrator), path, med[keep][k],
			       ms[0], first, cmed[keep][k], reps, s[k].stats.steps,
			       s[k].x0_pp);
		}
		printf("  discrete: %d mass nodes, %ld matrix exponentials; CVODE/discrete "
		       "ratio %.1f (wall), %.1f (CPU)\n", s[0].mass_nodes, s[0].expms,
		       med[keep][1] / med[keep][0], cmed[keep][1] / cmed[keep][0]);
	}
	struct rusage ru;
	getrusage(RUSAGE_SELF, &ru);
	printf("  peak resident memory of this process: %.1f MiB\n", ru.ru_maxrss / 1024.0);
	free(ms);
	free(cpu);
}

static void whole_process(const char *fs, const char *path, int reps)
{
	double *ms = malloc(sizeof(double) * (size_t)reps);
	double *cpu = malloc(sizeof(double) * (size_t)reps);
	/* the floor: a process that starts, prints a line and exits */
	char *ver[] = {(char *)fs, "--version", NULL};
	long vrss = 0;
	for (int i = 0; i < reps; i++)
		ms[i] = child(ver, &vrss, &cpu[i]);
	printf("`flightstand --version` (process start and exit): wall median %.2f ms, "
	       "CPU median %.2f ms, peak memory %.1f MiB\n", median(ms, reps),
	       median(cpu, reps), vrss / 1024.0);
	static const char *const integ[] = {"discrete", "cvode"};
	double med[2], cmed[2];
	for (int k = 0; k < 2; k++) {
		char *argv[] = {(char *)fs, "run", (char *)path, "--integrator",
				(char *)integ[k], NULL};
		long rss = 0;
		for (int i = 0; i < reps; i++)
			ms[i] = child(argv, &rss, &cpu[i]);
		med[k] = median(ms, reps);
		cmed[k] = median(cpu, reps);
		printf("%-8s `flightstand run %s`: wall median %.2f ms (min %.2f), CPU "
		       "(user + sys) median %.2f ms, peak memory %.1f MiB\n", integ[k],
		       path, med[k], ms[0], cmed[k], rss / 1024.0);
	}
	printf("  CVODE/discrete whole-process ratio %.1f (wall), %.1f (CPU)\n",
	       med[1] / med[0], cmed[1] / cmed[0]);
	free(ms);
	free(cpu);
}

static void computer_step(const char *path, fs_live_computer kind)
{
	static fs_config cfg;
	fs_error err;
	fs_computer *c;
	if (!fs_preset_load(path, &cfg, &err))
		cfg.live.computer = kind;
	if (cfg.live.computer != kind || fs_computer_create(&cfg, 1e-4, &c, &err)) {
		fprintf(stderr, "bench-discrete: %s\n", err.msg);
		exit(2);
	}
	enum { BLOCK = 1000, BLOCKS = 400 };
	double us[BLOCKS];
	fs_computer_out o;
	double F = 0, a = 0;
	for (int b = 0; b < BLOCKS; b++) {
		double t0 = now_ms();
		for (int k = 0; k < BLOCK; k++) {
			F = 2800.0 * ((b * BLOCK + k) % 7000 > 100);
			a = 1e-3 * k;
			fs_computer_step(c, F, a, &o);
		}
		us[b] = (now_ms() - t0) * 1e3 / BLOCK;
	}
	double med = median(us, BLOCKS);
	printf("computer-side step, %s (%d states, 2 inputs): median %.3f us, min %.3f "
	       "us (blocks of %d steps; x0_cmd %.3g)\n", fs_live_computer_names[kind],
	       fs_computer_dim(c), med, us[0], BLOCK, o.x0_cmd);
	fs_computer_free(&c);
}

static void sweeps(const char *fs, int reps)
{
	static const char *const integ[] = {"discrete", "cvode"};
	double *ms = malloc(sizeof(double) * (size_t)reps);
	for (int k = 0; k < 2; k++) {
		char *a1[] = {(char *)fs, "sweep", "presets/kroeger-appb-stability.yaml",
			      "--integrator", (char *)integ[k], NULL};
		for (int i = 0; i < reps; i++)
			ms[i] = child(a1, NULL, NULL);
		printf("%-8s 21 x 21 Appendix B sweep (441 runs of 2 s at 1 kHz): "
		       "median %.0f ms\n", integ[k], median(ms, reps));
		char *a2[] = {(char *)fs, "sweep", "presets/kroeger-ch7-step.yaml",
			      "--param", "reference.e=0.99:1.01:41", "--metric",
			      "x0_pp,drift_amplitude", "--integrator", (char *)integ[k], NULL};
		for (int i = 0; i < reps; i++)
			ms[i] = child(a2, NULL, NULL);
		printf("%-8s 41-point e sweep of the Chapter VII step preset (3 s at "
		       "1 kHz): median %.0f ms\n", integ[k], median(ms, reps));
	}
	free(ms);
}

int main(int argc, char **argv)
{
	if (argc < 2) {
		fprintf(stderr, "usage: bench-discrete FLIGHTSTAND [REPEATS]\n");
		return 2;
	}
	int reps = argc > 2 ? atoi(argv[2]) : 20;
	if (reps < 1 || reps > 10000)
		reps = 20;
	const char *f715 = "presets/kroeger-ch7.yaml";
	in_process(f715, reps);
	whole_process(argv[1], f715, reps);
	computer_step(f715, FS_LIVE_COMPUTER_HELD);
	computer_step(f715, FS_LIVE_COMPUTER_MODEL);
	sweeps(argv[1], reps > 5 ? 5 : reps);
	return 0;
}
