/*
 * test_mc.c - Monte Carlo tolerance studies (mc.h, uncertainty.h):
 * first-order propagation against the closed form of the two-mass model,
 * the Wilson and Clopper-Pearson intervals against Newcombe (1998), the
 * coverage of a known failure probability, bit-identical results for any
 * thread count and range split, the influence ranking on the Chapter VII
 * step against one-at-a-time finite differences, and the schemes.
 */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "engines/mc.h"
#include "model/preset.h"
#include "sim/run.h"
#include "test-config.h"
#include "test-util.h"
#include "engines/uncertainty.h"

#define TWO_MASS FS_TESTDATA_DIR "/mc/two-mass-mc.yaml"

static const double T = 1000, MM = 0.5; /* the two-mass thrust and motor */

/* F_max = 2 T M1 / (M1 + M_m) and its first two derivatives in M1. */
static double fmax_of(double m1) { return 2 * T * m1 / (m1 + MM); }
static double dfmax(double m1) { return 2 * T * MM / ((m1 + MM) * (m1 + MM)); }
static double d2fmax(double m1) { return -4 * T * MM / pow(m1 + MM, 3); }

static fs_config *load(const char *path)
{
	fs_config *c = malloc(sizeof *c);
	assert_non_null(c);
	assert_int_equal(fs_test_load_preset(path, c), 0);
	return c;
}

static fs_mc *study(const fs_config *c, int threads)
{
	fs_mc *mc = NULL;
	fs_error err;
	if (fs_mc_create(c, NULL, 0, &mc, &err) || fs_mc_run(mc, threads, NULL, NULL, NULL, &err))
		fail_msg("%s", err.msg);
	assert_int_equal(fs_mc_n_failed(mc), 0);
	return mc;
}

/* Must show 1: a normal tolerance sigma on M1 gives F_max with mean
 * f(M1) + f''sigma^2/2 and sd |f'| sigma (first-order propagation); the
 * test allows four standard errors of each estimate: sd/sqrt(N) for the
 * mean, sd/sqrt(2(N-1)) for the sd, plus the next order term. */
static void first_order_propagation_two_mass(void **state)
{
	(void)state;
	fs_config *c = load(TWO_MASS);
	const double m1 = 2.0, sigma = 0.02;
	const double sd_want = dfmax(m1) * sigma;                 /* 3.2 lbf */
	const double mean_want = fmax_of(m1) + 0.5 * d2fmax(m1) * sigma * sigma;
	for (int scheme = 0; scheme < 3; scheme++) {
		c->uncertainty.scheme = (fs_unc_scheme)scheme;
		fs_mc *mc = study(c, 2);
		fs_mc_stats st;
		fs_error err;
		assert_int_equal(fs_mc_metric_stats(mc, 0, &st, &err), FS_OK);
		double n = (double)st.n;
		double tol_mean = 4 * sd_want / sqrt(n);
		/* second order in sd: f''^2 sigma^4 / 2 relative to f'^2 sigma^2 */
		double tol_sd = 4 * sd_want / sqrt(2 * (n - 1)) +
				0.5 * pow(d2fmax(m1) * sigma, 2) / dfmax(m1);
		assert_int_equal(st.n, 1000);
		if (fabs(st.mean - mean_want) > tol_mean || fabs(st.sd - sd_want) > tol_sd)
			fail_msg("%s: mean %.6f (want %.6f +- %.3f), sd %.5f (want %.5f "
				 "+- %.3f)", fs_unc_scheme_name(c->uncertainty.scheme),
				 st.mean, mean_want, tol_mean, st.sd, sd_want, tol_sd);
		/* the median of a near-linear function of a normal is f(M1) */
		assert_true(fabs(st.q[1] - fmax_of(m1)) < 2 * tol_mean);
		fs_mc_free(&mc);
	}
	free(c);
}

/* Newcombe (1998), Statistics in Medicine 17:857, Table I: methods 3
 * (Wilson score) and 5 (exact, Clopper-Pearson), to four decimals. */
static void intervals_match_newcombe_1998(void **state)
{
	(void)state;
	static const struct {
		size_t x, n;
		double w_lo, w_hi, cp_lo, cp_hi;
	} t[] = {
		{81, 263, 0.2553, 0.3662, 0.2527, 0.3676},
		{15, 148, 0.0624, 0.1605, 0.0578, 0.1617},
		{0, 20, 0.0000, 0.1611, 0.0000, 0.1684},
		{1, 29, 0.0061, 0.1718, 0.0009, 0.1776},
	};
	for (size_t i = 0; i < sizeof t / sizeof t[0]; i++) {
		fs_mc_prob p;
		fs_mc_binomial_interval(t[i].x, t[i].n, &p);
		double got[4] = {p.wilson_lo, p.wilson_hi, p.cp_lo, p.cp_hi};
		double want[4] = {t[i].w_lo, t[i].w_hi, t[i].cp_lo, t[i].cp_hi};
		for (int k = 0; k < 4; k++)
			if (fabs(got[k] - want[k]) > 5.1e-5)
				fail_msg("%zu/%zu: bound %d = %.5f, Newcombe %.4f", t[i].x,
					 t[i].n, k, got[k], want[k]);
	}
}

