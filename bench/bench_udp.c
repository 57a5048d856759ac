/*
 * bench_udp.c - the speed figures of docs/live-protocol.md (a benchmark, not a test):
 *   build/bench/bench-udp [SECONDS] [PRESET]
 * In one run of this program, with the rig emulator (rigsrv.h, the code of
 * `flightstand rig`) in a child process on 127.0.0.1:
 *   1. free-running: the live loop at 20 kHz on the clock (SCHED_FIFO when
 *      granted) against a free-running rig for SECONDS (default 60) of
 *      warm-up at the hold position, then a 0.01 s firing: the
 *      round trip time p50/p99/max (the computer's send of a COMMAND to
 *      its echo in a SAMPLE, less the rig's dwell), datagrams lost, late
 *      and stale cycles (the udp counters), and the loop's overruns;
 *   2. lock-step: Figure 7-15 (the preset's 3 s firing) at 20 kHz
 *      cycle after cycle (--free-run) over UDP against a --lockstep rig,
 *      and the same on the in-process sim rig: wall time of each.
 * The issue asked for the lock-step firing at 10 kHz; Figure 7-15's
 * sampled stand loop is unstable below about 17 kHz (docs/live.md: the
 * critical period is 58.6 us), so the arming check refuses 10 kHz and the
 * benchmark runs at the preset's 20 kHz.
 * The arming timing check is off and the overrun policy tolerant, so a
 * loaded machine is measured rather than refused.
 */
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "live/live.h"
#include "model/preset.h"
#include "live/rig_udp.h"
#include "live/rigsrv.h"
#include "live/rt.h"

typedef struct {
	fs_rigsrv *srv;
	int rc;
} rig_job;

static void *rig_main(void *arg)
{
	rig_job *j = arg;
	fs_rigsrv_result r;
	fs_error err;
	j->rc = fs_rigsrv_run(j->srv, &r, &err) ? 3 : 0;
	return NULL;
}

/* Forks a rig serving one session on a free loopback port; *port. */
static pid_t spawn_rig(const fs_config *cfg, bool lockstep, char *addr, size_t n)
{
	fs_rigsrv_opts o;
	fs_rigsrv_opts_default(&o);
	o.cfg = cfg;
	o.listen = "127.0.0.1:0";
	o.lockstep = lockstep;
	o.idle_timeout_s = 30;
	fs_rigsrv *srv = NULL;
	fs_error err;
	if (fs_rigsrv_create(&o, &srv, &err)) {
		fprintf(stderr, "bench-udp: %s\n", err.msg);
		return -1;
	}
	fs_rigsrv_local(srv, addr, n);
	pid_t pid = fork();
	if (pid == 0) { /* as `flightstand rig` runs it: a real-time thread one
			   priority below the computer's loop, when it may */
		rig_job j = {srv, 0};
		fs_rt_request req = {true, (int)cfg->live.priority - 1, -1, false};
		fs_rt_info info;
		pthread_t th;
		if (fs_rt_thread_start(&th, rig_main, &j, &req, &info, &err))
			_exit(3);
		pthread_join(th, NULL);
		fs_rigsrv_free(&srv);
		_exit(j.rc);
	}
	fs_rigsrv_free(&srv); /* the parent's copy of the socket */
	return pid;
}

static double now_s(void) { return (double)fs_rt_now_ns() * 1e-9; }

static int firing(const fs_config *cfg, const fs_live_opts *o, fs_live_result *r,
		  double *wall_s)
{
	fs_error err;
	fs_error_clear(&err);
	double t0 = now_s();
	fs_status s = fs_live_run(cfg, o, r, &err);
	*wall_s = now_s() - t0;
	if (s) {
		fprintf(stderr, "bench-udp: %s\n", err.msg);
		return 3;
	}
	if (!r->armed)
		fprintf(stderr, "bench-udp: refused to arm: %s\n", r->refusal);
	return 0;
}

