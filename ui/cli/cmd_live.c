/*
 * cmd_live.c - `flightstand live PRESET --backend sim|replay:FILE|udp:HOST:PORT`: one live
 * session (src/live/live.h) on the simulated rig or a replayed recording,
 * with the log, the summary, the JSON report and the exit codes of
 * DESIGN §6.2 (0 done, 1 refused to arm or a check failed, 2 bad input,
 * 3 system failure or lost samples, 4 an interlock tripped).
 */
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "live.h"
#include "rig_udp.h"
#include "preset.h"

typedef struct {
	const cli_common *co;
	const char *preset, *backend, *log, *json, *bind;
	double rate, duration;
	bool free_run, paced, no_fifo, no_margins;
	fs_rig_faults faults;
} live_args;

static const char synopsis[] =
	"usage: flightstand live PRESET --backend sim|replay:FILE|udp:HOST:PORT [--bind ADDR] "
	"[--rate HZ] [--duration S] [--log FILE] [--json FILE] [--set PATH=VALUE]... "
	"[--inject nan|stuck|fault|force:ADD|stall:US[xN]@SAMPLE]... [--free-run | --paced] "
	"[--no-fifo] [--no-margins-check]";

static int bad(const char *opt, const char *what)
{
	fprintf(stderr, "flightstand live: %s: %s (%s)\n", opt, what, synopsis);
	return CLI_BAD_INPUT;
}

static bool number(const char *s, double *v)
{
	char *end;
	*v = strtod(s, &end);
	return end != s && !*end;
}

/* KIND[:ARG]@SAMPLE into the sim rig's fault hooks. */
static int inject(fs_rig_faults *f, const char *spec)
{
	char kind[16] = "";
	const char *at = strchr(spec, '@');
	double n, arg = 0, count = 1;
	if (!at || !number(at + 1, &n) || n < 0)
		return bad("--inject", "expected KIND[:ARG]@SAMPLE, e.g. nan@2000");
	size_t kl = strcspn(spec, ":@");
	if (kl >= sizeof kind)
		return bad("--inject", "unknown kind");
	memcpy(kind, spec, kl);
	if (spec[kl] == ':') {
		char buf[64];
		size_t al = (size_t)(at - spec) - kl - 1;
		if (al >= sizeof buf)
			return bad("--inject", "argument too long");
		memcpy(buf, spec + kl + 1, al);
		buf[al] = '\0';
		char *x = strchr(buf, 'x');
		if (x) {
			*x = '\0';
			if (!number(x + 1, &count) || count < 1)
				return bad("--inject", "stall:USxN needs a count N >= 1");
		}
		if (!number(buf, &arg))
			return bad("--inject", "the argument is not a number");
	}
	long s = (long)n;
	if (!strcmp(kind, "nan"))
		f->nan_at = s;
	else if (!strcmp(kind, "stuck"))
		f->stuck_at = s;
	else if (!strcmp(kind, "fault"))
		f->fault_at = s;
	else if (!strcmp(kind, "force"))
		f->force_at = s, f->force_add = arg;
	else if (!strcmp(kind, "stall") && arg > 0)
		f->stall_at = s, f->stall_us = arg, f->stall_count = (long)count;
	else
		return bad("--inject", "kinds: nan, stuck, fault, force:ADD, stall:US[xN]");
	return CLI_OK;
}

