/*
 * tune.h - NLopt tuning of the pre-firing balance: vary preset fields by
 * dotted path within bounds to minimise a run metric (Kroeger's "prefiring
 * balance such that the servo actuator may be placed in an optimum initial
 * position": x0_final_abs; least actuator travel: x0_max_abs; T_ind_err_rel).
 * Bounded local derivative-free search (BOBYQA, COBYLA) by default, global
 * (DIRECT-L, CRS2) for multimodal objectives.  Every evaluation is kept.
 */
#ifndef FS_TUNE_H
#define FS_TUNE_H

#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

#define FS_TUNE_MAX_VARS 8
#define FS_TUNE_PATH_MAX 128

typedef enum { FS_TUNE_BOBYQA, FS_TUNE_COBYLA, FS_TUNE_DIRECT_L, FS_TUNE_CRS2 } fs_tune_alg;

typedef struct {
	char path[FS_TUNE_PATH_MAX];
	double lo, hi;  /* bounds                                    */
	double start;   /* initial value (clamped into the bounds)   */
} fs_tune_var;

typedef struct {
	double x[FS_TUNE_MAX_VARS];
	double objective;
} fs_tune_eval;

typedef struct {
	int n_vars;
	double x_opt[FS_TUNE_MAX_VARS];
	double objective;
	int evaluations;
	const char *reason;      /* NLopt's stopping reason, static text      */
	int at_bound[FS_TUNE_MAX_VARS]; /* -1 at LO, +1 at HI, 0 inside: an
				   optimum on its bound is where the search
				   was stopped, not a minimum              */
	int n_at_bound;
	size_t n_history;
	fs_tune_eval *history;   /* every evaluation in order; owned          */
} fs_tune_result;

/* x_opt within this fraction of (HI - LO) of a bound is on it. */
#define FS_TUNE_BOUND_REL 1e-6

/* Robust tuning (docs/uncertainty.md): the objective becomes a statistic of the
 * metric over the configuration's `uncertainty:` samples (its samples,
 * seed and scheme), the same samples at every evaluation (common random
 * numbers), so that NLopt sees a deterministic, piecewise smooth function
 * of the variables instead of sampling noise. */
typedef enum {
	FS_TUNE_NOMINAL,   /* the metric of the one nominal run            */
	FS_TUNE_QUANTILE,  /* its quantile_level quantile over the samples */
	FS_TUNE_PFAIL,     /* P(any of the preset's checks fails)          */
	FS_TUNE_MEAN       /* its mean over the samples                    */
} fs_tune_robust;

typedef struct {
	fs_tune_alg algorithm;
	double xtol_rel;     /* relative tolerance on the variables        */
	double ftol_abs;     /* absolute tolerance on the objective        */
	int max_evals;
	fs_tune_robust robust;
	double quantile_level; /* for FS_TUNE_QUANTILE, in (0, 1)          */
	int threads;           /* for the samples; 0 = as many as cores    */
} fs_tune_opts;

/* BOBYQA, 1e-6, 0, 200, nominal, 0.95, 0 threads */
void fs_tune_opts_default(fs_tune_opts *o);

/* Parses "nominal", "mean", "pfail", "qNN" (NN percent, e.g. q95) into
 * o->robust and o->quantile_level; false if not one of them. */
bool fs_tune_robust_parse(const char *s, fs_tune_opts *o /* OUT */);

/* The objective of cfg as o defines it (one run, or the statistic over
 * cfg's uncertainty samples); FS_ERR_INPUT for an unknown metric or no
 * uncertainty section when o is robust. */
fs_status fs_tune_objective(const fs_config *cfg, const char *metric,
			    const fs_tune_opts *o, volatile const int *cancel,
			    double *value /* OUT */, fs_error *err);

/* Parses "bobyqa", "cobyla", "direct-l", "crs2"; false if unknown. */
bool fs_tune_alg_parse(const char *s, fs_tune_alg *out /* OUT */);
const char *fs_tune_alg_name(fs_tune_alg a);

/* Minimises metric `objective` (a run summary metric name) of base with the
 * variables set.  On success out holds the optimum and the history (free
 * with fs_tune_result_clear).  *cancel, when it becomes non-zero, stops the
 * search after the current run (nlopt_force_stop); the best point so far is
 * kept and the status is FS_ERR_CANCELLED. */
fs_status fs_tune_run(const fs_config *base, const fs_tune_var *vars, int n_vars,
		      const char *objective, const fs_tune_opts *opts,
		      volatile const int *cancel, fs_tune_result *out /* OUT */,
		      fs_error *err);

/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void fs_tune_result_clear(fs_tune_result *r);

#endif
