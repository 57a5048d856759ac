/*
 * cmd_live.c - `flightstand live PRESET --backend sim|replay:FILE|udp:HOST:PORT`: one live
 * session (src/live/live.h) on the simulated rig or a replayed recording,
 * with the log, the summary, the JSON report and the exit codes of
 * docs/cli.md's exit status (0 done, 1 a check failed, 2 bad input,
 * 3 system failure or lost samples, 4 an interlock tripped, 5 refused to
 * arm).
 */
#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "live/identify.h"
#include "cli/json.h"
#include "live/live.h"
#include "live/rig.h"
#include "base/safefile.h"
#include "model/preset.h"

typedef struct {
	const cli_common *co;
	const char *preset, *backend, *log, *json, *bind;
	double rate, duration;
	bool free_run, paced, no_fifo, no_margins;
	fs_rig_faults faults;
	cli_list rig_set;   /* --rig-set PATH=VALUE: the sim rig's own values */
} live_args;

extern const cli_cmd cli_cmd_live;

static int bad(const char *opt, const char *what)
{
	char msg[FS_PATH_MAX + 1024];
	snprintf(msg, sizeof msg, "%s: %s", opt, what);
	return cli_usage_error(&cli_cmd_live, msg);
}

/* A finite number, the whole of s. */
static bool number(const char *s, double *v)
{
	char *end;
	*v = strtod(s, &end);
	return end != s && !*end && isfinite(*v);
}

/* The bounds of an injected fault (docs/live.md, "The sim rig"): the
 * sample within a firing's reach, one stall of at most a second in all
 * (stall:US[xN], US x N), so that an abort is never kept waiting longer. */
#define INJECT_SAMPLE_MAX 1e12
#define INJECT_STALL_TOTAL_US 1e6