static int parse(int argc, char **argv, const cli_common *co, live_args *a)
{
	memset(a, 0, sizeof *a);
	a->co = co;
	a->json = co->json;
	fs_rig_faults_none(&a->faults);
	for (int i = 1; i < argc; i++) {
		const char *o = argv[i];
		bool val = i + 1 < argc;
		double v;
		if (!strcmp(o, "--backend") && val)
			a->backend = argv[++i];
		else if (!strcmp(o, "--bind") && val)
			a->bind = argv[++i];
		else if (!strcmp(o, "--log") && val)
			a->log = argv[++i];
		else if (!strcmp(o, "--rate") && val) {
			if (!number(argv[++i], &v) || !(v > 0) || v > 1e6)
				return bad(o, "expected a rate in (0, 1e6] Hz");
			a->rate = v;
		} else if (!strcmp(o, "--duration") && val) {
			if (!number(argv[++i], &v) || !(v > 0) || v > 1e5)
				return bad(o, "expected a positive time in s");
			a->duration = v;
		} else if (!strcmp(o, "--inject") && val) {
			int rc = inject(&a->faults, argv[++i]);
			if (rc)
				return rc;
		} else if (!strcmp(o, "--free-run"))
			a->free_run = true;
		else if (!strcmp(o, "--paced"))
			a->paced = true;
		else if (!strcmp(o, "--no-fifo"))
			a->no_fifo = true;
		else if (!strcmp(o, "--no-margins-check"))
			a->no_margins = true;
		else if (o[0] != '-' && !a->preset)
			a->preset = o;
		else
			return bad(o, "unexpected argument");
	}
	if (!a->preset)
		return bad("PRESET", "missing");
	if (!a->backend)
		return bad("--backend", "missing (sim, replay:FILE or udp:HOST:PORT)");
	if (a->free_run && a->paced)
		return bad("--paced", "give one of --free-run and --paced");
	return CLI_OK;
}

static volatile int stop_flag;
static void on_signal(int sig) { (void)sig; stop_flag = 1; }

static void timing_json(json_writer *w, const char *key, const fs_live_timing *t)
{
	json_obj_open(w, key);
	json_num(w, "p50", t->p50);
	json_num(w, "p99", t->p99);
	json_num(w, "p99_9", t->p999);
	json_num(w, "max", t->max);
	json_obj_close(w);
}

