/*
 * bench_live.c - the speed figures of docs/live.md (a benchmark, not a test):
 *   build/bench/bench-live [SECONDS] [PRESET]
 * For each thread setting (SCHED_FIFO if the process may have it, then a
 * normal thread), in one run of this program:
 *   1. the machine's floor: a bare loop of clock_nanosleep to absolute
 *      deadlines at 20 kHz on a thread started exactly as the live loop's
 *      (fs_rt_thread_start: same policy, priority, pinning, locked memory),
 *      its wake latency into the same histogram type;
 *   2. the live loop: presets/kroeger-ch7-live.yaml on the sim rig at
 *      20 kHz for SECONDS (default 60) with the log on, the overrun policy
 *      set to tolerate and the arming timing check off, so that a loaded
 *      machine is measured rather than refused;
 * and prints lost samples, overruns, wake latency p50/p99/p99.9/max of
 * both, their p99 ratio, and the compute time per cycle (rig read +
 * interlocks + computer side + command write) median and p99.
 */
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "live/live.h"
#include "model/preset.h"
#include "live/rt.h"

typedef struct {
	double seconds, rate;
	fs_hist h;
} bare;

static void *bare_main(void *arg)
{
	bare *b = arg;
	fs_rt_prefault_stack();
	int64_t period = (int64_t)(1e9 / b->rate);
	long n = (long)(b->seconds * b->rate);
	int64_t deadline = fs_rt_now_ns() + 2 * period;
	for (long i = 0; i < n; i++) {
		int64_t wake = fs_rt_sleep_until(deadline, 0);
		fs_hist_add(&b->h, wake - deadline);
		deadline += period;
		if (wake > deadline + 1000 * period)
			deadline = wake; /* the live loop's rule after a long stall */
	}
	return NULL;
}

static int run_bare(bool fifo, const fs_live_spec *l, double seconds, fs_hist *out,
		    fs_rt_info *info)
{
	bare *b = calloc(1, sizeof *b);
	b->seconds = seconds;
	b->rate = l->rate_hz;
	fs_rt_request req = {fifo, (int)l->priority, (int)l->cpu, true};
	pthread_t th;
	fs_error err;
	if (fs_rt_thread_start(&th, bare_main, b, &req, info, &err)) {
		fprintf(stderr, "bench-live: %s\n", err.msg);
		free(b);
		return 1;
	}
	pthread_join(th, NULL);
	*out = b->h;
	free(b);
	return 0;
}

static void line(const char *what, const fs_hist *h)
{
	printf("  %-34s p50 %8.2f  p99 %8.2f  p99.9 %8.2f  max %9.2f us\n", what,
	       fs_hist_quantile_us(h, 0.5), fs_hist_quantile_us(h, 0.99),
	       fs_hist_quantile_us(h, 0.999), fs_hist_max_us(h));
}

int main(int argc, char **argv)
{
	double seconds = argc > 1 ? atof(argv[1]) : 60;
	const char *path = argc > 2 ? argv[2] : "presets/kroeger-ch7-live.yaml";
	if (!(seconds > 0) || seconds > 3600)
		seconds = 60;
	static fs_config cfg;
	fs_error err;
	if (fs_preset_load(path, &cfg, &err)) {
		fprintf(stderr, "bench-live: %s\n", err.msg);
		return 2;
	}
	cfg.live.overrun_policy = FS_OVERRUN_TOLERATE;
	char log[] = "/tmp/bench-live-XXXXXX";
	int fd = mkstemp(log);
	if (fd < 0)
		return 3;
	close(fd);
	long cpus = sysconf(_SC_NPROCESSORS_ONLN);
	double load[1] = {0};
	FILE *la = fopen("/proc/loadavg", "r");
	if (la) {
		if (fscanf(la, "%lf", &load[0]) != 1)
			load[0] = -1;
		fclose(la);
	}
	printf("bench-live: %s on the sim rig at %g Hz for %g s, log on; %ld CPUs, "
	       "load average %.2f\n", path, cfg.live.rate_hz, seconds, cpus, load[0]);
	for (int pass = 0; pass < 2; pass++) {
		bool fifo = pass == 0;
		fs_hist *bh = calloc(1, sizeof *bh);
		fs_rt_info bi;
		if (run_bare(fifo, &cfg.live, seconds, bh, &bi))
			return 3;
		fs_live_opts o;
		fs_live_opts_default(&o);
		o.fifo = fifo;
		o.check_timing = false;
		o.duration_s = seconds;
		o.log_path = log;
		fs_live_result *r = calloc(1, sizeof *r);
		if (fs_live_run(&cfg, &o, r, &err)) {
			fprintf(stderr, "bench-live: %s\n", err.msg);
			return 3;
		}
		printf("%s thread%s%s\n", r->rt.fifo ? "SCHED_FIFO" : "normal",
		       fifo && !r->rt.fifo ? " (SCHED_FIFO refused)" : "",
		       r->rt.mem_locked ? ", memory locked" : "");
		if (r->rt.note[0])
			printf("  note: %s\n", r->rt.note);
		if (!r->armed) {
			printf("  refused to arm: %s\n", r->refusal);
			free(r);
			free(bh);
			continue;
		}
		line("bare clock_nanosleep wake latency", bh);
		printf("  %-34s p50 %8.2f  p99 %8.2f  p99.9 %8.2f  max %9.2f us\n",
		       "live loop wake latency", r->latency_us.p50, r->latency_us.p99,
		       r->latency_us.p999, r->latency_us.max);
		printf("  live/bare p99 latency ratio %.2f\n",
		       r->latency_us.p99 / fs_hist_quantile_us(bh, 0.99));
		printf("  compute per cycle (rig + interlocks + computer): median %.2f "
		       "us, p99 %.2f us, max %.2f us\n", r->compute_us.p50,
		       r->compute_us.p99, r->compute_us.max);
		printf("  %llu firing samples, %llu lost, %llu overruns, state %s%s%s, "
		       "log %.1f MB\n", (unsigned long long)r->firing_samples,
		       (unsigned long long)r->lost_samples,
		       (unsigned long long)r->overruns, fs_live_state_name(r->state),
		       r->trips ? ", trip " : "", r->trips ? fs_trip_name(r->trip) : "",
		       r->log_bytes / 1e6);
		free(r);
		free(bh);
	}
	unlink(log);
	return 0;
}
