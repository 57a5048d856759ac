/*
 * tune.c - the tuning loop of tune.h over NLopt.
 */
#include "engines/tune.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/field.h"
#include "base/nloptdl.h"
#include "engines/mc.h"
#include "sim/run.h"

static const char *const alg_names[] = {"bobyqa", "cobyla", "direct-l", "crs2"};

void fs_tune_opts_default(fs_tune_opts *o)
{
	o->algorithm = FS_TUNE_BOBYQA;
	o->xtol_rel = 1e-6;
	o->ftol_abs = 0;
	o->max_evals = 200;
	o->robust = FS_TUNE_NOMINAL;
	o->quantile_level = 0.95;
	o->threads = 0;
}

bool fs_tune_robust_parse(const char *s, fs_tune_opts *o)
{
	char *end;
	if (!strcmp(s, "nominal") || !strcmp(s, "mean") || !strcmp(s, "pfail")) {
		o->robust = s[0] == 'n' ? FS_TUNE_NOMINAL : s[0] == 'm' ? FS_TUNE_MEAN
			    : FS_TUNE_PFAIL;
		return true;
	}
	if (s[0] != 'q')
		return false;
	double pct = strtod(s + 1, &end);
	if (end == s + 1 || *end || !(pct > 0 && pct < 100))
		return false;
	o->robust = FS_TUNE_QUANTILE;
	o->quantile_level = pct / 100;
	return true;
}

static const char *first_error(const fs_mc *mc)
{
	for (size_t i = 0; i < fs_mc_n_samples(mc); i++)
		if (fs_mc_error(mc, i))
			return fs_mc_error(mc, i);
	return "";
}

/* The statistic o->robust of metric over cfg's uncertainty samples. */
static fs_status robust_value(const fs_config *cfg, const char *metric,
			      const fs_tune_opts *o, volatile const int *cancel,
			      double *f, fs_error *err)
{
	fs_mc *mc = NULL;
	fs_status s = fs_mc_create(cfg, &metric, 1, &mc, err);
	if (!s)
		s = fs_mc_run(mc, o->threads, cancel, NULL, NULL, err);
	if (!s && o->robust == FS_TUNE_QUANTILE) {
		*f = fs_mc_quantile(mc, 0, o->quantile_level);
	} else if (!s && o->robust == FS_TUNE_MEAN) {
		fs_mc_stats st;
		s = fs_mc_metric_stats(mc, 0, &st, err);
		*f = st.mean;
	} else if (!s) {
		fs_mc_prob p = {0};
		s = cfg->n_checks ? fs_mc_check_prob(mc, -1, &p, err)
		    : fs_error_set(err, FS_ERR_INPUT, "--robust pfail: the preset "
				   "has no checks");
		*f = p.p;
	}
	if (!s && fs_mc_n_failed(mc))
		s = fs_error_set(err, FS_ERR_SOLVER, "robust objective: %zu of %zu "
				 "samples failed to run (first: %s)", fs_mc_n_failed(mc),
				 fs_mc_n_samples(mc), first_error(mc));
	fs_mc_free(&mc);
	return s;
}

static fs_status nominal_value(const fs_config *cfg, const char *metric,
			       volatile const int *cancel, double *f, fs_error *err)
{
	fs_run *r = NULL;
	fs_summary sum;
	fs_status s = fs_run_create_keep(cfg, cfg->run.mode, FS_RUN_KEEP_SUMMARY, &r, err);
	if (!s)
		s = fs_run_all(r, cancel, err);
	if (!s) {
		fs_run_summary(r, &sum);
		fs_summary_metric(&sum, metric, f);
	}
	fs_run_free(&r);
	return s;
}

fs_status fs_tune_objective(const fs_config *cfg, const char *metric,
			    const fs_tune_opts *o, volatile const int *cancel,
			    double *value, fs_error *err)
{
	fs_summary dummy = {0};
	double x;
	if (!fs_summary_metric(&dummy, metric, &x))
		return fs_error_set(err, FS_ERR_INPUT, "--objective %s: unknown metric "
				    "(one of: %s)", metric, fs_summary_metric_names());
	*value = HUGE_VAL;
	return o->robust == FS_TUNE_NOMINAL ? nominal_value(cfg, metric, cancel, value, err)
	       : robust_value(cfg, metric, o, cancel, value, err);
}

