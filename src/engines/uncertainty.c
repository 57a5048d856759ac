/*
 * uncertainty.c - distributions and sampling schemes of uncertainty.h.
 *
 * Why the random scheme keys its own uniforms: GSL's generators take a
 * 32-bit seed, so seeding one per sample from (seed, i) would give
 * birthday collisions (about a hundred identical samples in 10^6).  Each
 * uniform is therefore SplitMix64 (Steele, Lea & Flood 2014, the finaliser
 * of java.util.SplittableRandom) of a counter built from (seed, sample,
 * dimension, use): a counter-based stream keyed by the sample's index, as
 * the issue asks; the inverse CDFs, the shuffles of the Latin hypercube,
 * the Sobol sequence and the Cholesky factor are GSL's.
 */
#include "engines/uncertainty.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_qrng.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "model/field.h"

#define SOBOL_MAX_DIM 40            /* gsl_qrng_sobol's limit            */
#define TABLE_MAX_BYTES (2UL << 30) /* Sobol points / LHS strata in RAM  */

/* Uses of a sample's uniforms, so that no two share a counter. */
enum { USE_POINT = 0, USE_SHIFT = 1, USE_SHUFFLE = 2 };

struct fs_unc_sampler {
	size_t n;
	int dim;
	fs_unc_scheme scheme;
	uint64_t key;
	fs_unc_dist dist[FS_UNC_MAX_PARAMS];
	bool correlated;
	double chol[FS_UNC_MAX_PARAMS][FS_UNC_MAX_PARAMS]; /* lower L        */
	uint32_t *strata;  /* lhs: n x dim permutation entries            */
	double *points;    /* sobol: n x dim shifted points               */
};

static const char *const dist_names[] = {"normal", "uniform", "lognormal",
					 "truncnormal"};
static const char *const scheme_names[] = {"random", "lhs", "sobol"};

const char *fs_unc_dist_name(fs_dist_kind d)
{
	return (unsigned)d < 4 ? dist_names[d] : "?";
}

const char *fs_unc_scheme_name(fs_unc_scheme s)
{
	return (unsigned)s < 3 ? scheme_names[s] : "?";
}

bool fs_unc_scheme_parse(const char *s, fs_unc_scheme *out)
{
	for (int i = 0; i < 3; i++)
		if (!strcmp(s, scheme_names[i])) {
			*out = (fs_unc_scheme)i;
			return true;
		}
	return false;
}

static uint64_t splitmix64(uint64_t x)
{
	x += 0x9e3779b97f4a7c15ULL;
	x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
	x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
	return x ^ (x >> 31);
}

/* A uniform in (0, 1), never 0 or 1, keyed by (sample, dimension, use). */
static double keyed_uniform(uint64_t key, uint64_t i, int d, int use)
{
	uint64_t h = splitmix64(key ^ splitmix64(i * 0x100000001b3ULL +
						 (uint64_t)d * 131 + (uint64_t)use));
	return ((double)(h >> 11) + 0.5) * 0x1.0p-53;
}

/* ------------------------------------------------------------ resolve */

static fs_status where(const fs_unc_param *p, const fs_config *cfg,
		       fs_error *err, const char *what)
{
	return fs_error_set(err, FS_ERR_INPUT, "%s:%d:%d: uncertainty %s: %s",
			    cfg->path, p->line, p->col, p->path, what);
}

static fs_status resolve(const fs_unc_param *p, const fs_config *cfg,
			 fs_unc_dist *d, fs_error *err)
{
	double nominal;
	fs_field_id id;
	if (fs_field_resolve(cfg, p->path, &id, "", NULL) ||
	    !fs_field_get_num(cfg, id, &nominal)) {
		char known[1024];
		return fs_error_at(err, FS_ERR_INPUT, p->path, 0, 0,
				   "%s: not a numeric field (%s)", p->path,
				   fs_field_known(p->path, known, sizeof known));
	}
	d->dist = p->dist;
	d->centre = p->has_mean ? p->mean : nominal;
	double scale = p->relative ? fabs(d->centre) : 1;
	double spread = p->has_sigma ? p->sigma * scale : p->tol * scale / p->k;
	d->lo = p->has_min ? p->min : -INFINITY;
	d->hi = p->has_max ? p->max : INFINITY;
	d->sigma = spread;
	switch (p->dist) {
	case FS_DIST_UNIFORM:
		if (p->has_tol) {
			d->lo = d->centre - p->tol * scale;
			d->hi = d->centre + p->tol * scale;
		}
		d->sigma = (d->hi - d->lo) / sqrt(12.0);
		break;
	case FS_DIST_LOGNORMAL:
		if (!(d->centre > 0))
			return where(p, cfg, err, "a lognormal needs a positive centre");
		d->sigma = p->has_sigma ? p->sigma
			   : log1p(p->relative ? p->tol : p->tol / d->centre) / p->k;
		break;
	case FS_DIST_TRUNCNORMAL:
		if (gsl_cdf_ugaussian_P((d->hi - d->centre) / spread) -
		    gsl_cdf_ugaussian_P((d->lo - d->centre) / spread) < 1e-12)
			return where(p, cfg, err, "the bounds leave no probability "
				     "(move min/max towards the centre)");
		break;
	case FS_DIST_NORMAL:
		break;
	}
	if (!(d->sigma > 0) || !isfinite(d->sigma))
		return where(p, cfg, err, "the spread is zero (a relative tolerance on "
			     "a zero value?); give sigma or tol in absolute terms");
	return FS_OK;
}