static void write_json(FILE *fp, const fs_config *c, const live_args *a,
		       const fs_live_result *r)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", c->path);
	json_str(&w, "backend", a->backend);
	if (r->rig_report[0])
		json_str(&w, "rig_report", r->rig_report);
	json_str(&w, "state", fs_live_state_name(r->state));
	json_bool(&w, "armed", r->armed);
	if (!r->armed)
		json_str(&w, "refusal", r->refusal);
	const fs_summary *s = &r->summary;
	if (r->have_summary) {
		json_num(&w, "x0_pp", s->x0_pp);
		json_num(&w, "x0_max_abs", s->x0_max_abs);
		json_num(&w, "x0_final", s->x0_final);
		json_num(&w, "F_max", s->F_max);
		json_num(&w, "T_ind_err_max", s->T_ind_err_max);
		json_num(&w, "T_ind_err_rel", s->T_ind_err_rel);
		json_num(&w, "xm_pp", s->xm_pp);
		json_num(&w, "x0_final_abs", s->x0_final_abs);
		json_num(&w, "drift_amplitude", s->drift_amplitude);
		json_num(&w, "drift_signed", s->drift_signed);
		json_num(&w, "settle_time", s->settle_time);
		json_num(&w, "duration", s->duration);
		json_int(&w, "samples", (long)s->samples);
	}
	json_arr_open(&w, "trips");
	if (r->trips) {
		json_obj_open(&w, NULL);
		json_str(&w, "reason", fs_trip_name(r->trip));
		json_str(&w, "text", fs_trip_text(r->trip));
		json_num(&w, "t", r->trip_t_s);
		json_int(&w, "cycle", r->trip_cycle);
		json_num(&w, "F", r->trip_F);
		json_num(&w, "xdd_m", r->trip_xdd_m);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_int(&w, "lost_samples", (long)r->lost_samples);
	json_int(&w, "overruns", (long)r->overruns);
	json_num(&w, "rate_hz", r->rate_hz);
	json_str(&w, "sched", r->rt.fifo ? "fifo" : "other");
	json_bool(&w, "memory_locked", r->rt.mem_locked);
	json_bool(&w, "free_run", a->free_run);
	json_bool(&w, "paced", a->paced);
	timing_json(&w, "latency_us", &r->latency_us);
	timing_json(&w, "compute_us", &r->compute_us);
	timing_json(&w, "warmup_latency_us", &r->warm_latency_us);
	timing_json(&w, "warmup_compute_us", &r->warm_compute_us);
	json_int(&w, "cycles", (long)r->cycles);
	json_int(&w, "firing_samples", (long)r->firing_samples);
	json_num(&w, "max_cmd_step", r->max_cmd_step);
	json_num(&w, "rate_limit_step", c->live.rate_limit * r->period_s);
	json_num(&w, "tare_F", r->tare_F);
	json_num(&w, "tare_xdd_m", r->tare_xdd_m);
	json_obj_open(&w, "margins");
	json_bool(&w, "checked", r->margins_checked);
	if (r->margins_checked) {
		json_bool(&w, "stable", r->margins_stable);
		json_num(&w, "delay_s", r->margins_delay_s);
		json_num(&w, "spectral_radius", r->margins_rho);
		json_num(&w, "growth_per_s", r->margins_growth_per_s);
	}
	json_obj_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

static void print_summary(const fs_config *c, const live_args *a, const fs_live_result *r)
{
	printf("%s: live on %s at %g Hz (%s thread%s)\n", c->path, a->backend,
	       r->rate_hz, r->rt.fifo ? "SCHED_FIFO" : "normal",
	       a->free_run ? ", free-running" : a->paced ? ", paced to the clock" : "");
	if (r->rt.note[0])
		printf("  note: %s\n", r->rt.note);
	if (!r->armed) {
		printf("  refused to arm: %s\n", r->refusal);
		return;
	}
	printf("  state %s after %llu firing samples (%llu cycles)\n",
	       fs_live_state_name(r->state), (unsigned long long)r->firing_samples,
	       (unsigned long long)r->cycles);
	if (r->trips)
		printf("  TRIPPED: %s (%s) at t = %.6f s, cycle %ld; command ramped "
		       "to hold at %g %s/s\n", fs_trip_name(r->trip), fs_trip_text(r->trip),
		       r->trip_t_s, r->trip_cycle, c->live.rate_limit,
		       c->model.units == FS_UNITS_N_M_S ? "m" : "in");
	if (r->have_summary)
		printf("  x0 peak to peak %.5f, F max %.1f, T_ind error %.2f %% of peak\n",
		       r->summary.x0_pp, r->summary.F_max, 100 * r->summary.T_ind_err_rel);
	printf("  lost samples %llu, overruns %llu, largest command step %.3g "
	       "(limit %.3g per period)\n", (unsigned long long)r->lost_samples,
	       (unsigned long long)r->overruns, r->max_cmd_step,
	       c->live.rate_limit * r->period_s);
	if (r->rig_report[0])
		printf("  %s\n", r->rig_report);
	if (!a->free_run && !a->paced)
		printf("  latency us p50 %.2f p99 %.2f p99.9 %.2f max %.2f; compute "
		       "us p50 %.2f p99 %.2f max %.2f\n", r->latency_us.p50,
		       r->latency_us.p99, r->latency_us.p999, r->latency_us.max,
		       r->compute_us.p50, r->compute_us.p99, r->compute_us.max);
}

static int run(const live_args *a, fs_config *cfg)
{
	char udp_spec[512];
	fs_live_opts o;
	fs_live_opts_default(&o);
	if (!strcmp(a->backend, "sim"))
		o.rig = &fs_rig_sim_ops;
	else if (!strncmp(a->backend, "replay:", 7) && a->backend[7]) {
		o.rig = &fs_rig_replay_ops;
		o.rig_path = a->backend + 7;
	} else if (!strncmp(a->backend, "udp:", 4) && a->backend[4]) {
		/* the udp backend's address with its options (rig_udp.h); a
		   free-running computer is not real time and may wait for a
		   lock-step rig's answer */
		int n = snprintf(udp_spec, sizeof udp_spec, "%s%s%s%s", a->backend + 4,
				 a->bind ? ",bind=" : "", a->bind ? a->bind : "",
				 (a->free_run || a->paced) && !strstr(a->backend, "wait_us=")
				 ? ",wait_us=200000" : "");
		if (n < 0 || (size_t)n >= sizeof udp_spec)
			return bad("--backend", "udp:HOST:PORT: too long");
		o.rig = &fs_rig_udp_ops;
		o.rig_path = udp_spec;
	} else
		return bad("--backend", "expected sim, replay:FILE or udp:HOST:PORT");
	if (a->bind && o.rig != &fs_rig_udp_ops)
		return bad("--bind", "only with --backend udp:HOST:PORT");
	o.faults = a->faults;
	o.rate_hz = a->rate;
	o.duration_s = a->duration;
	o.log_path = a->log;
	o.fifo = !a->no_fifo;
	o.check_margins = !a->no_margins;
	o.free_run = a->free_run;
	o.paced = a->paced;
	o.abort = &stop_flag;
	struct sigaction sa = {0}, old_int, old_term;
	sa.sa_handler = on_signal;
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);
	fs_live_result *r = calloc(1, sizeof *r);
	fs_error err;
	fs_error_clear(&err);
	fs_status s = r ? fs_live_run(cfg, &o, r, &err) : FS_ERR_NOMEM;
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
	int rc = CLI_OK;
	if (s && !(r && r->cycles)) {
		rc = cli_fail(s, r ? err.msg : "out of memory");
		free(r);
		return rc;
	}
	bool quiet = a->json && !strcmp(a->json, "-");
	if (!quiet)
		print_summary(cfg, a, r);
	if (s)
		rc = cli_fail(s, err.msg);
	else if (r->trips)
		rc = CLI_TRIPPED;
	else if (!r->armed)
		rc = CLI_CHECK_FAIL;
	else if (r->lost_samples && a->log)
		rc = cli_fail(FS_ERR_IO, "the log lost samples (ring overflow): raise "
			      "live.ring_samples");
	if (!rc && r->have_summary && cfg->n_checks) {
		fs_check_result res;
		if ((s = fs_checks_eval(cfg, &r->summary, &res, &err)))
			rc = cli_fail(s, err.msg);
		else if (!res.all_passed)
			rc = CLI_CHECK_FAIL;
		for (int i = 0; !s && !quiet && i < res.n; i++)
			printf("  %s  %-14s = %.6g\n", res.passed[i] ? "PASS" : "FAIL",
			       cfg->checks[i].metric, res.value[i]);
	}
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			rc = CLI_FAILURE;
		else {
			write_json(fp, cfg, a, r);
			if (cli_close_out(fp))
				rc = CLI_FAILURE;
		}
	}
	free(r);
	return rc;
}