bool fs_tune_alg_parse(const char *s, fs_tune_alg *out)
{
	for (int i = 0; i < 4; i++)
		if (!strcmp(s, alg_names[i])) {
			*out = (fs_tune_alg)i;
			return true;
		}
	return false;
}

const char *fs_tune_alg_name(fs_tune_alg a)
{
	return (unsigned)a < 4 ? alg_names[a] : "?";
}

typedef struct {
	const fs_config *base;
	const fs_tune_var *vars;
	int n;
	const char *objective;
	const fs_tune_opts *opts;
	volatile const int *cancel;
	nlopt_opt opt;
	fs_config *work;
	fs_tune_result *res;
	size_t cap;
	fs_status status;
	fs_error *err;
	fs_field_target targets[FS_TUNE_MAX_VARS]; /* each variable's fields */
} tune_ctx;

static fs_status evaluate(tune_ctx *c, const double *x, double *f)
{
	*c->work = *c->base;
	fs_status s = FS_OK;
	for (int i = 0; !s && i < c->n; i++)
		s = fs_field_target_set(c->work, &c->targets[i], x[i], c->err);
	if (!s)
		s = fs_config_finish(c->work, c->err);
	if (!s)
		s = fs_tune_objective(c->work, c->objective, c->opts, c->cancel, f,
				      c->err);
	return s;
}

static fs_status record(tune_ctx *c, const double *x, double f)
{
	fs_tune_result *r = c->res;
	if (r->n_history == c->cap) {
		size_t cap = c->cap ? 2 * c->cap : 64;
		fs_tune_eval *h = realloc(r->history, cap * sizeof *h);
		if (!h)
			return fs_error_set(c->err, FS_ERR_NOMEM, "out of memory");
		r->history = h;
		c->cap = cap;
	}
	fs_tune_eval *e = &r->history[r->n_history++];
	memset(e, 0, sizeof *e);
	memcpy(e->x, x, sizeof(double) * (size_t)c->n);
	e->objective = f;
	if (r->evaluations == 0 || f < r->objective) {
		r->objective = f;
		memcpy(r->x_opt, x, sizeof(double) * (size_t)c->n);
	}
	r->evaluations++;
	return FS_OK;
}

static double objective_fn(unsigned n, const double *x, double *grad, void *ud)
{
	(void)n, (void)grad;
	tune_ctx *c = ud;
	double f = HUGE_VAL;
	fs_status s = evaluate(c, x, &f);
	if (!s)
		s = record(c, x, f);
	if (s || (c->cancel && *c->cancel)) {
		c->status = s ? s : FS_ERR_CANCELLED;
		nlopt_force_stop(c->opt);
	}
	return f;
}

static const char *reason_text(nlopt_result r)
{
	switch (r) {
	case NLOPT_SUCCESS: return "success";
	case NLOPT_STOPVAL_REACHED: return "objective reached the stop value";
	case NLOPT_FTOL_REACHED: return "objective tolerance reached";
	case NLOPT_XTOL_REACHED: return "variable tolerance reached";
	case NLOPT_MAXEVAL_REACHED: return "evaluation limit reached";
	case NLOPT_MAXTIME_REACHED: return "time limit reached";
	case NLOPT_FAILURE: return "NLopt failure";
	case NLOPT_INVALID_ARGS: return "invalid arguments";
	case NLOPT_OUT_OF_MEMORY: return "out of memory";
	case NLOPT_ROUNDOFF_LIMITED: return "round-off limited";
	case NLOPT_FORCED_STOP: return "stopped";
	default: return "unknown";
	}
}

static fs_status check_args(const fs_tune_var *v, int n, const char *objective,
			    fs_error *err)
{
	const fs_metric_info *mi = fs_metric_find(objective);
	if (n < 1 || n > FS_TUNE_MAX_VARS)
		return fs_error_set(err, FS_ERR_INPUT, "tune: vary 1 to %d fields",
				    FS_TUNE_MAX_VARS);
	if (!mi || !mi->from_summary)
		return fs_error_set(err, FS_ERR_INPUT,
			"--objective %s: unknown metric (one of: %s)", objective,
			fs_summary_metric_names());
	for (int i = 0; i < n; i++)
		if (!(v[i].lo < v[i].hi) || !isfinite(v[i].lo) || !isfinite(v[i].hi))
			return fs_error_set(err, FS_ERR_INPUT,
				"--bounds %s=%g:%g: need finite LO < HI", v[i].path,
				v[i].lo, v[i].hi);
	return FS_OK;
}