int main(int argc, char **argv)
{
	double seconds = argc > 1 ? atof(argv[1]) : 60;
	const char *preset = argc > 2 ? argv[2] : "presets/kroeger-ch7-live.yaml";
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	if (!cfg || fs_preset_load(preset, cfg, &err) || fs_preset_finish(cfg, &err)) {
		fprintf(stderr, "bench-udp: %s\n", cfg ? err.msg : "out of memory");
		return 2;
	}
	cfg->live.overrun_policy = FS_OVERRUN_TOLERATE;
	char addr[64], spec[160];
	fs_live_result *r = calloc(1, sizeof *r);
	fs_live_opts o;
	double wall;
	int rc = 0;

	/* 1. free-running at 20 kHz on the clock */
	pid_t pid = spawn_rig(cfg, false, addr, sizeof addr);
	if (pid < 0)
		return 3;
	fs_live_opts_default(&o);
	snprintf(spec, sizeof spec, "udp:%s", addr);
	o.rig = spec;
	o.rate_hz = 20000;
	/* SECONDS of warm-up at hold (the exchange without the firing's
	   dynamics, which a late sample would make diverge), then a short
	   firing */
	cfg->live.warmup_s = seconds;
	o.duration_s = 0.01;
	o.check_timing = false;
	o.check_margins = false;
	cfg->live.stale_periods = 1000000; /* measure, do not trip */
	rc |= firing(cfg, &o, r, &wall);
	waitpid(pid, NULL, 0);
	printf("free-running UDP at %.0f Hz for %.0f s on loopback (%s thread%s):\n",
	       r->rate_hz, seconds, r->rt.fifo ? "SCHED_FIFO" : "normal",
	       r->rt.fifo ? "" : "; SCHED_FIFO not granted");
	printf("  %s\n", r->rig_report);
	printf("  loop: %s after %llu firing samples%s%s, %llu cycles, %llu overruns, wake "
	       "latency p50 %.1f p99 %.1f us\n", fs_live_state_name(r->state),
	       (unsigned long long)r->firing_samples, r->trips ? ", tripped: " : "",
	       r->trips ? fs_trip_name(r->trip) : "", (unsigned long long)r->cycles,
	       (unsigned long long)r->overruns, r->latency_us.p50, r->latency_us.p99);

	/* 2. lock-step Figure 7-15 against the sim backend */
	fs_config *c2 = malloc(sizeof *c2);
	if (!c2 || fs_preset_load(preset, c2, &err) || fs_preset_finish(c2, &err))
		return 2;
	pid = spawn_rig(c2, true, addr, sizeof addr);
	if (pid < 0)
		return 3;
	snprintf(spec, sizeof spec, "udp:%s,wait_us=200000", addr);
	fs_live_opts_default(&o);
	o.rig = spec;
	o.free_run = true;
	double wall_udp, wall_sim;
	rc |= firing(c2, &o, r, &wall_udp);
	waitpid(pid, NULL, 0);
	double x0_udp = r->summary.x0_pp;
	uint64_t n_udp = r->cycles;
	char rep[512];
	snprintf(rep, sizeof rep, "%s", r->rig_report);
	fs_live_opts_default(&o);
	o.free_run = true;
	rc |= firing(c2, &o, r, &wall_sim);
	printf("lock-step Figure 7-15 (%.1f s firing at %.0f Hz, %llu cycles), cycle after cycle:\n",
	       r->duration_s, r->rate_hz, (unsigned long long)n_udp);
	printf("  udp to a --lockstep rig: %.2f s wall (%.1f us per cycle), x0_pp %.9g\n",
	       wall_udp, wall_udp / (double)n_udp * 1e6, x0_udp);
	printf("  sim in process:          %.2f s wall (%.1f us per cycle), x0_pp %.9g\n",
	       wall_sim, wall_sim / (double)r->cycles * 1e6, r->summary.x0_pp);
	printf("  %s\n", rep);
	free(r);
	free(cfg);
	free(c2);
	return rc;
}
