/*
 * cmd_mc.c - `flightstand mc`: a Monte Carlo tolerance study of a preset's
 * `uncertainty:` section (mc.h): each metric's mean, standard deviation and
 * quantiles, each check's failure probability with its 95 % Wilson and
 * Clopper-Pearson intervals, the parameters ranked by Spearman rank
 * correlation; a gate for pipelines (--max-pfail on the upper end of the
 * Wilson interval, --min-margin on the smallest relative margin, exit 1);
 * progress on a terminal, Ctrl-C keeps what finished; under
 * mpirun the samples are split across ranks and rank 0 writes the same
 * output as one process.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "engines/mc.h"
#include "cli/cli_mpi.h"
#include "engines/uncertainty.h"

typedef struct {
	const char *preset, *csv, *json, *metric_list, *scheme;
	int threads;
	long samples;
	double seed;  /* < 0: the preset's */
	double max_pfail, min_margin; /* the gate; NAN: not given */
} mc_args;

extern const cli_cmd cli_cmd_mc;

static int usage_error(const char *what)
{
	return cli_usage_error(&cli_cmd_mc, what);
}

static int parse_opt(mc_args *a, const char *o, const char *v)
{
	char *end;
	if (!strcmp(o, "--samples")) {
		a->samples = strtol(v, &end, 10);
		if (*end || a->samples < 1 || a->samples > FS_UNC_MAX_SAMPLES)
			return usage_error("--samples: a whole number from 1 to 100000000");
	} else if (!strcmp(o, "--seed")) {
		a->seed = strtod(v, &end);
		if (*end || !(a->seed >= 0) || a->seed > 4294967295.0 ||
		    a->seed != floor(a->seed))
			return usage_error("--seed: a whole number from 0 to 4294967295");
	} else {
		char msg[160];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", o);
		return usage_error(msg);
	}
	return CLI_OK;
}

static int opt_cb(void *ud, const char *o, const char *v)
{
	return parse_opt(ud, o, v);
}