/* Must show 2: M1 uniform on 1.8 .. 2.2 and the check F_max <= f(2.1),
 * F_max increasing in M1: the truth is P(M1 > 2.1) = 0.25.  Each sample
 * fails exactly when its M1 exceeds 2.1, and over 20 independent studies
 * (seeds 1..20) of 80 samples the 95 % Wilson interval covers 0.25 at
 * least 16 times (for a true 95 % interval, fewer than 16 has probability
 * 3e-4). */
static void interval_covers_known_failure_probability(void **state)
{
	(void)state;
	fs_config *c = load(TWO_MASS);
	fs_unc_param *p = &c->uncertainty.params[0];
	p->dist = FS_DIST_UNIFORM;
	p->has_sigma = false;
	p->has_min = p->has_max = true;
	p->min = 1.8;
	p->max = 2.2;
	c->uncertainty.samples = 80;
	int covered = 0;
	for (unsigned long seed = 1; seed <= 20; seed++) {
		c->uncertainty.seed = seed;
		fs_mc *mc = study(c, 2);
		size_t above = 0;
		for (size_t i = 0; i < fs_mc_n_samples(mc); i++)
			above += fs_mc_param(mc, i, 0) > 2.1;
		fs_mc_prob pr;
		fs_error err;
		assert_int_equal(fs_mc_check_prob(mc, 0, &pr, &err), FS_OK);
		assert_int_equal(pr.n, 80);
		assert_int_equal(pr.fails, above);
		covered += pr.wilson_lo <= 0.25 && 0.25 <= pr.wilson_hi;
		assert_true(pr.cp_lo <= pr.wilson_lo + 0.02 && pr.cp_hi >= pr.wilson_hi - 0.02);
		fs_mc_free(&mc);
	}
	if (covered < 16)
		fail_msg("the Wilson interval covered 0.25 in %d of 20 studies", covered);
	free(c);
}

/* Must show 3 (threads): the same bits for 1, 2 and 3 threads, and for
 * the index range run in three pieces put together (as MPI ranks do). */
static void bit_identical_for_any_thread_count(void **state)
{
	(void)state;
	fs_config *c = load(TWO_MASS);
	c->uncertainty.samples = 150;
	fs_mc *ref = study(c, 1);
	size_t n = fs_mc_n_samples(ref);
	for (int t = 2; t <= 3; t++) {
		fs_mc *mc = study(c, t);
		for (size_t i = 0; i < n; i++) {
			double a = fs_mc_metric(ref, i, 0), b = fs_mc_metric(mc, i, 0);
			if (memcmp(&a, &b, sizeof a))
				fail_msg("%d threads: sample %zu differs", t, i);
		}
		fs_mc_free(&mc);
	}
	/* three ranges in three studies, put into the first */
	fs_mc *part[3];
	fs_error err;
	for (int r = 0; r < 3; r++) {
		assert_int_equal(fs_mc_create(c, NULL, 0, &part[r], &err), FS_OK);
		assert_int_equal(fs_mc_set_range(part[r], n * (size_t)r / 3,
						 n * (size_t)(r + 1) / 3, &err), FS_OK);
		assert_int_equal(fs_mc_run(part[r], 2, NULL, NULL, NULL, &err), FS_OK);
	}
	for (int r = 1; r < 3; r++)
		for (size_t i = n * (size_t)r / 3; i < n * (size_t)(r + 1) / 3; i++) {
			double v = fs_mc_metric(part[r], i, 0);
			assert_int_equal(fs_mc_put(part[0], i, &v, NULL, &err), FS_OK);
		}
	fs_mc_stats a, b;
	fs_mc_metric_stats(ref, 0, &a, &err);
	fs_mc_metric_stats(part[0], 0, &b, &err);
	assert_memory_equal(&a, &b, sizeof a);
	for (int r = 0; r < 3; r++)
		fs_mc_free(&part[r]);
	fs_mc_free(&ref);
	free(c);
}

