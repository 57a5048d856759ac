/*
 * cmd_rig.c - `flightstand rig --listen HOST:PORT PRESET`: the rig emulator
 * (src/live/rigsrv.h) in its own process, answering on the wire protocol
 * of docs/live-protocol.md with the sim rig's physics, free-running or
 * --lockstep, with the faults of its flags injected and logged (--log).
 * Exit 0 when the sessions ended (or the rig died on --die-at, as asked),
 * 2 bad input, 3 when the socket or the log failed or no computer came
 * within --idle-timeout.
 */
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "live/rigsrv.h"
#include "live/rt.h"
#include "base/safefile.h"

extern const cli_cmd cli_cmd_rig;

static int bad(const char *opt, const char *what)
{
	char msg[512];
	snprintf(msg, sizeof msg, "%s: %s", opt, what);
	return cli_usage_error(&cli_cmd_rig, msg);
}

typedef struct {
	fs_rigsrv_opts o;
	bool no_fifo;
} rig_args;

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

/* The options of more than one number (rows of type callback). */
static int option(void *args, const char *opt, const char *val)
{
	fs_rigsrv_opts *o = &((rig_args *)args)->o;
	double v;
	if (!strcmp(opt, "--delay")) {
		o->jitter_us = 0;
		if (!pair(val, &o->delay_us, &o->jitter_us) || o->delay_us < 0 ||
		    o->jitter_us < 0 || o->delay_us + o->jitter_us > 1e7)
			return bad(opt, "expected US[:JITTER], microseconds >= 0");
	} else if (!strcmp(opt, "--force-spike")) {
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
	} else if (!strcmp(opt, "--sessions")) {
		if (!number(val, &v) || v < 1 || v > 1e9)
			return bad(opt, "expected an integer >= 1");
		o->sessions = (long)v;
	} else
		return bad(opt, "unknown option");
	return CLI_OK;
}

#define PROB(n, m, h) CLI_NUMBER(n, rig_args, o.m, "P", 0, 1, 0, \
				 "expected a probability in [0, 1]", h)
#define TIME_AT(n, m, h) CLI_NUMBER(n, rig_args, o.m, "T", 0, HUGE_VAL, 0, \
				    "expected a firing time T >= 0 in s", h)

static const cli_opt rig_options[] = {
	{ .name = "--listen", .type = CLI_T_STRING, .flags = CLI_F_REQUIRED,
	  .target = CLI_AT(rig_args, o.listen, const char *), .arg = "HOST:PORT",
	  .help = "the address to answer on (port 0: any free one, printed) "
	  "(required)" },
	CLI_FLAG("--lockstep", rig_args, o.lockstep, "one sample per command, for "
		 "deterministic runs (default: free-running on the rig's own clock)"),
	CLI_FLAG("--no-fifo", rig_args, no_fifo, "do not ask for SCHED_FIFO (by "
		 "default the rig runs one priority below live.priority when it may)"),
	PROB("--drop", drop_p, "drop each sample datagram with probability P"),
	PROB("--duplicate", duplicate_p, "send each sample twice with probability P"),
	PROB("--reorder", reorder_p, "send a sample after the next one with probability P"),
	PROB("--corrupt", corrupt_p, "flip one bit of a sample datagram with probability P"),
	CLI_CALLBACK("--delay", "US[:JITTER]", option, "send each sample US + "
		     "U(0, JITTER) us late"),
	TIME_AT("--nan-at", nan_at_s, "F reads NaN from firing time T s on"),
	TIME_AT("--freeze-at", freeze_at_s, "the sequence number stops advancing at T s"),
	TIME_AT("--die-at", die_at_s, "the rig stops answering at T s and exits"),
	CLI_CALLBACK("--force-spike", "T:LBF", option, "one sample of F + LBF at T s"),
	CLI_CALLBACK("--drop-run", "T:N", option, "drop N samples in a row from T s"),
	CLI_CALLBACK("--seed", "N", option, "seed of the random faults (default 1)"),
	CLI_STRING("--log", rig_args, o.log_path, "FILE", "the injection log: one "
		   "line per fault injected"),
	CLI_NUMBER("--idle-timeout", rig_args, o.idle_timeout_s, "S", 0, 86400,
		   CLI_F_LO_OPEN, "expected seconds in (0, 86400]", "exit when no "
		   "datagram came for S s (default 30)"),
	CLI_CALLBACK("--sessions", "N", option, "serve N firings (START..STOP), "
		     "then exit (default 1)"),
	CLI_END
};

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
	rig_args a = { .no_fifo = false };
	fs_rigsrv_opts_default(&a.o);
	a.o.listen = NULL;
	cli_list ops;
	int prc = cli_parse(&cli_cmd_rig, argc, argv, &a, &ops);
	if (prc)
		return prc;
	if (ops.n > 1)
		return bad(ops.v[1], "unexpected argument");
	const char *preset = ops.n ? ops.v[0] : NULL;
	fs_rigsrv_opts o = a.o;
	bool fifo = !a.no_fifo;
	if (!preset)
		return bad("PRESET", "missing");
	if (!o.listen)
		return bad("--listen", "missing (e.g. --listen 127.0.0.1:9750)");
	if (o.log_path && fs_file_same(o.log_path, preset))
		return bad("--log", "the log file is the preset; write it to another file");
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

const cli_cmd cli_cmd_rig = {
	"rig", cmd_rig, "{--listen} PRESET",
	"a rig emulator on the wire protocol, with fault injection, for live --backend udp",
	rig_options, CLI_O_SET, CLI_C_USAGE_IN_ERRORS
};
