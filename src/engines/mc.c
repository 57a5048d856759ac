/*
 * mc.c - threaded Monte Carlo tolerance studies and their statistics
 * (mc.h).
 */
#include "engines/mc.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model/field.h"
#include "sim/run.h"

#define MAX_THREADS 256
#define CONFIDENCE 0.95

const double fs_mc_quantile_levels[FS_MC_N_QUANTILES] = {0.05, 0.50, 0.95, 0.99};

static const char *const default_metrics[] = {"x0_pp", "x0_final_abs",
					      "drift_amplitude", "T_ind_err_rel"};

struct fs_mc {
	fs_config base;
	fs_unc_sampler *smp;
	int n_params, n_metrics;
	fs_field_target targets[FS_UNC_MAX_PARAMS]; /* each parameter's field */
	char metrics[FS_MC_MAX_METRICS][FS_NAME_MAX];
	int check_metric[FS_MAX_CHECKS]; /* metric index of each check      */
	size_t n, lo, hi;
	double *params;   /* n x n_params                                   */
	double *values;   /* n x n_metrics                                  */
	bool *done;
	char **errors;
	/* work distribution */
	pthread_mutex_t lock;
	size_t next, n_run;
	volatile const int *cancel;
	fs_mc_progress_fn progress;
	void *ud;
};

static fs_status add_metric(fs_mc *mc, const char *name, fs_error *err)
{
	fs_summary dummy = {0};
	double v;
	if (!fs_summary_metric(&dummy, name, &v))
		return fs_error_set(err, FS_ERR_INPUT, "--metric %s: unknown metric "
				    "(one of: %s)", name, fs_summary_metric_names());
	if (fs_mc_metric_index(mc, name) >= 0)
		return FS_OK;
	if (mc->n_metrics >= FS_MC_MAX_METRICS)
		return fs_error_set(err, FS_ERR_INPUT, "mc: at most %d metrics",
				    FS_MC_MAX_METRICS);
	snprintf(mc->metrics[mc->n_metrics++], FS_NAME_MAX, "%s", name);
	return FS_OK;
}

static fs_status init_metrics(fs_mc *mc, const char *const *m, int n,
			      fs_error *err)
{
	const fs_unc_spec *u = &mc->base.uncertainty;
	fs_status s = FS_OK;
	for (int i = 0; !s && i < n; i++)
		s = add_metric(mc, m[i], err);
	for (int i = 0; !s && !n && i < u->n_metrics; i++)
		s = add_metric(mc, u->metrics[i], err);
	for (int i = 0; !s && !n && !u->n_metrics && i < 4; i++)
		s = add_metric(mc, default_metrics[i], err);
	for (int k = 0; !s && k < mc->base.n_checks; k++) {
		s = add_metric(mc, mc->base.checks[k].metric, err);
		mc->check_metric[k] = fs_mc_metric_index(mc, mc->base.checks[k].metric);
	}
	return s;
}

static fs_status init_samples(fs_mc *mc, fs_error *err)
{
	const fs_unc_spec *u = &mc->base.uncertainty;
	fs_status s = fs_unc_sampler_create(u, &mc->base, (size_t)u->samples,
					    u->scheme, u->seed, &mc->smp, err);
	if (s)
		return s;
	mc->n = fs_unc_sampler_n(mc->smp);
	mc->n_params = fs_unc_sampler_dim(mc->smp);
	mc->lo = 0;
	mc->hi = mc->n;
	mc->params = malloc(sizeof(double) * mc->n * (size_t)mc->n_params);
	mc->values = malloc(sizeof(double) * mc->n * (size_t)mc->n_metrics);
	mc->done = calloc(mc->n, sizeof(bool));
	mc->errors = calloc(mc->n, sizeof(char *));
	if (!mc->params || !mc->values || !mc->done || !mc->errors)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	for (size_t i = 0; i < mc->n * (size_t)mc->n_metrics; i++)
		mc->values[i] = NAN;
	for (int p = 0; !s && p < mc->n_params; p++)
		s = fs_field_target_resolve(&mc->base, u->params[p].path,
					    &mc->targets[p], err);
	for (size_t i = 0; !s && i < mc->n; i++)
		s = fs_unc_draw(mc->smp, i, mc->params + i * (size_t)mc->n_params, err);
	return s;
}

fs_status fs_mc_create(const fs_config *base, const char *const *metrics,
		       int n_metrics, fs_mc **out, fs_error *err)
{
	*out = NULL;
	fs_mc *mc = calloc(1, sizeof *mc);
	if (!mc)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	mc->base = *base;
	pthread_mutex_init(&mc->lock, NULL);
	fs_status s = init_metrics(mc, metrics, n_metrics, err);
	if (!s)
		s = init_samples(mc, err);
	if (s) {
		fs_mc_free(&mc);
		return s;
	}
	*out = mc;
	return FS_OK;
}

