/*
 * cmd_rig.c - `flightstand rig --listen HOST:PORT PRESET`: the rig emulator
 * (src/live/rigsrv.h) in its own process, answering on the wire protocol
 * of docs/live-protocol.md with the sim rig's physics, free-running or
 * --lockstep, with the faults of its flags injected and logged (--log).
 * Exit 0 when the sessions ended (or the rig died on --die-at, as asked),
 * 2 bad input, 3 when the socket or the log failed or no computer came
 * within --idle-timeout.
 */
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "rigsrv.h"
#include "rt.h"

static const char usage_text[] =
	"usage: flightstand rig --listen HOST:PORT PRESET [--lockstep] [--no-fifo] [--drop P] "
	"[--duplicate P] [--reorder P] [--corrupt P] [--delay US[:JITTER]] "
	"[--nan-at T] [--freeze-at T] [--die-at T] [--force-spike T:LBF] "
	"[--drop-run T:N] [--seed N] [--log FILE] [--idle-timeout S] [--sessions N]";

static int bad(const char *opt, const char *what)
{
	fprintf(stderr, "flightstand rig: %s: %s (%s)\n", opt, what, usage_text);
	return CLI_BAD_INPUT;
}

static bool number(const char *s, double *v)
{
	char *end;
	*v = strtod(s, &end);
	return end != s && !*end && *v == *v;
}

/* "A[:B]" into *a and *b (b untouched when absent). */
static bool pair(const char *s, double *a, double *b)
{
	char buf[64];
	if (strlen(s) >= sizeof buf)
		return false;
	strcpy(buf, s);
	char *c = strchr(buf, ':');
	if (c)
		*c = '\0';
	return number(buf, a) && (!c || number(c + 1, b));
}

static int prob(const char *opt, const char *val, double *p)
{
	if (!number(val, p) || *p < 0 || *p > 1)
		return bad(opt, "expected a probability in [0, 1]");
	return CLI_OK;
}

static int time_at(const char *opt, const char *val, double *t)
{
	if (!number(val, t) || *t < 0)
		return bad(opt, "expected a firing time T >= 0 in s");
	return CLI_OK;
}

static int option(fs_rigsrv_opts *o, const char *opt, const char *val)
{
	double v;
	if (!strcmp(opt, "--listen"))
		o->listen = val;
	else if (!strcmp(opt, "--drop"))
		return prob(opt, val, &o->drop_p);
	else if (!strcmp(opt, "--duplicate"))
		return prob(opt, val, &o->duplicate_p);
	else if (!strcmp(opt, "--reorder"))
		return prob(opt, val, &o->reorder_p);
	else if (!strcmp(opt, "--corrupt"))
		return prob(opt, val, &o->corrupt_p);
	else if (!strcmp(opt, "--delay")) {
		o->jitter_us = 0;
		if (!pair(val, &o->delay_us, &o->jitter_us) || o->delay_us < 0 ||
		    o->jitter_us < 0 || o->delay_us + o->jitter_us > 1e7)
			return bad(opt, "expected US[:JITTER], microseconds >= 0");
	} else if (!strcmp(opt, "--nan-at"))
		return time_at(opt, val, &o->nan_at_s);
	else if (!strcmp(opt, "--freeze-at"))
		return time_at(opt, val, &o->freeze_at_s);
	else if (!strcmp(opt, "--die-at"))
		return time_at(opt, val, &o->die_at_s);
	else if (!strcmp(opt, "--force-spike")) {
		if (!strchr(val, ':') || !pair(val, &o->spike_at_s, &o->spike_lbf) ||
		    o->spike_at_s < 0)
			return bad(opt, "expected T:LBF (firing time s, force added)");
	} else if (!strcmp(opt, "--drop-run")) {
		double nd = 0;
		if (!strchr(val, ':') || !pair(val, &o->drop_run_at_s, &nd) ||
		    o->drop_run_at_s < 0 || nd < 1 || nd > 1e9 || nd != (long)nd)
			return bad(opt, "expected T:N (firing time s, samples in a row)");
		o->drop_run = (long)nd;
	} else if (!strcmp(opt, "--seed")) {
		if (!number(val, &v) || v < 1 || v > 9e15)
			return bad(opt, "expected an integer >= 1");
		o->seed = (uint64_t)v;
	} else if (!strcmp(opt, "--log"))
		o->log_path = val;
	else if (!strcmp(opt, "--idle-timeout")) {
		if (!number(val, &o->idle_timeout_s) || !(o->idle_timeout_s > 0) ||
		    o->idle_timeout_s > 86400)
			return bad(opt, "expected seconds in (0, 86400]");
	} else if (!strcmp(opt, "--sessions")) {
		if (!number(val, &v) || v < 1 || v > 1e9)
			return bad(opt, "expected an integer >= 1");
		o->sessions = (long)v;
	} else
		return bad(opt, "unknown option");
	return CLI_OK;
}