static void set_param(fs_unc_param *p, const char *path, fs_dist_kind d,
		      double tol, bool relative)
{
	memset(p, 0, sizeof *p);
	snprintf(p->path, sizeof p->path, "%s", path);
	p->dist = d;
	p->has_tol = true;
	p->tol = tol;
	p->k = 3;
	p->relative = relative;
}

static double x0_final_abs_at(const fs_config *base, const char *path, double v)
{
	fs_config *c = malloc(sizeof *c);
	*c = *base;
	char buf[160];
	snprintf(buf, sizeof buf, "%s=%.17g", path, v);
	fs_error err;
	fs_run *r = NULL;
	fs_summary s;
	if (fs_preset_set(c, buf, &err) || fs_preset_finish(c, &err) ||
	    fs_run_create(c, c->run.mode, &r, &err) || fs_run_all(r, NULL, &err))
		fail_msg("%s", err.msg);
	fs_run_summary(r, &s);
	fs_run_free(&r);
	free(c);
	return s.x0_final_abs;
}

/* Must show 4: on the Figure 7-14 step preset, the motor mass with the
 * largest tolerance (+-5 % at 3 sigma) ranks first for |x0_final|, the
 * load-cell scale (+-0.05 %) second, the stiffnesses (+-0.5 %) last; and
 * the whole Spearman ranking agrees with the one predicted independently
 * by one-at-a-time central differences |f(p + s) - f(p - s)| / 2 at each
 * parameter's own sigma s (a linear model ranks by |df/dp| sigma). */
static void ranking_on_chapter_vii_step(void **state)
{
	(void)state;
	fs_config *c = load(FS_PRESETS_DIR "/kroeger-ch7-step.yaml");
	fs_unc_spec *u = &c->uncertainty;
	static const char *const paths[] = {"vehicle.links.M1-M2.k", "motor.mass",
					    "strut.actuator_k", "sensors.force_scale"};
	set_param(&u->params[0], paths[0], FS_DIST_LOGNORMAL, 0.005, true);
	set_param(&u->params[1], paths[1], FS_DIST_NORMAL, 0.05, true);
	set_param(&u->params[2], paths[2], FS_DIST_LOGNORMAL, 0.005, true);
	set_param(&u->params[3], paths[3], FS_DIST_NORMAL, 0.0005, false);
	u->n_params = 4;
	u->samples = 160;
	u->scheme = FS_SCHEME_LHS;
	u->n_metrics = 1;
	snprintf(u->metrics[0], sizeof u->metrics[0], "x0_final_abs");
	fs_mc *mc = study(c, 0);
	int m = fs_mc_metric_index(mc, "x0_final_abs");
	fs_mc_influence inf[4];
	fs_error err;
	assert_int_equal(fs_mc_rank(mc, m, inf, &err), FS_OK);
	/* the finite-difference prediction */
	double effect[4];
	for (int p = 0; p < 4; p++) {
		const fs_unc_dist *d = fs_mc_dist(mc, p);
		double s = d->dist == FS_DIST_LOGNORMAL ? d->centre * d->sigma : d->sigma;
		effect[p] = fabs(x0_final_abs_at(c, paths[p], d->centre + s) -
				 x0_final_abs_at(c, paths[p], d->centre - s)) / 2;
	}
	int order[4] = {0, 1, 2, 3};
	for (int i = 0; i < 4; i++)
		for (int j = i + 1; j < 4; j++)
			if (effect[order[j]] > effect[order[i]]) {
				int t = order[i];
				order[i] = order[j];
				order[j] = t;
			}
	for (int i = 0; i < 4; i++)
		print_message("  %d. %-22s rho %+.3f [%+.3f, %+.3f]  (finite "
			      "differences: %d. %s, %.3g in)\n", i + 1,
			      paths[inf[i].param], inf[i].rho, inf[i].lo, inf[i].hi,
			      i + 1, paths[order[i]], effect[order[i]]);
	assert_string_equal(paths[inf[0].param], "motor.mass");
	for (int i = 2; i < 4; i++)
		assert_true(strstr(paths[inf[i].param], ".k") != NULL ||
			    strstr(paths[inf[i].param], "_k") != NULL);
	for (int i = 0; i < 4; i++)
		assert_int_equal(inf[i].param, order[i]);
	fs_mc_free(&mc);
	free(c);
}

/* The schemes: LHS puts exactly one sample in each of the N strata of
 * every dimension; Sobol through gsl_qrng gives a uniform whose mean is
 * far closer to 1/2 than sampling error; a correlation reaches the
 * samples; samples depend on (seed, i) only. */
