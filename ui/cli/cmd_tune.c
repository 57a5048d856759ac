/*
 * cmd_tune.c - `flightstand tune`: NLopt search of preset fields for the
 * balance that minimises a run metric; prints the optimum, the objective,
 * the evaluations and NLopt's stopping reason; JSON with the history;
 * --write saves the tuned values into a preset.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "model/preset.h"
#include "engines/tune.h"
#include "engines/uncertainty.h"

typedef struct {
	const char *preset, *vary, *objective, *json, *write, *robust, *scheme;
	long samples;
	double seed; /* < 0: the preset's */
	const char *bounds[FS_TUNE_MAX_VARS];
	int n_bounds;
	fs_tune_opts opts;
} tune_args;

extern const cli_cmd cli_cmd_tune;

static int usage_error(const char *what)
{
	return cli_usage_error(&cli_cmd_tune, what);
}

static int parse_opt(tune_args *a, const char *o, const char *v)
{
	char *end;
	if (!strcmp(o, "--bounds") && a->n_bounds < FS_TUNE_MAX_VARS)
		a->bounds[a->n_bounds++] = v;
	else if (!strcmp(o, "--robust")) {
		a->robust = v;
		if (!fs_tune_robust_parse(v, &a->opts))
			return usage_error("--robust: q5..q99 (a quantile in percent), "
					   "mean or pfail");
	} else if (!strcmp(o, "--samples")) {
		a->samples = strtol(v, &end, 10);
		if (*end || a->samples < 2 || a->samples > 10000000)
			return usage_error("--samples: a whole number from 2 to 10000000");
	} else if (!strcmp(o, "--seed")) {
		a->seed = strtod(v, &end);
		if (*end || !(a->seed >= 0) || a->seed > 4294967295.0 ||
		    a->seed != floor(a->seed))
			return usage_error("--seed: a whole number from 0 to 4294967295");
	}
	else if (!strcmp(o, "--algorithm")) {
		if (!fs_tune_alg_parse(v, &a->opts.algorithm))
			return usage_error("--algorithm: one of bobyqa, cobyla, direct-l, crs2");
	} else if (!strcmp(o, "--max-evals")) {
		long n = strtol(v, &end, 10);
		if (*end || n < 1 || n > 1000000)
			return usage_error("--max-evals: a whole number >= 1");
		a->opts.max_evals = (int)n;
	} else if (!strcmp(o, "--xtol")) {
		a->opts.xtol_rel = strtod(v, &end);
		if (*end || !(a->opts.xtol_rel > 0))
			return usage_error("--xtol: a positive number");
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

static const cli_opt tune_options[] = {
	{ .name = "--vary", .type = CLI_T_STRING, .flags = CLI_F_REQUIRED,
	  .target = CLI_AT(tune_args, vary, const char *), .arg = "PATH[,PATH...]",
	  .help = "the preset fields to adjust" },
	{ .name = "--objective", .type = CLI_T_STRING, .flags = CLI_F_REQUIRED,
	  .target = CLI_AT(tune_args, objective, const char *), .arg = "METRIC",
	  .help = "the run metric to minimise" },
	{ .name = "--bounds", .type = CLI_T_CALLBACK, .cb = opt_cb, .arg = "PATH=LO:HI",
	  .flags = CLI_F_REQUIRED | CLI_F_REPEAT,
	  .help = "the range of a varied field (one per field)" },
	CLI_CALLBACK("--algorithm", "A", opt_cb, "bobyqa (default), cobyla, "
		     "direct-l or crs2"),
	CLI_CALLBACK("--max-evals", "N", opt_cb, "stop after N runs"),
	CLI_CALLBACK("--xtol", "X", opt_cb, "relative tolerance on the fields"),
	CLI_STRING("--write", tune_args, write, "PRESET", "save the preset with the "
		   "tuned values"),
	CLI_CALLBACK("--robust", "qNN|mean|pfail", opt_cb, "minimise the NN % "
		     "quantile, the mean or P(any check fails) over the preset's "
		     "uncertainty: samples (the same samples at every evaluation), "
		     "reported beside the nominal optimum"),
	CLI_CALLBACK("--samples", "N", opt_cb, "with --robust: the samples "
		     "(default: uncertainty.samples)"),
	CLI_CALLBACK("--seed", "S", opt_cb, "with --robust: the seed (default: "
		     "uncertainty.seed)"),
	CLI_STRING("--scheme", tune_args, scheme, "random|lhs|sobol", "with --robust: "
		   "the sampling scheme"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, tune_args *a)
{
	memset(a, 0, sizeof *a);
	a->json = co->json;
	a->seed = -1;
	fs_tune_opts_default(&a->opts);
	a->opts.threads = co->threads;
	cli_list ops;
	int rc = cli_parse(&cli_cmd_tune, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return usage_error("more than one PRESET");
	a->preset = ops.n ? ops.v[0] : NULL;
	if (!a->preset || !a->vary || !a->objective)
		return usage_error("give PRESET, --vary and --objective");
	return CLI_OK;
}

/* --vary a,b and --bounds a=LO:HI into vars, starts from the preset. */
static fs_status make_vars(const tune_args *a, const fs_config *cfg,
			   fs_tune_var *v, int *n, fs_error *err)
{
	char list[1024];
	snprintf(list, sizeof list, "%s", a->vary);
	*n = 0;
	for (char *tok = strtok(list, ","); tok; tok = strtok(NULL, ",")) {
		if (*n >= FS_TUNE_MAX_VARS)
			return fs_error_set(err, FS_ERR_INPUT, "--vary: at most %d fields",
					    FS_TUNE_MAX_VARS);
		fs_tune_var *x = &v[(*n)++];
		snprintf(x->path, sizeof x->path, "%s", tok);
		fs_status s = fs_preset_get(cfg, x->path, &x->start, err);
		if (s)
			return s;
		bool found = false;
		for (int b = 0; b < a->n_bounds && !found; b++) {
			size_t l = strlen(x->path);
			if (!strncmp(a->bounds[b], x->path, l) && a->bounds[b][l] == '=') {
				char *end;
				x->lo = strtod(a->bounds[b] + l + 1, &end);
				found = *end == ':' && (x->hi = strtod(end + 1, &end), !*end);
				if (!found)
					return fs_error_set(err, FS_ERR_INPUT,
						"--bounds %s: expected PATH=LO:HI", a->bounds[b]);
			}
		}
		if (!found)
			return fs_error_set(err, FS_ERR_INPUT,
				"--vary %s: give its range with --bounds %s=LO:HI",
				x->path, x->path);
	}
	return FS_OK;
}

/* The robust study beside the nominal one (--robust). */
typedef struct {
	bool on;
	fs_tune_result nominal;        /* the plain tune                    */
	double nominal_robust;         /* robust statistic at its optimum   */
	double robust_nominal;         /* nominal metric at the robust one  */
	char statistic[32];
} robust_study;

static void report(const tune_args *a, const fs_config *cfg, const fs_tune_var *v,
		   int n, const fs_tune_result *r, const robust_study *rs)
{
	if (a->json && !strcmp(a->json, "-"))
		return;
	if (!rs->on) {
		printf("tune %s: minimise %s with %s\n", a->preset, a->objective,
		       fs_tune_alg_name(a->opts.algorithm));
		for (int i = 0; i < n; i++)
			printf("  %-20s = %.10g  (bounds %g .. %g, started at %g)%s\n",
			       v[i].path, r->x_opt[i], v[i].lo, v[i].hi, v[i].start,
			       r->at_bound[i] < 0 ? "  AT LOWER BOUND"
			       : r->at_bound[i] > 0 ? "  AT UPPER BOUND" : "");
		printf("  %-20s = %.6g\n", a->objective, r->objective);
		printf("  %d evaluations; %s\n", r->evaluations, r->reason);
		if (r->n_at_bound)
			printf("  at bound: the best point is on a bound, not a minimum "
			       "inside them; widen the bounds to find it\n");
		return;
	}
	const fs_unc_spec *u = &cfg->uncertainty;
	printf("tune %s: minimise %s of %s over %ld samples (%s, seed %lu; the same "
	       "samples at every evaluation) with %s\n", a->preset, rs->statistic,
	       a->objective, u->samples, fs_unc_scheme_name(u->scheme), u->seed,
	       fs_tune_alg_name(a->opts.algorithm));
	printf("  %-24s %16s %16s\n", "", "nominal optimum", "robust optimum");
	for (int i = 0; i < n; i++)
		printf("  %-24s %16.10g %16.10g\n", v[i].path, rs->nominal.x_opt[i],
		       r->x_opt[i]);
	char label[64];
	snprintf(label, sizeof label, "%s (nominal run)", a->objective);
	printf("  %-24s %16.6g %16.6g\n", label, rs->nominal.objective,
	       rs->robust_nominal);
	snprintf(label, sizeof label, "%s of %s", rs->statistic, a->objective);
	printf("  %-24s %16.6g %16.6g\n", label, rs->nominal_robust, r->objective);
	printf("  %d + %d evaluations; %s\n", rs->nominal.evaluations, r->evaluations,
	       r->reason);
}

static void json_optimum(json_writer *w, const char *key, const fs_tune_var *v,
			 int n, const double *x)
{
	json_obj_open(w, key);
	for (int i = 0; i < n; i++)
		json_num(w, v[i].path, x[i]);
	json_obj_close(w);
}

static void json_robust(json_writer *w, const fs_config *cfg, const fs_tune_var *v,
			int n, const fs_tune_result *r, const robust_study *rs)
{
	const fs_unc_spec *u = &cfg->uncertainty;
	json_obj_open(w, "robust");
	json_str(w, "statistic", rs->statistic);
	json_int(w, "samples", u->samples);
	json_int(w, "seed", (long)u->seed);
	json_str(w, "scheme", fs_unc_scheme_name(u->scheme));
	json_optimum(w, "optimum", v, n, r->x_opt);
	json_num(w, "statistic_value", r->objective);
	json_num(w, "nominal_value", rs->robust_nominal);
	json_obj_close(w);
	json_obj_open(w, "nominal");
	json_optimum(w, "optimum", v, n, rs->nominal.x_opt);
	json_num(w, "statistic_value", rs->nominal_robust);
	json_num(w, "nominal_value", rs->nominal.objective);
	json_int(w, "evaluations", rs->nominal.evaluations);
	json_obj_close(w);
}

static int write_json(const tune_args *a, const fs_config *cfg, const fs_tune_var *v,
		      int n, const fs_tune_result *r, const robust_study *rs)
{
	FILE *fp = cli_open_out(a->json);
	if (!fp)
		return CLI_FAILURE;
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", a->preset);
	json_str(&w, "algorithm", fs_tune_alg_name(a->opts.algorithm));
	json_str(&w, "objective_metric", a->objective);
	json_optimum(&w, "optimum", v, n, r->x_opt);
	json_num(&w, "objective", r->objective);
	json_int(&w, "evaluations", r->evaluations);
	json_str(&w, "reason", r->reason);
	json_bool(&w, "at_bound", r->n_at_bound > 0);
	json_arr_open(&w, "at_bound_vars");
	for (int i = 0; i < n; i++)
		if (r->at_bound[i])
			json_str(&w, NULL, v[i].path);
	json_arr_close(&w);
	if (rs->on)
		json_robust(&w, cfg, v, n, r, rs);
	json_arr_open(&w, "history");
	for (size_t k = 0; k < r->n_history; k++) {
		json_obj_open(&w, NULL);
		json_optimum(&w, "x", v, n, r->history[k].x);
		json_num(&w, "objective", r->history[k].objective);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_close(&w);
	json_end(&w);
	return cli_close_out(fp);
}

/* The objective o of cfg with the variables at x. */
static fs_status objective_at(const fs_config *cfg, const fs_tune_var *v, int n,
			      const double *x, const char *metric,
			      const fs_tune_opts *o, volatile const int *cancel,
			      double *f, fs_error *err)
{
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	*c = *cfg;
	fs_status s = FS_OK;
	for (int i = 0; !s && i < n; i++) {
		char buf[FS_TUNE_PATH_MAX + 40];
		snprintf(buf, sizeof buf, "%s=%.17g", v[i].path, x[i]);
		s = fs_preset_set(c, buf, err);
	}
	if (!s)
		s = fs_preset_finish(c, err);
	if (!s)
		s = fs_tune_objective(c, metric, o, cancel, f, err);
	free(c);
	return s;
}

/* --robust: the nominal tune first, then the robust one, each optimum
 * evaluated by the other's objective. */
static fs_status tune_robust(const tune_args *a, const fs_config *cfg,
			     const fs_tune_var *v, int n, volatile const int *stop,
			     fs_tune_result *r, robust_study *rs, fs_error *err)
{
	fs_tune_opts nom = a->opts;
	nom.robust = FS_TUNE_NOMINAL;
	rs->on = true;
	if (a->opts.robust == FS_TUNE_QUANTILE)
		snprintf(rs->statistic, sizeof rs->statistic, "q%g",
			 a->opts.quantile_level * 100);
	else
		snprintf(rs->statistic, sizeof rs->statistic, "%s",
			 a->opts.robust == FS_TUNE_MEAN ? "mean" : "pfail");
	fs_status s = fs_tune_run(cfg, v, n, a->objective, &nom, stop, &rs->nominal, err);
	if (!s)
		s = fs_tune_run(cfg, v, n, a->objective, &a->opts, stop, r, err);
	if (!s)
		s = objective_at(cfg, v, n, rs->nominal.x_opt, a->objective, &a->opts,
				 stop, &rs->nominal_robust, err);
	if (!s)
		s = objective_at(cfg, v, n, r->x_opt, a->objective, &nom, stop,
				 &rs->robust_nominal, err);
	return s;
}

static fs_status apply_sampling(const tune_args *a, fs_config *cfg, fs_error *err)
{
	fs_unc_spec *u = &cfg->uncertainty;
	if (a->samples)
		u->samples = a->samples;
	if (a->seed >= 0)
		u->seed = (unsigned long)a->seed;
	if (a->scheme && !fs_unc_scheme_parse(a->scheme, &u->scheme))
		return fs_error_set(err, FS_ERR_INPUT, "--scheme %s: expected random, "
				    "lhs or sobol", a->scheme);
	return FS_OK;
}

static int cmd_tune(int argc, char **argv, const cli_common *co)
{
	tune_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_tune_var v[FS_TUNE_MAX_VARS];
	int n = 0;
	fs_tune_result r = {0};
	robust_study rs = {0};
	fs_status s = cfg ? cli_load_preset(a.preset, co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = make_vars(&a, cfg, v, &n, &err);
	if (!s)
		s = apply_sampling(&a, cfg, &err);
	if (!s) {
		volatile int *interrupted = cli_sigint_arm();
		s = a.robust && a.opts.robust != FS_TUNE_NOMINAL
		    ? tune_robust(&a, cfg, v, n, interrupted, &r, &rs, &err)
		    : fs_tune_run(cfg, v, n, a.objective, &a.opts, interrupted, &r, &err);
		cli_sigint_disarm();
	}
	if (!s || (s == FS_ERR_CANCELLED && r.evaluations && !rs.on)) {
		report(&a, cfg, v, n, &r, &rs);
		rc = a.json ? write_json(&a, cfg, v, n, &r, &rs) : CLI_OK;
		if (!rc && a.write) {
			const char *paths[FS_TUNE_MAX_VARS];
			for (int i = 0; i < n; i++)
				paths[i] = v[i].path;
			fs_status w = fs_preset_write_values(a.preset, a.write, paths,
							     r.x_opt, n, &err);
			rc = w ? cli_fail(w, err.msg) : rc;
		}
		if (s == FS_ERR_CANCELLED && !rc)
			rc = CLI_INTERRUPTED;
	} else {
		rc = cli_fail(s, err.msg);
	}
	fs_tune_result_clear(&r);
	fs_tune_result_clear(&rs.nominal);
	free(cfg);
	return rc;
}

const cli_cmd cli_cmd_tune = {
	"tune", cmd_tune,
	"PRESET {--vary} {--objective} {--bounds}... [{--robust} [{--samples}] "
	"[{--seed}] [{--scheme}]]",
	"NLopt search for the balance that minimises a run metric",
	tune_options, CLI_O_SET | CLI_O_MODE | CLI_O_MOTOR | CLI_O_INTEGRATOR | CLI_O_THREADS |
	CLI_O_JSON, CLI_C_USAGE_IN_ERRORS
};