/* The correlation matrix of the first m correlations, Cholesky-factored in
 * place; false when it is not positive definite. */
static bool chol_first(gsl_matrix *r, const fs_unc_spec *spec, int m)
{
	gsl_matrix_set_identity(r);
	for (int k = 0; k < m; k++) {
		gsl_matrix_set(r, (size_t)spec->corr[k].a, (size_t)spec->corr[k].b,
			       spec->corr[k].rho);
		gsl_matrix_set(r, (size_t)spec->corr[k].b, (size_t)spec->corr[k].a,
			       spec->corr[k].rho);
	}
	return gsl_linalg_cholesky_decomp1(r) == 0;
}

static fs_status factor(fs_unc_sampler *s, const fs_unc_spec *spec,
			const fs_config *cfg, fs_error *err)
{
	int n = s->dim;
	gsl_matrix *r = gsl_matrix_alloc((size_t)n, (size_t)n);
	if (!r)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	bool ok = chol_first(r, spec, spec->n_corr);
	for (int i = 0; ok && i < n; i++)
		for (int j = 0; j <= i; j++)
			s->chol[i][j] = gsl_matrix_get(r, (size_t)i, (size_t)j);
	/* not positive definite: name the first correlation that makes it so
	   (the ones before it still factor) */
	int bad = spec->n_corr - 1;
	for (int m = 1; !ok && m < spec->n_corr; m++)
		if (!chol_first(r, spec, m)) {
			bad = m - 1;
			break;
		}
	gsl_matrix_free(r);
	s->correlated = true;
	if (ok)
		return FS_OK;
	const fs_unc_corr *c = &spec->corr[bad];
	return fs_error_set(err, FS_ERR_INPUT, "%s:%d:%d: uncertainty.correlations[%d]: "
			    "%s with %s at rho %g%s makes the correlation matrix "
			    "not positive definite; weaken the correlations",
			    cfg->path, c->line, c->col, bad,
			    spec->params[c->a].path, spec->params[c->b].path, c->rho,
			    bad ? ", with the ones before it," : "");
}

/* Latin hypercube: dimension d's strata, a shuffle of 0 .. n-1. */
static fs_status make_strata(fs_unc_sampler *s, fs_error *err)
{
	s->strata = malloc(sizeof(uint32_t) * s->n * (size_t)s->dim);
	size_t *perm = malloc(sizeof(size_t) * s->n);
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	fs_status st = FS_OK;
	if (!s->strata || !perm || !r)
		st = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	for (int d = 0; !st && d < s->dim; d++) {
		gsl_rng_set(r, (unsigned long)(splitmix64(s->key ^ (uint64_t)(d + 1) *
					0xd1342543de82ef95ULL) >> 32));
		for (size_t i = 0; i < s->n; i++)
			perm[i] = i;
		gsl_ran_shuffle(r, perm, s->n, sizeof(size_t));
		for (size_t i = 0; i < s->n; i++)
			s->strata[i * (size_t)s->dim + (size_t)d] = (uint32_t)perm[i];
	}
	gsl_rng_free(r);
	free(perm);
	return st;
}

/* Sobol points with a Cranley-Patterson shift drawn from the seed. */
static fs_status make_points(fs_unc_sampler *s, fs_error *err)
{
	if (s->dim > SOBOL_MAX_DIM)
		return fs_error_set(err, FS_ERR_INPUT, "uncertainty.scheme sobol: "
				    "at most %d parameters (gsl_qrng_sobol)",
				    SOBOL_MAX_DIM);
	s->points = malloc(sizeof(double) * s->n * (size_t)s->dim);
	gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)s->dim);
	if (!s->points || !q) {
		gsl_qrng_free(q);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	double shift[FS_UNC_MAX_PARAMS];
	for (int d = 0; d < s->dim; d++)
		shift[d] = keyed_uniform(s->key, UINT64_MAX, d, USE_SHIFT);
	for (size_t i = 0; i < s->n; i++) {
		double *p = s->points + i * (size_t)s->dim;
		gsl_qrng_get(q, p);
		for (int d = 0; d < s->dim; d++) {
			double u = p[d] + shift[d];
			u -= floor(u);
			p[d] = fmin(fmax(u, 0x1.0p-54), 1 - 0x1.0p-54);
		}
	}
	gsl_qrng_free(q);
	return FS_OK;
}