static const cli_opt mc_options[] = {
	CLI_CALLBACK("--samples", "N", opt_cb, "the number of samples (default: "
		     "uncertainty.samples)"),
	CLI_CALLBACK("--seed", "S", opt_cb, "the seed, 0 ... 4294967295 (default: "
		     "uncertainty.seed)"),
	CLI_STRING("--scheme", mc_args, scheme, "random|lhs|sobol", "plain random, "
		   "Latin hypercube or Sobol (gsl_qrng) sampling (default: "
		   "uncertainty.scheme)"),
	CLI_STRING("--metric", mc_args, metric_list, "M[,M...]", "the run metrics to "
		   "study (default: uncertainty.metrics; the checks' metrics are added)"),
	CLI_NUMBER("--max-pfail", mc_args, max_pfail, "P", 0, 1, 0,
		   "a probability from 0 to 1", "exit 1 when the upper end of the "
		   "95 % Wilson interval of P(fail) of the checks is above P"),
	CLI_NUMBER("--min-margin", mc_args, min_margin, "M", -1e300, 1e300, 0,
		   NULL, "exit 1 when a sample comes closer than M (a fraction of "
		   "the limit) to a check's limit"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, mc_args *a)
{
	memset(a, 0, sizeof *a);
	a->seed = -1;
	a->max_pfail = a->min_margin = NAN;
	a->csv = co->csv;
	a->json = co->json;
	a->threads = co->threads;
	cli_list ops;
	int rc = cli_parse(&cli_cmd_mc, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return usage_error("more than one PRESET");
	a->preset = ops.n ? ops.v[0] : NULL;
	return a->preset ? CLI_OK : usage_error("missing PRESET file");
}

static void progress(size_t done, size_t total, void *ud)
{
	(void)ud;
	fprintf(stderr, "\rmc: %zu/%zu samples", done, total);
	if (done == total)
		fputc('\n', stderr);
}

/* ---------------------------------------------------------------- output */

static void write_csv(FILE *fp, const fs_mc *mc)
{
	int np = fs_mc_n_params(mc), nm = fs_mc_n_metrics(mc);
	fprintf(fp, "sample");
	for (int p = 0; p < np; p++)
		fprintf(fp, ",%s", fs_mc_param_path(mc, p));
	for (int m = 0; m < nm; m++)
		fprintf(fp, ",%s", fs_mc_metric_name(mc, m));
	fputc('\n', fp);
	for (size_t i = 0; i < fs_mc_n_samples(mc); i++) {
		if (!fs_mc_done(mc, i))
			continue;
		fprintf(fp, "%zu", i);
		for (int p = 0; p < np; p++)
			fprintf(fp, ",%.17g", fs_mc_param(mc, i, p));
		for (int m = 0; m < nm; m++)
			fprintf(fp, ",%.17g", fs_mc_metric(mc, i, m));
		fputc('\n', fp);
	}
}

static void check_label(const fs_check *c, char *buf, size_t n)
{
	if (c->has_min && c->has_max)
		snprintf(buf, n, "%g <= %s <= %g", c->min, c->metric, c->max);
	else if (c->has_min)
		snprintf(buf, n, "%s >= %g", c->metric, c->min);
	else
		snprintf(buf, n, "%s <= %g", c->metric, c->max);
}

static void json_prob(json_writer *w, const fs_mc_prob *p)
{
	json_int(w, "samples", (long)p->n);
	json_int(w, "fails", (long)p->fails);
	json_num(w, "p_fail", p->p);
	json_arr_open(w, "wilson_95");
	json_num(w, NULL, p->wilson_lo);
	json_num(w, NULL, p->wilson_hi);
	json_arr_close(w);
	json_arr_open(w, "clopper_pearson_95");
	json_num(w, NULL, p->cp_lo);
	json_num(w, NULL, p->cp_hi);
	json_arr_close(w);
}

static void json_params(json_writer *w, const fs_mc *mc)
{
	json_arr_open(w, "params");
	for (int p = 0; p < fs_mc_n_params(mc); p++) {
		const fs_unc_dist *d = fs_mc_dist(mc, p);
		json_obj_open(w, NULL);
		json_str(w, "path", fs_mc_param_path(mc, p));
		json_str(w, "dist", fs_unc_dist_name(d->dist));
		json_num(w, "centre", d->centre);
		json_num(w, "sigma", d->sigma);
		if (isfinite(d->lo))
			json_num(w, "min", d->lo);
		if (isfinite(d->hi))
			json_num(w, "max", d->hi);
		json_obj_close(w);
	}
	json_arr_close(w);
}

static void json_metric(json_writer *w, const fs_mc *mc, int m)
{
	fs_mc_stats st;
	fs_mc_influence inf[FS_UNC_MAX_PARAMS];
	fs_error err;
	fs_mc_metric_stats(mc, m, &st, &err);
	fs_mc_rank(mc, m, inf, &err);
	json_obj_open(w, NULL);
	json_str(w, "name", fs_mc_metric_name(mc, m));
	json_int(w, "samples", (long)st.n);
	json_num(w, "mean", st.mean);
	json_num(w, "sd", st.sd);
	json_num(w, "min", st.min);
	json_num(w, "max", st.max);
	json_obj_open(w, "quantiles");
	static const char *const qn[] = {"p05", "p50", "p95", "p99"};
	for (int q = 0; q < FS_MC_N_QUANTILES; q++)
		json_num(w, qn[q], st.q[q]);
	json_obj_close(w);
	json_arr_open(w, "influence");
	for (int p = 0; p < fs_mc_n_params(mc); p++) {
		json_obj_open(w, NULL);
		json_str(w, "path", fs_mc_param_path(mc, inf[p].param));
		json_num(w, "spearman", inf[p].rho);
		json_arr_open(w, "ci_95");
		json_num(w, NULL, inf[p].lo);
		json_num(w, NULL, inf[p].hi);
		json_arr_close(w);
		json_obj_close(w);
	}
	json_arr_close(w);
	json_obj_close(w);
}

/* ------------------------------------------------------------------ gate */

typedef struct mc_gate {
	bool on, passed;
	fs_mc_prob p;        /* P(fail) of the gated checks                  */
	double margin;       /* the smallest relative margin (NAN: none)     */
	int margin_check;    /* its check, -1: none                          */
	size_t margin_sample;
} mc_gate;

/* How far v is inside check c's limits, as a fraction of each limit (of 1
 * for a limit of 0); negative outside, -inf for a value that is not
 * finite. */
static double rel_margin(const fs_check *c, double v)
{
	if (!isfinite(v))
		return -INFINITY;
	double m = INFINITY;
	if (c->has_min)
		m = fmin(m, (v - c->min) / (c->min ? fabs(c->min) : 1));
	if (c->has_max)
		m = fmin(m, (c->max - v) / (c->max ? fabs(c->max) : 1));
	return m;
}

/* The gate over the finished samples and the checks not marked expect:
 * fail (those fail on purpose): P(fail) as fs_mc_check_prob counts it
 * (a sample that could not run, or a value not finite, fails), and the
 * smallest margin. */
static void gate_eval(const mc_args *a, const fs_mc *mc, const fs_config *cfg,
		      mc_gate *g)
{
	memset(g, 0, sizeof *g);
	g->on = !isnan(a->max_pfail) || !isnan(a->min_margin);
	g->margin = NAN;
	g->margin_check = -1;
	if (!g->on)
		return;
	size_t n = 0, fails = 0;
	for (size_t i = 0; i < fs_mc_n_samples(mc); i++) {
		if (!fs_mc_done(mc, i))
			continue;
		bool f = false;
		for (int k = 0; k < cfg->n_checks; k++) {
			const fs_check *c = &cfg->checks[k];
			if (c->expect_fail)
				continue;
			int m = fs_mc_metric_index(mc, c->metric);
			double v = m < 0 ? NAN : fs_mc_metric(mc, i, m);
			double r = rel_margin(c, v);
			f |= r < 0;
			if (g->margin_check < 0 || r < g->margin) {
				g->margin = r;
				g->margin_check = k;
				g->margin_sample = i;
			}
		}
		n++;
		fails += f;
	}
	fs_mc_binomial_interval(fails, n, &g->p);
	g->passed = !(g->p.wilson_hi > a->max_pfail) && !(g->margin < a->min_margin);
	if (!isnan(a->max_pfail) && !n)
		g->passed = false;
}

static void print_gate(const mc_args *a, const fs_config *cfg, const mc_gate *g)
{
	if (!isnan(a->max_pfail))
		printf("gate: P(fail) %.4f (%zu/%zu), Wilson 95 %% [%.4f, %.4f]: upper "
		       "%s --max-pfail %g: %s\n", g->p.p, g->p.fails, g->p.n,
		       g->p.wilson_lo, g->p.wilson_hi,
		       g->p.wilson_hi > a->max_pfail ? ">" : "<=", a->max_pfail,
		       g->p.wilson_hi > a->max_pfail || !g->p.n ? "FAILED" : "passed");
	if (!isnan(a->min_margin)) {
		char label[160] = "no check";
		if (g->margin_check >= 0)
			check_label(&cfg->checks[g->margin_check], label, sizeof label);
		printf("gate: smallest margin %.4g of the limit (%s, sample %zu) %s "
		       "--min-margin %g: %s\n", g->margin, label, g->margin_sample,
		       g->margin < a->min_margin ? "<" : ">=", a->min_margin,
		       g->margin < a->min_margin ? "FAILED" : "passed");
	}
}

static void json_gate(json_writer *w, const mc_args *a, const fs_config *cfg,
		      const mc_gate *g)
{
	if (!g->on)
		return;
	json_obj_open(w, "gate");
	if (!isnan(a->max_pfail)) {
		json_num(w, "max_pfail", a->max_pfail);
		json_prob(w, &g->p);
	}
	if (!isnan(a->min_margin)) {
		json_num(w, "min_margin", a->min_margin);
		json_num(w, "margin", g->margin);
		if (g->margin_check >= 0) {
			char label[160];
			check_label(&cfg->checks[g->margin_check], label, sizeof label);
			json_str(w, "margin_check", label);
			json_int(w, "margin_sample", (long)g->margin_sample);
		}
	}
	json_bool(w, "passed", g->passed);
	json_obj_close(w);
}

static void write_json(FILE *fp, const fs_mc *mc, const fs_config *cfg,
		       const char *preset, const mc_args *a, const mc_gate *g)
{
	const fs_unc_spec *u = &cfg->uncertainty;
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", preset);
	json_int(&w, "samples", (long)fs_mc_n_samples(mc));
	json_int(&w, "seed", (long)u->seed);
	json_str(&w, "scheme", fs_unc_scheme_name(u->scheme));
	json_int(&w, "finished", (long)fs_mc_n_done(mc));
	json_int(&w, "failed_runs", (long)fs_mc_n_failed(mc));
	json_str(&w, "quantile_definition", "Hyndman-Fan type 7");
	json_str(&w, "interval", "Wilson score 95 % (and Clopper-Pearson 95 %)");
	json_str(&w, "influence", "Spearman rank correlation, 95 % Fisher-z interval");
	json_params(&w, mc);
	json_arr_open(&w, "metrics");
	for (int m = 0; m < fs_mc_n_metrics(mc); m++)
		json_metric(&w, mc, m);
	json_arr_close(&w);
	json_arr_open(&w, "checks");
	fs_mc_prob p;
	fs_error err;
	for (int k = 0; k < cfg->n_checks; k++) {
		char label[160];
		check_label(&cfg->checks[k], label, sizeof label);
		fs_mc_check_prob(mc, k, &p, &err);
		json_obj_open(&w, NULL);
		json_str(&w, "check", label);
		json_prob(&w, &p);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	if (cfg->n_checks) {
		fs_mc_check_prob(mc, -1, &p, &err);
		json_obj_open(&w, "any_check");
		json_prob(&w, &p);
		json_obj_close(&w);
	}
	json_gate(&w, a, cfg, g);
	json_obj_close(&w);
	json_end(&w);
}

static void print_report(const fs_mc *mc, const fs_config *cfg, const char *preset)
{
	const fs_unc_spec *u = &cfg->uncertainty;
	printf("mc %s: %zu samples (%s, seed %lu): %zu finished, %zu failed runs\n",
	       preset, fs_mc_n_samples(mc), fs_unc_scheme_name(u->scheme), u->seed,
	       fs_mc_n_done(mc), fs_mc_n_failed(mc));
	printf("parameters:\n");
	for (int p = 0; p < fs_mc_n_params(mc); p++) {
		const fs_unc_dist *d = fs_mc_dist(mc, p);
		printf("  %-28s %-11s centre %-12.6g sigma %-12.6g", fs_mc_param_path(mc, p),
		       fs_unc_dist_name(d->dist), d->centre, d->sigma);
		if (isfinite(d->lo) || isfinite(d->hi))
			printf(" [%g, %g]", d->lo, d->hi);
		putchar('\n');
	}
	printf("metrics:%21s %12s %12s %12s %12s %12s\n", "mean", "sd", "5 %", "50 %",
	       "95 %", "99 %");
	fs_error err;
	for (int m = 0; m < fs_mc_n_metrics(mc); m++) {
		fs_mc_stats st;
		fs_mc_metric_stats(mc, m, &st, &err);
		printf("  %-18s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n",
		       fs_mc_metric_name(mc, m), st.mean, st.sd, st.q[0], st.q[1],
		       st.q[2], st.q[3]);
	}
	if (cfg->n_checks)
		printf("checks: P(fail) with its 95 %% Wilson interval [Clopper-Pearson]\n");
	for (int k = -1 + (cfg->n_checks < 2); k < cfg->n_checks && cfg->n_checks; k++) {
		char label[160] = "any check";
		fs_mc_prob p;
		if (k >= 0)
			check_label(&cfg->checks[k], label, sizeof label);
		fs_mc_check_prob(mc, k, &p, &err);
		printf("  %-28s %8.4f  %zu/%zu  [%.4f, %.4f]  [%.4f, %.4f]\n", label, p.p,
		       p.fails, p.n, p.wilson_lo, p.wilson_hi, p.cp_lo, p.cp_hi);
	}
	printf("influence: Spearman rank correlation (95 %% interval), largest first\n");
	for (int m = 0; m < fs_mc_n_metrics(mc); m++) {
		fs_mc_influence inf[FS_UNC_MAX_PARAMS];
		fs_mc_rank(mc, m, inf, &err);
		printf("  %s:\n", fs_mc_metric_name(mc, m));
		for (int p = 0; p < fs_mc_n_params(mc); p++)
			printf("    %d. %-28s %+.3f  [%+.3f, %+.3f]\n", p + 1,
			       fs_mc_param_path(mc, inf[p].param), inf[p].rho, inf[p].lo,
			       inf[p].hi);
	}
}

static int outputs(const mc_args *a, const fs_mc *mc, const fs_config *cfg)
{
	mc_gate g;
	gate_eval(a, mc, cfg, &g);
	bool to_stdout = (a->csv && !strcmp(a->csv, "-")) ||
			 (a->json && !strcmp(a->json, "-"));
	if (!to_stdout) {
		print_report(mc, cfg, a->preset);
		print_gate(a, cfg, &g);
	}
	FILE *fp;
	if (a->csv) {
		if (!(fp = cli_open_out(a->csv)))
			return CLI_FAILURE;
		write_csv(fp, mc);
		cli_close_out(fp);
	}
	if (a->json) {
		if (!(fp = cli_open_out(a->json)))
			return CLI_FAILURE;
		write_json(fp, mc, cfg, a->preset, a, &g);
		cli_close_out(fp);
	}
	return g.on && !g.passed ? CLI_CHECK_FAIL : CLI_OK;
}

/* --------------------------------------------------------------- running */

static fs_status make_mc(const mc_args *a, fs_config *cfg, fs_mc **mc,
			 fs_error *err)
{
	fs_unc_spec *u = &cfg->uncertainty;
	if (a->samples)
		u->samples = a->samples;
	if (a->seed >= 0)
		u->seed = (unsigned long)a->seed;
	if (a->scheme && !fs_unc_scheme_parse(a->scheme, &u->scheme))
		return fs_error_set(err, FS_ERR_INPUT, "--scheme %s: expected random, "
				    "lhs or sobol", a->scheme);
	int gated = 0;
	for (int k = 0; k < cfg->n_checks; k++)
		gated += !cfg->checks[k].expect_fail;
	if ((!isnan(a->max_pfail) || !isnan(a->min_margin)) && !gated)
		return fs_error_set(err, FS_ERR_INPUT, "%s: %s: the preset has no "
				    "checks to gate on (expect: fail ones do not "
				    "count)", a->preset, isnan(a->max_pfail)
				    ? "--min-margin" : "--max-pfail");
	const char *names[FS_MC_MAX_METRICS];
	char buf[1024];
	int n = 0;
	if (a->metric_list) {
		snprintf(buf, sizeof buf, "%s", a->metric_list);
		for (char *t = strtok(buf, ","); t && n < FS_MC_MAX_METRICS;
		     t = strtok(NULL, ","))
			names[n++] = t;
	}
	return fs_mc_create(cfg, names, n, mc, err);
}

static cli_mpi_row get_row(void *ud, size_t i, double *v)
{
	const fs_mc *mc = ud;
	for (int m = 0; m < fs_mc_n_metrics(mc); m++)
		v[m] = fs_mc_metric(mc, i, m);
	return (cli_mpi_row){fs_mc_done(mc, i), fs_mc_error(mc, i)};
}

static int put_row(void *ud, size_t i, const double *v, const char *error)
{
	fs_error err;
	return fs_mc_put(ud, i, v, error, &err) ? -1 : 0;
}

/* Runs this rank's block and gathers the others' on rank 0. */
static fs_status run_mc(const mc_args *a, const cli_mpi *mp, fs_mc *mc,
			fs_error *err)
{
	size_t lo, hi;
	cli_mpi_block(mp, fs_mc_n_samples(mc), &lo, &hi);
	fs_status s = fs_mc_set_range(mc, lo, hi, err);
	int threads = a->threads ? a->threads : mp->active ? 1 : 0;
	volatile int *interrupted = cli_sigint_arm();
	if (!s)
		s = fs_mc_run(mc, threads, interrupted,
			      mp->rank == 0 && isatty(STDERR_FILENO) ? progress : NULL,
			      NULL, err);
	cli_sigint_disarm();
	if (cli_mpi_gather(mp, fs_mc_n_samples(mc), fs_mc_n_metrics(mc), get_row,
			   put_row, mc) && !s)
		s = fs_error_set(err, FS_ERR_IO, "MPI: the results could not be gathered");
	return s;
}

static int cmd_mc(int argc, char **argv, const cli_common *co)
{
	mc_args a;
	cli_mpi mp;
	int rc = cli_mpi_init(&mp, &argc, &argv);
	if (rc)
		return rc;
	rc = parse(argc, argv, co, &a);
	fs_config *cfg = rc ? NULL : malloc(sizeof *cfg);
	fs_error err;
	fs_mc *mc = NULL;
	fs_status s = FS_OK;
	if (!rc) {
		s = cfg ? cli_load_preset(a.preset, co, cfg, &err)
			: fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
		if (!s)
			s = make_mc(&a, cfg, &mc, &err);
		if (!s || s == FS_ERR_CANCELLED)
			s = run_mc(&a, &mp, mc, &err);
		if (s == FS_ERR_CANCELLED && mp.rank == 0)
			fprintf(stderr, "\nflightstand mc: %s; writing what finished\n",
				err.msg);
		/* no sample ran: there are no statistics, only the reason */
		if (!s && mp.rank == 0 && !fs_mc_n_done(mc) && fs_mc_n_failed(mc))
			s = fs_error_set(&err, FS_ERR_SOLVER, "mc %s: all %zu samples "
					 "failed to run (first: %s)", a.preset,
					 fs_mc_n_failed(mc), fs_mc_first_error(mc));
		if ((!s || s == FS_ERR_CANCELLED) && mp.rank == 0)
			rc = outputs(&a, mc, cfg);
		if (s == FS_ERR_CANCELLED && !rc)
			rc = CLI_INTERRUPTED;
		if (s && s != FS_ERR_CANCELLED)
			rc = mp.rank == 0 ? cli_fail(s, err.msg) : CLI_FAILURE;
	}
	cli_mpi_bcast_int(&mp, &rc);
	fs_mc_free(&mc);
	free(cfg);
	cli_mpi_finalize(&mp);
	return rc;
}

const cli_cmd cli_cmd_mc = {
	"mc", cmd_mc, "PRESET",
	"Monte Carlo over the preset's uncertainty: statistics, P(fail) per "
	"check, influence ranking (mpirun -n N splits it)",
	mc_options, CLI_O_SET | CLI_O_MODE | CLI_O_MOTOR | CLI_O_INTEGRATOR | CLI_O_THREADS | CLI_O_CSV |
	CLI_O_JSON, CLI_C_USAGE_IN_ERRORS
};