void fs_mc_free(fs_mc **p)
{
	if (!p || !*p)
		return;
	fs_mc *mc = *p;
	for (size_t i = 0; mc->errors && i < mc->n; i++)
		free(mc->errors[i]);
	free(mc->errors);
	free(mc->done);
	free(mc->values);
	free(mc->params);
	fs_unc_sampler_free(&mc->smp);
	pthread_mutex_destroy(&mc->lock);
	free(mc);
	*p = NULL;
}

fs_status fs_mc_set_range(fs_mc *mc, size_t lo, size_t hi, fs_error *err)
{
	if (lo > hi || hi > mc->n)
		return fs_error_set(err, FS_ERR_RANGE, "mc: range %zu..%zu outside "
				    "0..%zu", lo, hi, mc->n);
	mc->lo = lo;
	mc->hi = hi;
	return FS_OK;
}

/* ------------------------------------------------------------- running */

/* Sample i on the worker's scratch configuration c. */
static fs_status run_sample(fs_mc *mc, size_t i, fs_config *c, double *out,
			    fs_error *err)
{
	*c = mc->base;
	const double *x = mc->params + i * (size_t)mc->n_params;
	fs_status s = FS_OK;
	for (int p = 0; !s && p < mc->n_params; p++)
		s = fs_field_target_set(c, &mc->targets[p], x[p], err);
	if (!s)
		s = fs_config_finish(c, err);
	fs_run *r = NULL;
	fs_summary sum;
	if (!s)
		s = fs_run_create_keep(c, c->run.mode, FS_RUN_KEEP_SUMMARY, &r, err);
	if (!s)
		s = fs_run_all(r, mc->cancel, err);
	if (!s) {
		fs_run_summary(r, &sum);
		for (int m = 0; m < mc->n_metrics; m++)
			fs_summary_metric(&sum, mc->metrics[m], &out[m]);
	}
	fs_run_free(&r);
	return s;
}

static void store(fs_mc *mc, size_t i, fs_status s, const double *out,
		  const fs_error *err)
{
	pthread_mutex_lock(&mc->lock);
	if (!s) {
		memcpy(mc->values + i * (size_t)mc->n_metrics, out,
		       sizeof(double) * (size_t)mc->n_metrics);
		mc->done[i] = true;
	} else if (s != FS_ERR_CANCELLED) {
		mc->errors[i] = strdup(err ? err->msg : "out of memory");
	}
	mc->n_run++;
	if (mc->progress)
		mc->progress(mc->n_run, mc->hi - mc->lo, mc->ud);
	pthread_mutex_unlock(&mc->lock);
}

static void *worker(void *arg)
{
	fs_mc *mc = arg;
	fs_config *c = malloc(sizeof *c);
	double out[FS_MC_MAX_METRICS];
	for (;;) {
		pthread_mutex_lock(&mc->lock);
		size_t i = mc->next < mc->hi && !(mc->cancel && *mc->cancel)
			   ? mc->next++ : mc->hi;
		pthread_mutex_unlock(&mc->lock);
		if (i >= mc->hi)
			break;
		fs_error err;
		fs_error_clear(&err);
		fs_status s = c ? run_sample(mc, i, c, out, &err) : FS_ERR_NOMEM;
		store(mc, i, s, out, c ? &err : NULL);
	}
	free(c);
	return NULL;
}

fs_status fs_mc_run(fs_mc *mc, int n_threads, volatile const int *cancel,
		    fs_mc_progress_fn progress, void *ud, fs_error *err)
{
	if (n_threads <= 0) {
		long cores = sysconf(_SC_NPROCESSORS_ONLN);
		n_threads = cores > 0 ? (int)cores : 1;
	}
	size_t todo = mc->hi - mc->lo;
	if ((size_t)n_threads > todo)
		n_threads = todo ? (int)todo : 1;
	if (n_threads > MAX_THREADS)
		n_threads = MAX_THREADS;
	gsl_set_error_handler_off(); /* as fs_sweep_run: once, for good */
	mc->cancel = cancel;
	mc->progress = progress;
	mc->ud = ud;
	mc->next = mc->lo;
	mc->n_run = 0;
	pthread_t th[MAX_THREADS];
	int started = 0;
	for (int t = 0; t < n_threads && todo; t++, started++)
		if (pthread_create(&th[t], NULL, worker, mc))
			break;
	if (!started && todo)
		worker(mc);
	for (int t = 0; t < started; t++)
		pthread_join(th[t], NULL);
	if (cancel && *cancel)
		return fs_error_set(err, FS_ERR_CANCELLED, "mc cancelled: %zu of %zu "
				    "samples finished", fs_mc_n_done(mc), mc->n);
	return FS_OK;
}

