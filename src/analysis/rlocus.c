/*
 * rlocus.c - gain root locus and stability crossings (rlocus.h).  Works on a
 * copy of the loop whose gain is set for each point, so the caller's loop
 * is left as it was.
 */
#include "analysis/rlocus.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A pole this close to the boundary (relative) counts as on it, stable. */
#define FS_RLOCUS_EDGE 1e-12

typedef struct {
	fs_loop *work;      /* the caller's loop; its gain is put back after */
	double k0;          /* its own gain                                   */
	bool sampled;
	double ts;
} locus_ctx;

static bool unstable_pole(const locus_ctx *c, double re, double im)
{
	if (c->sampled)
		return hypot(re, im) > 1 + FS_RLOCUS_EDGE;
	return re > FS_RLOCUS_EDGE * fmax(1.0, hypot(re, im));
}

/* Closed-loop poles at gain k into *p (n pairs); count of unstable ones. */
static fs_status poles_at(locus_ctx *c, double k, double **p, size_t *n,
			  int *unstable, fs_error *err)
{
	fs_status s = fs_loop_set_gain(c->work, c->k0 * k, err);
	if (!s)
		s = fs_loop_closed_loop_poles(c->work, p, n, err);
	if (s)
		return s;
	*unstable = 0;
	for (size_t i = 0; i < *n; i++)
		*unstable += unstable_pole(c, (*p)[2 * i], (*p)[2 * i + 1]);
	return FS_OK;
}

static int by_re_im(const void *a, const void *b)
{
	const double *x = a, *y = b;
	if (x[0] != y[0])
		return x[0] < y[0] ? -1 : 1;
	return (x[1] > y[1]) - (x[1] < y[1]);
}

/* Frequency of the pole nearest the boundary, rad/s. */
static double boundary_freq(const locus_ctx *c, const double *p, size_t n)
{
	double best = INFINITY, f = 0;
	for (size_t i = 0; i < n; i++) {
		double re = p[2 * i], im = p[2 * i + 1];
		double d = c->sampled ? fabs(hypot(re, im) - 1) : fabs(re);
		if (d < best) {
			best = d;
			f = c->sampled ? fabs(atan2(im, re)) / c->ts : fabs(im);
		}
	}
	return f;
}

/* Bisects (k0, k1], where the unstable count changes, to rel_tol. */
static fs_status refine(locus_ctx *c, double k0, double k1, int u0,
			double rel_tol, fs_rlocus_crossing *out, fs_error *err)
{
	double *p = NULL;
	size_t n;
	int u;
	fs_status s = FS_OK;
	while (k1 - k0 > rel_tol * k1) {
		double km = sqrt(k0 * k1);
		free(p);
		p = NULL;
		if ((s = poles_at(c, km, &p, &n, &u, err)))
			return s;
		if (u == u0)
			k0 = km;
		else
			k1 = km;
	}
	free(p);
	p = NULL;
	if ((s = poles_at(c, k1, &p, &n, &u, err)))
		return s;
	out->gain = k1;
	out->freq = boundary_freq(c, p, n);
	out->into_unstable = u > u0;
	free(p);
	return FS_OK;
}

static fs_status sweep(locus_ctx *c, double k_lo, double k_hi, size_t ng,
		       fs_rlocus *r, fs_error *err)
{
	for (size_t g = 0; g < ng; g++) {
		double k = ng == 1 ? k_lo : k_lo * pow(k_hi / k_lo, (double)g / (double)(ng - 1));
		double *p;
		size_t n;
		int u;
		fs_status s = poles_at(c, k, &p, &n, &u, err);
		if (s)
			return s;
		if (g == 0) {
			r->n_poles = n;
			r->re = malloc(sizeof(double) * ng * n);
			r->im = malloc(sizeof(double) * ng * n);
			if (!r->re || !r->im) {
				free(p);
				return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
			}
		}
		qsort(p, n, 2 * sizeof(double), by_re_im);
		for (size_t i = 0; i < n && i < r->n_poles; i++) {
			r->re[g * r->n_poles + i] = p[2 * i];
			r->im[g * r->n_poles + i] = p[2 * i + 1];
		}
		free(p);
		r->gains[g] = k;
		r->unstable[g] = u;
	}
	return FS_OK;
}

fs_status fs_rlocus_compute(fs_loop *l, double k_lo, double k_hi,
			    size_t n, double rel_tol, fs_rlocus *r,
			    fs_error *err)
{
	memset(r, 0, sizeof *r);
	if (!(k_lo > 0 && k_hi > k_lo && isfinite(k_hi)) || n < 2 || n > 100000)
		return fs_error_set(err, FS_ERR_INPUT,
			"rlocus: gains must satisfy 0 < lo < hi and 2 <= points <= "
			"100000");
	locus_ctx c = {l, fs_loop_gain(l), fs_loop_is_sampled(l),
		       fs_loop_sample_period(l)};
	r->sampled = c.sampled;
	r->gains = malloc(sizeof(double) * n);
	r->unstable = malloc(sizeof(int) * n);
	r->cross = malloc(sizeof(fs_rlocus_crossing) * n);
	fs_status s = FS_OK;
	if (!r->gains || !r->unstable || !r->cross)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = sweep(&c, k_lo, k_hi, n, r, err);
	r->n_gains = n;
	for (size_t g = 1; !s && g < n; g++)
		if (r->unstable[g] != r->unstable[g - 1])
			s = refine(&c, r->gains[g - 1], r->gains[g], r->unstable[g - 1],
				   rel_tol, &r->cross[r->n_cross++], err);
	fs_error ignore;
	fs_loop_set_gain(l, c.k0, &ignore);
	if (s)
		fs_rlocus_clear(r);
	return s;
}

void fs_rlocus_clear(fs_rlocus *r)
{
	free(r->gains);
	free(r->re);
	free(r->im);
	free(r->unstable);
	free(r->cross);
	memset(r, 0, sizeof *r);
}
