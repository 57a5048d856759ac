/*
 * uncertainty.h - the samples of a preset's `uncertainty:` section (issue
 * 16): each parameter's distribution resolved against the configuration's
 * nominal values, and sample i of N drawn as a pure function of (seed, i),
 * so that a study gives the same numbers on any number of threads or MPI
 * ranks.
 *
 *   random  each sample draws from its own gsl_rng (MT19937) seeded by a
 *           hash of (seed, i);
 *   lhs     Latin hypercube: per dimension a permutation of the N strata
 *           (gsl_ran_shuffle, seeded from (seed, d)), the point inside its
 *           stratum from sample i's own generator;
 *   sobol   the first N points of GSL's gsl_qrng_sobol, shifted modulo 1
 *           by a vector drawn from the seed (Cranley-Patterson), so that
 *           two seeds give two independent replicas.
 *
 * Marginals: normal (centre + sigma z), uniform, lognormal (median the
 * centre, sigma that of ln x), truncated normal (inverse CDF between the
 * bounds).  Correlations are those of the normal scores (a Gaussian
 * copula): z' = L z with L the Cholesky factor of the correlation matrix
 * (gsl_linalg_cholesky_decomp1); a uniform's own correlation is then
 * (6/pi) asin(rho/2), within 0.02 of rho.
 */
#ifndef FS_UNCERTAINTY_H
#define FS_UNCERTAINTY_H

#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

/* One parameter's distribution in absolute terms. */
typedef struct {
	fs_dist_kind dist;
	double centre;   /* mean (normal), median (lognormal), nominal      */
	double sigma;    /* normal/truncnormal: sigma; lognormal: of ln x   */
	double lo, hi;   /* uniform or truncation bounds (+-inf if open)    */
} fs_unc_dist;

typedef struct fs_unc_sampler fs_unc_sampler;

/* A sampler of n samples of spec's parameters around cfg's values (the
 * centres default to them), with the scheme and seed given (the spec's
 * own ones are not read, so callers can override them).  FS_ERR_INPUT,
 * naming the preset line, for a distribution that cannot be resolved
 * (a lognormal around a non-positive value, bounds that exclude the
 * centre's whole mass, a correlation matrix that is not positive
 * definite, more than 40 dimensions for Sobol). */
fs_status fs_unc_sampler_create(const fs_unc_spec *spec, const fs_config *cfg,
				size_t n, fs_unc_scheme scheme,
				unsigned long seed, fs_unc_sampler **out /* OUT */,
				fs_error *err);
void fs_unc_sampler_free(fs_unc_sampler **s);

size_t fs_unc_sampler_n(const fs_unc_sampler *s);
int fs_unc_sampler_dim(const fs_unc_sampler *s);
const fs_unc_dist *fs_unc_sampler_dist(const fs_unc_sampler *s, int d);

/* Sample i (0 <= i < n) into x[0 .. dim): a pure function of (seed, i);
 * thread-safe.  FS_ERR_NOMEM if its generator cannot be had. */
fs_status fs_unc_draw(const fs_unc_sampler *s, size_t i, double *x /* OUT */,
		      fs_error *err);

/* Names as the preset spells them. */
const char *fs_unc_dist_name(fs_dist_kind d);
const char *fs_unc_scheme_name(fs_unc_scheme s);
/* Parses "random", "lhs", "sobol"; false when unknown. */
bool fs_unc_scheme_parse(const char *s, fs_unc_scheme *out /* OUT */);

#endif