fs_status fs_mc_put(fs_mc *mc, size_t i, const double *values,
		    const char *error, fs_error *err)
{
	if (i >= mc->n)
		return fs_error_set(err, FS_ERR_RANGE, "mc: sample %zu of %zu", i, mc->n);
	free(mc->errors[i]);
	mc->errors[i] = NULL;
	mc->done[i] = false;
	if (error) {
		if (!(mc->errors[i] = strdup(error)))
			return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		return FS_OK;
	}
	memcpy(mc->values + i * (size_t)mc->n_metrics, values,
	       sizeof(double) * (size_t)mc->n_metrics);
	mc->done[i] = true;
	return FS_OK;
}

/* ----------------------------------------------------------- accessors */

size_t fs_mc_n_samples(const fs_mc *mc) { return mc->n; }
int fs_mc_n_params(const fs_mc *mc) { return mc->n_params; }
int fs_mc_n_metrics(const fs_mc *mc) { return mc->n_metrics; }
const char *fs_mc_metric_name(const fs_mc *mc, int m) { return mc->metrics[m]; }
bool fs_mc_done(const fs_mc *mc, size_t i) { return mc->done[i]; }
const char *fs_mc_error(const fs_mc *mc, size_t i) { return mc->errors[i]; }

const char *fs_mc_param_path(const fs_mc *mc, int p)
{
	return mc->base.uncertainty.params[p].path;
}

const fs_unc_dist *fs_mc_dist(const fs_mc *mc, int p)
{
	return fs_unc_sampler_dist(mc->smp, p);
}

int fs_mc_metric_index(const fs_mc *mc, const char *name)
{
	for (int m = 0; m < mc->n_metrics; m++)
		if (!strcmp(mc->metrics[m], name))
			return m;
	return -1;
}

double fs_mc_param(const fs_mc *mc, size_t i, int p)
{
	return mc->params[i * (size_t)mc->n_params + (size_t)p];
}

double fs_mc_metric(const fs_mc *mc, size_t i, int m)
{
	return mc->values[i * (size_t)mc->n_metrics + (size_t)m];
}

size_t fs_mc_n_done(const fs_mc *mc)
{
	size_t k = 0;
	for (size_t i = 0; i < mc->n; i++)
		k += mc->done[i];
	return k;
}

size_t fs_mc_n_failed(const fs_mc *mc)
{
	size_t k = 0;
	for (size_t i = 0; i < mc->n; i++)
		k += mc->errors[i] != NULL;
	return k;
}

const char *fs_mc_first_error(const fs_mc *mc)
{
	for (size_t i = 0; i < mc->n; i++)
		if (mc->errors[i])
			return mc->errors[i];
	return NULL;
}

/* ---------------------------------------------------------- statistics */

/* The finite values of metric m over finished samples, in index order,
 * with (when px is given) parameter p of the same samples. */
static size_t gather(const fs_mc *mc, int m, int p, double *v, double *px)
{
	size_t k = 0;
	for (size_t i = 0; i < mc->n; i++) {
		double x = fs_mc_metric(mc, i, m);
		if (!mc->done[i] || !isfinite(x))
			continue;
		if (px)
			px[k] = fs_mc_param(mc, i, p);
		v[k++] = x;
	}
	return k;
}

fs_status fs_mc_metric_stats(const fs_mc *mc, int m, fs_mc_stats *out,
			     fs_error *err)
{
	memset(out, 0, sizeof *out);
	double *v = malloc(sizeof(double) * (mc->n ? mc->n : 1));
	if (!v)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	size_t n = gather(mc, m, 0, v, NULL);
	out->n = n;
	out->mean = out->sd = out->min = out->max = NAN;
	for (int q = 0; q < FS_MC_N_QUANTILES; q++)
		out->q[q] = NAN;
	if (n) {
		out->mean = gsl_stats_mean(v, 1, n);
		out->sd = n > 1 ? gsl_stats_sd_m(v, 1, n, out->mean) : 0;
		gsl_sort(v, 1, n);
		out->min = v[0];
		out->max = v[n - 1];
		for (int q = 0; q < FS_MC_N_QUANTILES; q++)
			out->q[q] = gsl_stats_quantile_from_sorted_data(v, 1, n,
						fs_mc_quantile_levels[q]);
	}
	free(v);
	return FS_OK;
}

