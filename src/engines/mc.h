/*
 * mc.h - Monte Carlo tolerance studies (docs/uncertainty.md): N firings of a preset
 * with its `uncertainty:` parameters drawn per sample (uncertainty.h), on
 * worker threads, each sample on its own configuration copy; then each
 * metric's mean, standard deviation and quantiles, each check's failure
 * probability with its confidence interval, and the parameters ranked by
 * influence (Spearman rank correlation).
 *
 * Sample i's parameters are a pure function of (seed, i) and every
 * statistic is computed over the samples in index order, so results are
 * bit-identical for any thread count, and for any split of the index range
 * across processes (fs_mc_set_range, fs_mc_put: the MPI front end).
 *
 * Statistics, stated:
 *   quantiles   Hyndman & Fan type 7 (linear between order statistics,
 *               gsl_stats_quantile_from_sorted_data);
 *   P(fail)     the fraction of finished samples that fail the check, with
 *               the Wilson score interval (Wilson 1927) and the exact
 *               Clopper-Pearson interval (gsl_cdf_beta_Pinv), both 95 %;
 *   influence   Spearman's rho (gsl_stats_spearman) of each parameter with
 *               the metric, its 95 % interval from Fisher's z with the
 *               standard error sqrt(1.06 / (n - 3)) (Fieller, Hartley &
 *               Pearson 1957); ranked by |rho|.
 * A sample whose run fails (a drawn value the preset refuses, a solver
 * failure) is counted and reported, and left out of the statistics.
 */
#ifndef FS_MC_H
#define FS_MC_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "base/status.h"
#include "engines/uncertainty.h"

#define FS_MC_MAX_METRICS 24
#define FS_MC_N_QUANTILES 4
extern const double fs_mc_quantile_levels[FS_MC_N_QUANTILES]; /* .05 .5 .95 .99 */

typedef struct fs_mc fs_mc;

/* A study of base's uncertainty section (samples, seed, scheme as the
 * section holds them: set them on a copy to override) reporting the named
 * metrics (n_metrics 0: the section's metrics, else x0_pp, x0_final_abs,
 * drift_amplitude, T_ind_err_rel); the metrics of base's checks are added
 * when missing, so that every check has a failure probability. */
fs_status fs_mc_create(const fs_config *base, const char *const *metrics,
		       int n_metrics, fs_mc **out /* OUT */, fs_error *err);
void fs_mc_free(fs_mc **mc);

/* Restricts fs_mc_run to samples lo .. hi-1 (default: all). */
fs_status fs_mc_set_range(fs_mc *mc, size_t lo, size_t hi, fs_error *err);

/* Called from worker threads (serialised) after each sample. */
typedef void (*fs_mc_progress_fn)(size_t done, size_t total, void *ud);

/* Runs the samples of the range on n_threads threads (0 = as many as
 * cores).  When *cancel becomes non-zero the workers finish their current
 * run and stop: FS_ERR_CANCELLED, every finished sample kept. */
fs_status fs_mc_run(fs_mc *mc, int n_threads, volatile const int *cancel,
		    fs_mc_progress_fn progress, void *ud, fs_error *err);

/* Stores the result of sample i computed elsewhere (another process):
 * the metric values, or error (not NULL) for a sample that failed. */
fs_status fs_mc_put(fs_mc *mc, size_t i, const double *values,
		    const char *error, fs_error *err);

size_t fs_mc_n_samples(const fs_mc *mc);
int fs_mc_n_params(const fs_mc *mc);
int fs_mc_n_metrics(const fs_mc *mc);
const char *fs_mc_param_path(const fs_mc *mc, int p);
const char *fs_mc_metric_name(const fs_mc *mc, int m);
int fs_mc_metric_index(const fs_mc *mc, const char *name); /* -1 if absent */
double fs_mc_param(const fs_mc *mc, size_t i, int p);
double fs_mc_metric(const fs_mc *mc, size_t i, int m); /* NAN if not run */
bool fs_mc_done(const fs_mc *mc, size_t i);
const char *fs_mc_error(const fs_mc *mc, size_t i);      /* NULL if none */
size_t fs_mc_n_done(const fs_mc *mc);
size_t fs_mc_n_failed(const fs_mc *mc);  /* samples whose run failed */
/* The error of the lowest-numbered sample that failed; NULL if none did. */
const char *fs_mc_first_error(const fs_mc *mc);
/* The distribution of parameter p as resolved (uncertainty.h). */
const fs_unc_dist *fs_mc_dist(const fs_mc *mc, int p);

typedef struct {
	size_t n;                        /* finished samples with a value   */
	double mean, sd, min, max;       /* sd: sample (n - 1) deviation    */
	double q[FS_MC_N_QUANTILES];     /* at fs_mc_quantile_levels        */
} fs_mc_stats;

/* Statistics of metric m over the finished samples. */
fs_status fs_mc_metric_stats(const fs_mc *mc, int m, fs_mc_stats *out /* OUT */,
			     fs_error *err);
/* The q-quantile (type 7) of metric m; NAN when no sample finished. */
double fs_mc_quantile(const fs_mc *mc, int m, double q);

typedef struct {
	size_t n, fails;
	double p;
	double wilson_lo, wilson_hi; /* 95 % Wilson score interval          */
	double cp_lo, cp_hi;         /* 95 % Clopper-Pearson interval       */
} fs_mc_prob;

/* Failure probability of base's check k (0 .. n_checks-1), or of any
 * check when k is -1. */
fs_status fs_mc_check_prob(const fs_mc *mc, int k, fs_mc_prob *out /* OUT */,
			   fs_error *err);

/* The Wilson and Clopper-Pearson 95 % intervals of fails out of n. */
void fs_mc_binomial_interval(size_t fails, size_t n, fs_mc_prob *out /* OUT */);

typedef struct {
	int param;       /* index of the parameter                          */
	double rho;      /* Spearman rank correlation with the metric       */
	double lo, hi;   /* its 95 % interval (Fisher z)                    */
} fs_mc_influence;

/* The parameters ranked by |rho| with metric m, largest first, into
 * out[0 .. n_params). */
fs_status fs_mc_rank(const fs_mc *mc, int m, fs_mc_influence *out /* OUT */,
		     fs_error *err);

#endif