static void schemes_and_correlation(void **state)
{
	(void)state;
	fs_config *c = load(TWO_MASS);
	fs_unc_spec *u = &c->uncertainty;
	set_param(&u->params[0], "vehicle.masses.M1.m", FS_DIST_UNIFORM, 0.1, false);
	set_param(&u->params[1], "motor.mass", FS_DIST_NORMAL, 0.03, false);
	u->n_params = 2;
	u->n_corr = 1;
	u->corr[0] = (fs_unc_corr){.a = 0, .b = 1, .rho = 0.8};
	const size_t n = 512;
	fs_error err;
	for (int sc = 0; sc < 3; sc++) {
		fs_unc_sampler *s;
		assert_int_equal(fs_unc_sampler_create(u, c, n, (fs_unc_scheme)sc, 7, &s,
						       &err), FS_OK);
		double *x = malloc(sizeof(double) * 2 * n), y[2];
		int *hits = calloc(n, sizeof(int));
		double mean = 0, sxy = 0, sxx = 0, syy = 0, my = 0;
		for (size_t i = 0; i < n; i++) {
			fs_unc_draw(s, i, x + 2 * i, &err);
			mean += x[2 * i] / (double)n;
			my += x[2 * i + 1] / (double)n;
		}
		for (size_t i = 0; i < n; i++) {
			double a = x[2 * i] - mean, b = x[2 * i + 1] - my;
			sxy += a * b, sxx += a * a, syy += b * b;
		}
		double r = sxy / sqrt(sxx * syy);
		/* uniform marginal of a normal-score correlation 0.8: Pearson
		   about 0.8 x 0.98 (the copula), within sampling error */
		if (fabs(r - 0.78) > 0.06)
			fail_msg("%s: correlation %.3f", fs_unc_scheme_name((fs_unc_scheme)sc), r);
		if (sc != FS_SCHEME_RANDOM) { /* the uncorrelated dimension 0 */
			u->n_corr = 0;
			fs_unc_sampler *s0;
			fs_unc_sampler_create(u, c, n, (fs_unc_scheme)sc, 7, &s0, &err);
			double m0 = 0;
			for (size_t i = 0; i < n; i++) {
				fs_unc_draw(s0, i, y, &err);
				m0 += y[0] / (double)n;
				size_t k = (size_t)((y[0] - 1.9) / 0.2 * (double)n);
				hits[k < n ? k : n - 1]++;
			}
			/* random sampling error of the mean: 0.2/sqrt(12 n) = 2.6e-3 */
			assert_true(fabs(m0 - 2.0) < 2e-4);
			for (size_t k = 0; sc == FS_SCHEME_LHS && k < n; k++)
				assert_int_equal(hits[k], 1);
			fs_unc_sampler_free(&s0);
			u->n_corr = 1;
		}
		/* sample 100 alone, from a fresh sampler: the same bits */
		fs_unc_sampler *s2;
		fs_unc_sampler_create(u, c, n, (fs_unc_scheme)sc, 7, &s2, &err);
		fs_unc_draw(s2, 100, y, &err);
		assert_memory_equal(y, x + 200, sizeof y);
		fs_unc_sampler_free(&s2);
		fs_unc_sampler_free(&s);
		free(x);
		free(hits);
	}
	free(c);
}

/* The section round-trips through fs_preset_save. */
static void uncertainty_saves_and_reloads(void **state)
{
	(void)state;
	fs_config *c = load(FS_PRESETS_DIR "/kroeger-ch7-tolerance.yaml");
	char path[] = "/tmp/fs-test-mc-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	fs_error err;
	assert_int_equal(fs_preset_save(c, path, &err), FS_OK);
	fs_config *d = load(path);
	remove(path);
	const fs_unc_spec *a = &c->uncertainty, *b = &d->uncertainty;
	assert_int_equal(a->n_params, b->n_params);
	assert_int_equal(a->samples, b->samples);
	assert_int_equal(a->scheme, b->scheme);
	for (int i = 0; i < a->n_params; i++) {
		assert_string_equal(a->params[i].path, b->params[i].path);
		assert_int_equal(a->params[i].dist, b->params[i].dist);
		assert_true(a->params[i].tol == b->params[i].tol);
		assert_int_equal(a->params[i].relative, b->params[i].relative);
	}
	free(c);
	free(d);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(first_order_propagation_two_mass),
		cmocka_unit_test(intervals_match_newcombe_1998),
		cmocka_unit_test(interval_covers_known_failure_probability),
		cmocka_unit_test(bit_identical_for_any_thread_count),
		cmocka_unit_test(ranking_on_chapter_vii_step),
		cmocka_unit_test(schemes_and_correlation),
		cmocka_unit_test(uncertainty_saves_and_reloads),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