/* KIND[:ARG]@SAMPLE into the sim rig's fault hooks. */
static int inject(fs_rig_faults *f, const char *spec)
{
	static const char kinds[] = "kinds: nan@N, stuck@N, fault@N, force:ADD@N, "
				    "stall:US[xN]@N";
	char kind[16] = "";
	const char *at = strchr(spec, '@');
	double n, arg = 0, count = 1;
	if (!at || !number(at + 1, &n) || n < 0 || n > INJECT_SAMPLE_MAX || n != floor(n))
		return bad("--inject", "expected KIND[:ARG]@SAMPLE with SAMPLE a whole "
			   "number in [0, 1e12], e.g. nan@2000");
	size_t kl = strcspn(spec, ":@");
	if (kl >= sizeof kind)
		return bad("--inject", kinds);
	memcpy(kind, spec, kl);
	bool has_arg = spec[kl] == ':';
	bool wants_arg = !strcmp(kind, "force") || !strcmp(kind, "stall");
	if (!strcmp(kind, "nan") || !strcmp(kind, "stuck") || !strcmp(kind, "fault")) {
		if (has_arg)
			return bad("--inject", "nan, stuck and fault take no argument "
				   "(KIND@SAMPLE)");
	} else if (!wants_arg)
		return bad("--inject", kinds);
	else if (!has_arg)
		return bad("--inject", !strcmp(kind, "force")
			   ? "force needs the force to add: force:ADD@SAMPLE"
			   : "stall needs its length: stall:US[xN]@SAMPLE");
	if (has_arg) {
		char buf[64];
		size_t al = (size_t)(at - spec) - kl - 1;
		if (al >= sizeof buf)
			return bad("--inject", "argument too long");
		memcpy(buf, spec + kl + 1, al);
		buf[al] = '\0';
		char *x = strchr(buf, 'x');
		if (x) {
			*x = '\0';
			if (strcmp(kind, "stall") || !number(x + 1, &count) || count < 1 ||
			    count != floor(count) || count > INJECT_STALL_TOTAL_US)
				return bad("--inject", "stall:USxN needs a whole count N >= 1");
		}
		if (!number(buf, &arg))
			return bad("--inject", "the argument is not a finite number");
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
	else if (!(arg > 0) || arg * count > INJECT_STALL_TOTAL_US)
		return bad("--inject", "stall:US[xN]: US > 0 and US x N at most 1e6 us "
			   "(one second of stalls in all)");
	else
		f->stall_at = s, f->stall_us = arg, f->stall_count = (long)count;
	return CLI_OK;
}

static int inject_cb(void *a, const char *opt, const char *v)
{
	(void)opt;
	return inject(&((live_args *)a)->faults, v);
}

static int rig_set_cb(void *a, const char *opt, const char *v)
{
	cli_list *l = &((live_args *)a)->rig_set;
	if (l->n >= CLI_MAX_LIST)
		return bad(opt, "given too many times");
	l->v[l->n++] = v;
	return CLI_OK;
}

static const cli_opt live_options[] = {
	{ .name = "--backend", .type = CLI_T_STRING,
	  .target = CLI_AT(live_args, backend, const char *),
	  .arg = "sim|replay:FILE|udp:HOST:PORT", .help = "the rig: the simulated "
	  "stand, a recorded firing (a live log or a CSV of t,F,xdd_m), or a rig "
	  "on the wire protocol (docs/live-protocol.md) (default: the preset's "
	  "live.backend, else sim)" },
	CLI_STRING("--bind", live_args, bind, "ADDR", "udp: the local address to "
		   "bind (default 127.0.0.1)"),
	CLI_NUMBER("--rate", live_args, rate, "HZ", FS_LIVE_RATE_MIN, FS_LIVE_RATE_MAX, 0,
		   "expected a rate in [1, 1e6] Hz", "loop rate (default: live.rate; "
		   "a replay runs at its own)"),
	CLI_NUMBER("--duration", live_args, duration, "S", 0, 1e5, CLI_F_LO_OPEN,
		   "expected a positive time in s", "firing length (default: "
		   "live.duration, else run.duration)"),
	CLI_STRING("--log", live_args, log, "FILE", "write every cycle to a "
		   "checksummed block log"),
	{ .name = "--inject", .type = CLI_T_CALLBACK, .cb = inject_cb,
	  .flags = CLI_F_REPEAT, .arg = "KIND@SAMPLE", .help = "sim fault at a "
	  "firing sample: nan, stuck, fault, force:ADD, stall:US[xN] (repeatable)" },
	{ .name = "--rig-set", .type = CLI_T_CALLBACK, .cb = rig_set_cb,
	  .flags = CLI_F_REPEAT, .arg = "PATH=VALUE", .help = "sim: the rig's own "
	  "true value of a preset field, where it differs from the preset "
	  "(e.g. strut.k=7.8e5, actuator.bandwidth=110; repeatable)" },
	CLI_FLAG("--free-run", live_args, free_run, "sim, replay and udp to a "
		 "--lockstep rig: cycles back to back, not on the clock (the same "
		 "firing, no timing figures)"),
	CLI_FLAG("--paced", live_args, paced, "as --free-run, but paced to the wall "
		 "clock: a firing takes its own length, on a machine that cannot hold "
		 "the rate (a demonstration)"),
	CLI_FLAG("--no-fifo", live_args, no_fifo, "do not ask for SCHED_FIFO"),
	CLI_FLAG("--no-margins-check", live_args, no_margins, "arm even when the "
		 "margins say the sampled loop is unstable (to show the instability "
		 "on the sim)"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, live_args *a)
{
	memset(a, 0, sizeof *a);
	a->co = co;
	a->json = co->json;
	fs_rig_faults_none(&a->faults);
	cli_list ops;
	int rc = cli_parse(&cli_cmd_live, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return bad(ops.v[1], "unexpected argument");
	a->preset = ops.n ? ops.v[0] : NULL;
	if (!a->preset)
		return bad("PRESET", "missing");
	if (a->free_run && a->paced)
		return bad("--paced", "give one of --free-run and --paced");
	return CLI_OK;
}

/* The session a SIGINT or SIGTERM aborts (fs_live_abort is one atomic
 * store: async-signal-safe). */
static _Atomic(fs_live *) running;
static void on_signal(int sig)
{
	(void)sig;
	fs_live *s = atomic_load(&running);
	if (s)
		fs_live_abort(s);
}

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
		json_bool(&w, "T_measured", r->T_measured);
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
	if (r->have_summary && r->T_measured)
		printf("  x0 peak to peak %.5f, F max %.1f, T_ind error %.2f %% of peak\n",
		       r->summary.x0_pp, r->summary.F_max, 100 * r->summary.T_ind_err_rel);
	else if (r->have_summary)
		printf("  x0 peak to peak %.5f, F max %.1f, T_ind error not measured "
		       "(the rig does not report the thrust T)\n", r->summary.x0_pp,
		       r->summary.F_max);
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

/* The --backend spec with --bind as the registry reads it (rig.h) into
 * buf; CLI_OK or the exit status of bad input. */
static int rig_spec(const live_args *a, char *buf, size_t n)
{
	fs_rig_spec spec;
	fs_error err;
	fs_error_clear(&err);
	if (fs_rig_from_spec(a->backend, &spec, &err))
		return cli_fail(FS_ERR_INPUT, err.msg);
	if (a->bind && !(spec.backend->flags & FS_RIG_OPTIONS))
		return bad("--bind", "only with --backend udp:HOST:PORT");
	if (fs_rig_faults_any(&a->faults) && !(spec.backend->flags & FS_RIG_FAULTS))
		return bad("--inject", "only with --backend sim (the rig that injects faults)");
	if (a->rig_set.n && !(spec.backend->flags & FS_RIG_FAULTS))
		return bad("--rig-set", "only with --backend sim (the rig modelled in process)");
	if (a->bind && fs_rig_spec_option(&spec, "bind", a->bind, &err))
		return cli_fail(FS_ERR_INPUT, err.msg);
	/* no output may be one of the inputs: a log over its own recording or
	   over the preset would destroy what the session reads */
	const char *in[2] = {a->preset, spec.arg}, *inname[2] = {"the preset",
								 "the --backend file"};
	const char *out[2] = {a->log, a->json}, *outname[2] = {"--log", "--json"};
	for (int i = 0; i < 2; i++)
		for (int k = 0; k < 2; k++)
			if (out[i] && strcmp(out[i], "-") && fs_file_same(out[i], in[k])) {
				char msg[FS_PATH_MAX + 128];
				snprintf(msg, sizeof msg, "%s is %s; write the output to "
					 "another file", out[i], inname[k]);
				return bad(outname[i], msg);
			}
	if (a->log && a->json && strcmp(a->json, "-") && fs_file_same(a->log, a->json))
		return bad("--json", "the same file as --log; give each its own file");
	fs_rig_spec_text(&spec, buf, n);
	return CLI_OK;
}

/* One session through the handle (live.h), as the Live screen drives it:
 * SIGINT and SIGTERM abort it. */
static fs_status session(const fs_config *cfg, const fs_live_opts *o,
			 fs_live_result *r, fs_error *err)
{
	fs_live *L = NULL;
	fs_status s = fs_live_create(cfg, o, &L, err);
	if (s)
		return s;
	atomic_store(&running, L);
	struct sigaction sa = {0}, old_int, old_term;
	sa.sa_handler = on_signal;
	sigaction(SIGINT, &sa, &old_int);
	sigaction(SIGTERM, &sa, &old_term);
	s = fs_live_start(L, err);
	if (!s) {
		fs_live_arm(L);
		fs_live_fire(L); /* at once, once armed */
		s = fs_live_wait(L, err);
		*r = *fs_live_get_result(L);
	}
	sigaction(SIGINT, &old_int, NULL);
	sigaction(SIGTERM, &old_term, NULL);
	atomic_store(&running, NULL);
	fs_live_free(&L);
	return s;
}

static int run(const live_args *a, fs_config *cfg)
{
	char spec[FS_RIG_SPEC_MAX + 64];
	int rc = rig_spec(a, spec, sizeof spec);
	if (rc)
		return rc;
	fs_live_opts o;
	fs_live_opts_default(&o);
	o.rig = spec;
	o.faults = a->faults;
	o.rate_hz = a->rate;
	o.duration_s = a->duration;
	o.log_path = a->log;
	o.fifo = !a->no_fifo;
	o.check_margins = !a->no_margins;
	o.free_run = a->free_run;
	o.paced = a->paced;
	o.program = "flightstand " FS_VERSION;
	o.overrides = (const char *const *)a->co->sets.v;
	o.n_overrides = (int)a->co->sets.n;
	fs_error err;
	fs_error_clear(&err);
	fs_config *rig = a->rig_set.n ? malloc(sizeof *rig) : NULL;
	if (a->rig_set.n && !rig)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	if (rig && fs_rig_config(cfg, a->rig_set.v, a->rig_set.n, rig, &err)) {
		free(rig);
		return cli_fail(FS_ERR_INPUT, err.msg);
	}
	o.rig_cfg = rig;
	fs_live_result *r = calloc(1, sizeof *r);
	fs_status s = r ? session(cfg, &o, r, &err) : FS_ERR_NOMEM;
	free(rig);
	rc = CLI_OK;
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
		rc = CLI_REFUSED;
	else if (r->lost_samples && a->log)
		rc = cli_fail(FS_ERR_IO, "the log lost samples (ring overflow): raise "
			      "live.ring_samples");
	if (!rc && r->have_summary && cfg->n_checks) {
		fs_check_result res;
		if ((s = fs_checks_eval(cfg, &r->summary, &res, &err)))
			rc = cli_fail(s, err.msg);
		/* a metric the rig could not measure (NaN) is no failure */
		bool all = true;
		for (int i = 0; !s && i < res.n; i++) {
			bool na = isnan(res.value[i]) && !r->T_measured &&
				  !strncmp(cfg->checks[i].metric, "T_ind_err", 9);
			all &= res.passed[i] || na;
			if (!quiet && na)
				printf("  n/a   %-14s   not measured (no T from the rig)\n",
				       cfg->checks[i].metric);
			else if (!quiet)
				printf("  %s  %-14s = %.6g\n", res.passed[i] ? "PASS" : "FAIL",
				       cfg->checks[i].metric, res.value[i]);
		}
		if (!s)
			rc = all ? CLI_OK : CLI_CHECK_FAIL;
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
	if (!s && !a.backend) /* the preset's live.backend, else the sim rig */
		a.backend = cfg->live.backend[0] ? cfg->live.backend : "sim";
	rc = s ? cli_fail(s, err.msg) : run(&a, cfg);
	free(cfg);
	return rc;
}

const cli_cmd cli_cmd_live = {
	"live", cmd_live, "PRESET [{--backend}] [{--bind}] [{--rate}] [{--duration}] "
	"[{--log}] [{--json}] [{--set}]... [{--rig-set}]... [{--inject}]... "
	"[{--free-run} | {--paced}]",
	"drive the stand in real time behind the interlocks (exit 4: tripped)",
	live_options, CLI_O_SET | CLI_O_JSON, CLI_C_USAGE_IN_ERRORS
};