static atomic_int stop_flag; /* lock-free: a signal handler may store it */
static void on_signal(int sig) { (void)sig; atomic_store(&stop_flag, 1); }

static void report(const char *addr, const fs_rigsrv_result *r)
{
	printf("rig %s: %s; %llu samples sent, %llu commands (%llu discarded)\n", addr,
	       r->end, (unsigned long long)r->samples_sent,
	       (unsigned long long)r->commands, (unsigned long long)r->commands_discarded);
	printf("  injected: %llu dropped, %llu duplicated, %llu reordered, %llu "
	       "corrupted, %llu delayed%s%s%s%s\n", (unsigned long long)r->dropped,
	       (unsigned long long)r->duplicated, (unsigned long long)r->reordered,
	       (unsigned long long)r->corrupted, (unsigned long long)r->delayed,
	       r->nan_injected ? ", NaN" : "", r->frozen ? ", frozen" : "",
	       r->spiked ? ", force spike" : "", r->died ? ", died" : "");
}

typedef struct {
	fs_rigsrv *srv;
	fs_rigsrv_result r;
	fs_status st;
	fs_error err;
} serve_job;

static void *serve_main(void *arg)
{
	serve_job *j = arg;
	j->st = fs_rigsrv_run(j->srv, &j->r, &j->err);
	return NULL;
}

static int serve(const fs_rigsrv_opts *opts, bool fifo)
{
	fs_rigsrv_opts so = *opts;
	so.stop = &stop_flag; /* SIGINT, SIGTERM: "stopped by the operator" */
	const fs_rigsrv_opts *o = &so;
	fs_rigsrv *srv = NULL;
	fs_error err;
	fs_error_clear(&err);
	fs_status s = fs_rigsrv_create(o, &srv, &err);
	if (s)
		return cli_fail(s, err.msg);
	char addr[64];
	fs_rigsrv_local(srv, addr, sizeof addr);
	printf("rig: listening on %s (%s), %s\n", addr,
	       o->lockstep ? "lock-step" : "free-running", o->cfg->path);
	fflush(stdout);
	struct sigaction sa = {0};
	sa.sa_handler = on_signal;
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	/* A free-running rig keeps its own clock: it runs on a real-time
	   thread, one priority below the computer's loop, when it may */
	serve_job job;
	memset(&job, 0, sizeof job);
	job.srv = srv;
	fs_error_clear(&job.err);
	fs_rt_request req = {fifo, (int)o->cfg->live.priority - 1, -1, false};
	if (req.priority < 1)
		req.priority = 1;
	fs_rt_info info;
	pthread_t th;
	s = fs_rt_thread_start(&th, serve_main, &job, &req, &info, &err);
	if (s) {
		fs_rigsrv_free(&srv);
		return cli_fail(s, err.msg);
	}
	/* the signals go to the serving thread, whose ppoll they interrupt */
	sigset_t sigs;
	sigemptyset(&sigs);
	sigaddset(&sigs, SIGINT);
	sigaddset(&sigs, SIGTERM);
	pthread_sigmask(SIG_BLOCK, &sigs, NULL);
	if (fifo && info.note[0])
		fprintf(stderr, "rig: note: %s\n", info.note);
	pthread_join(th, NULL);
	fs_rigsrv_free(&srv);
	fs_rigsrv_result r = job.r;
	s = job.st;
	err = job.err;
	report(addr, &r);
	if (s)
		return cli_fail(s, err.msg);
	if (r.timed_out && r.sessions == 0)
		return cli_fail(FS_ERR_IO, "rig: no computer came within --idle-timeout");
	return CLI_OK;
}