double fs_mc_quantile(const fs_mc *mc, int m, double q)
{
	double *v = malloc(sizeof(double) * (mc->n ? mc->n : 1));
	if (!v)
		return NAN;
	size_t n = gather(mc, m, 0, v, NULL);
	double r = NAN;
	if (n) {
		gsl_sort(v, 1, n);
		r = gsl_stats_quantile_from_sorted_data(v, 1, n, q);
	}
	free(v);
	return r;
}

void fs_mc_binomial_interval(size_t fails, size_t n, fs_mc_prob *o)
{
	o->n = n;
	o->fails = fails;
	if (!n) {
		o->p = o->wilson_lo = o->wilson_hi = o->cp_lo = o->cp_hi = NAN;
		return;
	}
	double z = gsl_cdf_ugaussian_Pinv(0.5 + CONFIDENCE / 2), a = 1 - CONFIDENCE;
	double nn = (double)n, p = (double)fails / nn, z2 = z * z;
	double centre = (p + z2 / (2 * nn)) / (1 + z2 / nn);
	double half = z / (1 + z2 / nn) * sqrt(p * (1 - p) / nn + z2 / (4 * nn * nn));
	o->p = p;
	o->wilson_lo = fmax(0, centre - half);
	o->wilson_hi = fmin(1, centre + half);
	o->cp_lo = fails ? gsl_cdf_beta_Pinv(a / 2, (double)fails, nn - fails + 1) : 0;
	o->cp_hi = fails < n ? gsl_cdf_beta_Pinv(1 - a / 2, (double)fails + 1,
						 nn - fails) : 1;
}

/* Whether sample i fails check k (its metric outside min .. max). */
static bool fails_check(const fs_mc *mc, size_t i, int k)
{
	const fs_check *c = &mc->base.checks[k];
	double v = fs_mc_metric(mc, i, mc->check_metric[k]);
	return !isfinite(v) || (c->has_min && v < c->min) || (c->has_max && v > c->max);
}

fs_status fs_mc_check_prob(const fs_mc *mc, int k, fs_mc_prob *out, fs_error *err)
{
	if (k < -1 || k >= mc->base.n_checks)
		return fs_error_set(err, FS_ERR_RANGE, "mc: no check %d", k);
	size_t n = 0, fails = 0;
	for (size_t i = 0; i < mc->n; i++) {
		if (!mc->done[i])
			continue;
		bool f = false;
		for (int j = k < 0 ? 0 : k; j < (k < 0 ? mc->base.n_checks : k + 1); j++)
			f |= fails_check(mc, i, j);
		n++;
		fails += f;
	}
	fs_mc_binomial_interval(fails, n, out);
	return FS_OK;
}

static int by_influence(const void *a, const void *b)
{
	const fs_mc_influence *x = a, *y = b;
	double ax = isnan(x->rho) ? -1 : fabs(x->rho);
	double ay = isnan(y->rho) ? -1 : fabs(y->rho);
	if (ax != ay)
		return ax < ay ? 1 : -1;
	return (x->param > y->param) - (x->param < y->param);
}

fs_status fs_mc_rank(const fs_mc *mc, int m, fs_mc_influence *out, fs_error *err)
{
	size_t cap = mc->n ? mc->n : 1;
	double *v = malloc(sizeof(double) * cap), *px = malloc(sizeof(double) * cap),
	       *work = malloc(sizeof(double) * 2 * cap);
	if (!v || !px || !work) {
		free(v), free(px), free(work);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	double z = gsl_cdf_ugaussian_Pinv(0.5 + CONFIDENCE / 2);
	for (int p = 0; p < mc->n_params; p++) {
		size_t n = gather(mc, m, p, v, px);
		fs_mc_influence *o = &out[p];
		o->param = p;
		o->rho = o->lo = o->hi = NAN;
		if (n < 4)
			continue;
		bool flat = gsl_stats_variance(v, 1, n) == 0 ||
			    gsl_stats_variance(px, 1, n) == 0;
		o->rho = flat ? 0 : gsl_stats_spearman(px, 1, v, 1, n, work);
		double zr = atanh(fmax(fmin(o->rho, 1 - 1e-15), -1 + 1e-15));
		double se = sqrt(1.06 / (double)(n - 3));
		o->lo = tanh(zr - z * se);
		o->hi = tanh(zr + z * se);
	}
	qsort(out, (size_t)mc->n_params, sizeof *out, by_influence);
	free(v), free(px), free(work);
	return FS_OK;
}