static const nlopt_algorithm nlopt_algs[] = {NLOPT_LN_BOBYQA, NLOPT_LN_COBYLA,
					      NLOPT_GN_DIRECT_L, NLOPT_GN_CRS2_LM};

fs_status fs_tune_run(const fs_config *base, const fs_tune_var *vars, int n,
		      const char *objective, const fs_tune_opts *opts,
		      volatile const int *cancel, fs_tune_result *out,
		      fs_error *err)
{
	memset(out, 0, sizeof *out);
	fs_status s = check_args(vars, n, objective, err);
	if (s)
		return s;
	for (int i = 0; !s && opts->robust != FS_TUNE_NOMINAL && i < n; i++)
		for (int k = 0; k < base->uncertainty.n_params; k++)
			if (!strcmp(vars[i].path, base->uncertainty.params[k].path))
				return fs_error_set(err, FS_ERR_INPUT, "--vary %s: the "
					"field is also uncertain (uncertainty.params); "
					"tune a field you set, not one you draw",
					vars[i].path);
	if (opts->robust != FS_TUNE_NOMINAL && base->uncertainty.n_params < 1)
		return fs_error_set(err, FS_ERR_INPUT, "--robust: %s has no "
				    "uncertainty: section", base->path);
	tune_ctx c = {base, vars, n, objective, opts, cancel, NULL,
		      malloc(sizeof(fs_config)), out, 0, FS_OK, err, {{0}}};
	for (int i = 0; !s && i < n; i++)
		s = fs_field_target_resolve(base, vars[i].path, &c.targets[i], err);
	if (s) {
		free(c.work);
		return s;
	}
	const char *no_nlopt = fs_nlopt_unavailable();
	if (no_nlopt) {
		free(c.work);
		return fs_error_set(err, FS_ERR_SOLVER, "tune: %s", no_nlopt);
	}
	c.opt = nlopt_create(nlopt_algs[opts->algorithm], (unsigned)n);
	if (!c.work || !c.opt) {
		free(c.work);
		nlopt_destroy(c.opt);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	double lo[FS_TUNE_MAX_VARS], hi[FS_TUNE_MAX_VARS], x[FS_TUNE_MAX_VARS],
	       step[FS_TUNE_MAX_VARS];
	for (int i = 0; i < n; i++) {
		lo[i] = vars[i].lo;
		hi[i] = vars[i].hi;
		x[i] = fmin(fmax(vars[i].start, lo[i]), hi[i]);
		step[i] = (hi[i] - lo[i]) / 4;
	}
	nlopt_set_lower_bounds(c.opt, lo);
	nlopt_set_upper_bounds(c.opt, hi);
	nlopt_set_min_objective(c.opt, objective_fn, &c);
	nlopt_set_xtol_rel(c.opt, opts->xtol_rel);
	if (opts->ftol_abs > 0)
		nlopt_set_ftol_abs(c.opt, opts->ftol_abs);
	nlopt_set_maxeval(c.opt, opts->max_evals);
	nlopt_set_initial_step(c.opt, step);
	double f;
	nlopt_result rc = nlopt_optimize(c.opt, x, &f);
	out->n_vars = n;
	for (int i = 0; i < n; i++) {
		double tol = FS_TUNE_BOUND_REL * (hi[i] - lo[i]);
		out->at_bound[i] = out->x_opt[i] <= lo[i] + tol ? -1
				   : out->x_opt[i] >= hi[i] - tol ? 1 : 0;
		out->n_at_bound += out->at_bound[i] != 0;
	}
	out->reason = c.status ? (c.status == FS_ERR_CANCELLED ? "cancelled" : "failed")
		      : reason_text(rc);
	nlopt_destroy(c.opt);
	free(c.work);
	if (c.status)
		return c.status == FS_ERR_CANCELLED
		       ? fs_error_set(err, FS_ERR_CANCELLED, "tune cancelled after %d "
				      "evaluations", out->evaluations)
		       : c.status;
	if (rc < 0 && out->evaluations == 0)
		return fs_error_set(err, FS_ERR_SOLVER, "NLopt: %s", reason_text(rc));
	return FS_OK;
}

void fs_tune_result_clear(fs_tune_result *r)
{
	free(r->history);
	memset(r, 0, sizeof *r);
}