static int cmd_live(int argc, char **argv, const cli_common *co)
{
	live_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_config *cfg = malloc(sizeof *cfg);
	if (!cfg)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	fs_error err;
	fs_error_clear(&err);
	fs_status s = cli_load_preset(a.preset, co, cfg, &err);
	rc = s ? cli_fail(s, err.msg) : run(&a, cfg);
	free(cfg);
	return rc;
}

static const cli_opt live_options[] = {
	{ "--backend", "sim|replay:FILE|udp:HOST:PORT", "the rig: the simulated "
	  "stand, a recorded firing (a live log or a CSV of t,F,xdd_m), or a rig "
	  "on the wire protocol (docs/live-protocol.md) (required)" },
	{ "--bind", "ADDR", "udp: the local address to bind (default 127.0.0.1)" },
	{ "--rate", "HZ", "loop rate (default: live.rate; a replay runs at its own)" },
	{ "--duration", "S", "firing length (default: live.duration, else run.duration)" },
	{ "--log", "FILE", "write every cycle to a checksummed block log" },
	{ "--inject", "KIND@SAMPLE", "sim fault at a firing sample: nan, stuck, "
	  "fault, force:ADD, stall:US[xN] (repeatable)" },
	{ "--free-run", NULL, "sim, replay and udp to a --lockstep rig: cycles back to back, not on the "
	  "clock (the same firing, no timing figures)" },
	{ "--paced", NULL, "as --free-run, but paced to the wall clock: a firing takes its "
	  "own length, on a machine that cannot hold the rate (a demonstration)" },
	{ "--no-fifo", NULL, "do not ask for SCHED_FIFO" },
	{ "--no-margins-check", NULL, "arm even when the margins say the sampled "
	  "loop is unstable (to show the instability on the sim)" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_live = {
	"live", cmd_live,
	"PRESET --backend sim|replay:FILE|udp:HOST:PORT [--bind ADDR] [--rate HZ] [--duration S] [--log FILE] "
	"[--json FILE] [--set PATH=VALUE]... [--inject KIND@SAMPLE]... "
	"[--free-run | --paced] [--no-fifo] [--no-margins-check]",
	"drive the stand in real time behind the interlocks (exit 4: tripped)",
	live_options, CLI_O_SET | CLI_O_JSON
};