static int cmd_rig(int argc, char **argv, const cli_common *co)
{
	fs_rigsrv_opts o;
	fs_rigsrv_opts_default(&o);
	o.listen = NULL;
	const char *preset = NULL;
	bool fifo = true;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (!strcmp(a, "--lockstep"))
			o.lockstep = true;
		else if (!strcmp(a, "--no-fifo"))
			fifo = false;
		else if (a[0] == '-' && a[1] == '-' && i + 1 < argc) {
			int rc = option(&o, a, argv[++i]);
			if (rc)
				return rc;
		} else if (a[0] != '-' && !preset)
			preset = a;
		else
			return bad(a, "unexpected argument");
	}
	if (!preset)
		return bad("PRESET", "missing");
	if (!o.listen)
		return bad("--listen", "missing (e.g. --listen 127.0.0.1:9750)");
	fs_config *cfg = malloc(sizeof *cfg);
	if (!cfg)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	fs_error err;
	fs_error_clear(&err);
	fs_status s = cli_load_preset(preset, co, cfg, &err);
	o.cfg = cfg;
	int rc = s ? cli_fail(s, err.msg) : serve(&o, fifo);
	free(cfg);
	return rc;
}

static const cli_opt rig_options[] = {
	{ "--listen", "HOST:PORT", "the address to answer on (port 0: any free "
	  "one, printed) (required)" },
	{ "--lockstep", NULL, "one sample per command, for deterministic runs "
	  "(default: free-running on the rig's own clock)" },
	{ "--no-fifo", NULL, "do not ask for SCHED_FIFO (by default the rig runs "
	  "one priority below live.priority when it may)" },
	{ "--drop", "P", "drop each sample datagram with probability P" },
	{ "--duplicate", "P", "send each sample twice with probability P" },
	{ "--reorder", "P", "send a sample after the next one with probability P" },
	{ "--corrupt", "P", "flip one bit of a sample datagram with probability P" },
	{ "--delay", "US[:JITTER]", "send each sample US + U(0, JITTER) us late" },
	{ "--nan-at", "T", "F reads NaN from firing time T s on" },
	{ "--freeze-at", "T", "the sequence number stops advancing at T s" },
	{ "--die-at", "T", "the rig stops answering at T s and exits" },
	{ "--force-spike", "T:LBF", "one sample of F + LBF at T s" },
	{ "--drop-run", "T:N", "drop N samples in a row from T s" },
	{ "--seed", "N", "seed of the random faults (default 1)" },
	{ "--log", "FILE", "the injection log: one line per fault injected" },
	{ "--idle-timeout", "S", "exit when no datagram came for S s (default 30)" },
	{ "--sessions", "N", "serve N firings (START..STOP), then exit (default 1)" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_rig = {
	"rig", cmd_rig,
	"--listen HOST:PORT PRESET [--lockstep] [--no-fifo] [--drop P] [--duplicate P] "
	"[--reorder P] [--corrupt P] [--delay US[:JITTER]] [--nan-at T] "
	"[--freeze-at T] [--die-at T] [--force-spike T:LBF] [--drop-run T:N] [--seed N] [--log FILE] "
	"[--idle-timeout S] [--sessions N] [--set PATH=VALUE]...",
	"a rig emulator on the wire protocol, with fault injection, for live --backend udp",
	rig_options, CLI_O_SET
};