fs_status fs_unc_sampler_create(const fs_unc_spec *spec, const fs_config *cfg,
				size_t n, fs_unc_scheme scheme, unsigned long seed,
				fs_unc_sampler **out, fs_error *err)
{
	*out = NULL;
	if (spec->n_params < 1)
		return fs_error_set(err, FS_ERR_INPUT, "%s: no uncertainty section "
				    "(give uncertainty.params)", cfg->path);
	if (n < 1 || n > FS_UNC_MAX_SAMPLES)
		return fs_error_set(err, FS_ERR_INPUT, "samples: expected 1 to %d",
				    FS_UNC_MAX_SAMPLES);
	if ((scheme != FS_SCHEME_RANDOM) &&
	    n * (size_t)spec->n_params * sizeof(double) > TABLE_MAX_BYTES)
		return fs_error_set(err, FS_ERR_INPUT, "samples: %zu x %d "
				    "parameters is more than the %s scheme keeps "
				    "in memory (2 GiB); use random", n,
				    spec->n_params, scheme_names[scheme]);
	fs_unc_sampler *s = calloc(1, sizeof *s);
	if (!s)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	s->n = n;
	s->dim = spec->n_params;
	s->scheme = scheme;
	s->key = splitmix64((uint64_t)seed);
	gsl_set_error_handler_off();
	fs_status st = FS_OK;
	for (int d = 0; !st && d < s->dim; d++)
		st = resolve(&spec->params[d], cfg, &s->dist[d], err);
	if (!st && spec->n_corr)
		st = factor(s, spec, cfg, err);
	if (!st && scheme == FS_SCHEME_LHS)
		st = make_strata(s, err);
	if (!st && scheme == FS_SCHEME_SOBOL)
		st = make_points(s, err);
	if (st) {
		fs_unc_sampler_free(&s);
		return st;
	}
	*out = s;
	return FS_OK;
}

void fs_unc_sampler_free(fs_unc_sampler **p)
{
	if (!p || !*p)
		return;
	free((*p)->strata);
	free((*p)->points);
	free(*p);
	*p = NULL;
}

size_t fs_unc_sampler_n(const fs_unc_sampler *s) { return s->n; }
int fs_unc_sampler_dim(const fs_unc_sampler *s) { return s->dim; }

const fs_unc_dist *fs_unc_sampler_dist(const fs_unc_sampler *s, int d)
{
	return &s->dist[d];
}

/* The point in the unit cube of sample i. */
static void unit_point(const fs_unc_sampler *s, size_t i, double *u)
{
	for (int d = 0; d < s->dim; d++) {
		switch (s->scheme) {
		case FS_SCHEME_RANDOM:
			u[d] = keyed_uniform(s->key, i, d, USE_POINT);
			break;
		case FS_SCHEME_LHS:
			u[d] = ((double)s->strata[i * (size_t)s->dim + (size_t)d] +
				keyed_uniform(s->key, i, d, USE_POINT)) / (double)s->n;
			break;
		case FS_SCHEME_SOBOL:
			u[d] = s->points[i * (size_t)s->dim + (size_t)d];
			break;
		}
	}
}

/* The marginal of d at uniform u (normal score z = Phi^-1(u)). */
static double marginal(const fs_unc_dist *d, double u, double z)
{
	switch (d->dist) {
	case FS_DIST_NORMAL:
		return d->centre + d->sigma * z;
	case FS_DIST_LOGNORMAL:
		return d->centre * exp(d->sigma * z);
	case FS_DIST_UNIFORM:
		return d->lo + u * (d->hi - d->lo);
	case FS_DIST_TRUNCNORMAL: {
		double a = gsl_cdf_ugaussian_P((d->lo - d->centre) / d->sigma);
		double b = gsl_cdf_ugaussian_P((d->hi - d->centre) / d->sigma);
		double x = d->centre + d->sigma * gsl_cdf_ugaussian_Pinv(a + u * (b - a));
		return fmin(fmax(x, d->lo), d->hi);
	}
	}
	return NAN;
}

fs_status fs_unc_draw(const fs_unc_sampler *s, size_t i, double *x,
		      fs_error *err)
{
	(void)err;
	double u[FS_UNC_MAX_PARAMS], z[FS_UNC_MAX_PARAMS];
	unit_point(s, i, u);
	for (int d = 0; d < s->dim; d++)
		z[d] = gsl_cdf_ugaussian_Pinv(u[d]);
	if (s->correlated) {
		double zc[FS_UNC_MAX_PARAMS];
		for (int r = 0; r < s->dim; r++) {
			zc[r] = 0;
			for (int c = 0; c <= r; c++)
				zc[r] += s->chol[r][c] * z[c];
		}
		for (int d = 0; d < s->dim; d++) {
			z[d] = zc[d];
			u[d] = gsl_cdf_ugaussian_P(z[d]);
		}
	}
	for (int d = 0; d < s->dim; d++)
		x[d] = marginal(&s->dist[d], u[d], z[d]);
	return FS_OK;
}
