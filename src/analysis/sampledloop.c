/*
 * sampledloop.c - the live computer's discrete closed loop (sampledloop.h):
 * its matrix from fs_computer_loop, eigenvalues by GSL's nonsymmetric
 * solver (Francis QR), the worst over the burn's masses, and the critical
 * period by bisection.
 */
#include "analysis/sampledloop.h"
#include "sim/computer.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "analysis/loop.h"
#include "analysis/margins.h"
#include "analysis/standloop.h"

#include <stdio.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>

/* The largest |lambda| of the dim x dim matrix A (overwritten), and that
 * eigenvalue. */
static fs_status spectral_radius(int dim, double *A, double *rho, double complex *lam)
{
	gsl_matrix_view m = gsl_matrix_view_array(A, (size_t)dim, (size_t)dim);
	gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)dim);
	gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)dim);
	if (!ev || !w) {
		gsl_vector_complex_free(ev);
		gsl_eigen_nonsymm_free(w);
		return FS_ERR_NOMEM;
	}
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int rc = gsl_eigen_nonsymm(&m.matrix, ev, w);
	gsl_set_error_handler(old);
	*rho = 0;
	for (int i = 0; !rc && i < dim; i++) {
		gsl_complex z = gsl_vector_complex_get(ev, (size_t)i);
		double r = hypot(GSL_REAL(z), GSL_IMAG(z));
		if (r > *rho) {
			*rho = r;
			*lam = GSL_REAL(z) + I * GSL_IMAG(z);
		}
	}
	gsl_vector_complex_free(ev);
	gsl_eigen_nonsymm_free(w);
	return rc ? FS_ERR_SOLVER : FS_OK;
}

/* The worst spectral radius over the burn's masses of c's loop with the
 * rig's gain on the command; out (when not NULL) gets it all. */
static fs_status radius(fs_computer *c, const fs_config *cfg, double h_s, double gain,
			long rig_delay, double *rho_out, fs_sampledloop *out, fs_error *err)
{
	int dim = fs_computer_loop_dim(c, cfg, rig_delay);
	double *A = malloc(sizeof(double) * (size_t)dim * (size_t)dim);
	if (!A)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double m_full, m_burnt;
	fs_computer_burn_masses(c, &m_full, &m_burnt);
	int nm = m_burnt < m_full ? FS_SAMPLEDLOOP_MASSES : 1;
	fs_status s = FS_OK;
	*rho_out = -1;
	for (int i = 0; !s && i < nm; i++) {
		double w = 1 / m_full + (1 / m_burnt - 1 / m_full) * (nm > 1 ? (double)i / (nm - 1) : 0);
		double rho = 0;
		double complex lam = 0;
		s = fs_computer_loop_gain(c, cfg, 1 / w, gain, rig_delay, A, err);
		if (!s && spectral_radius(dim, A, &rho, &lam))
			s = fs_error_set(err, FS_ERR_SOLVER, "sampled loop: the eigenvalues "
					 "at h = %g s did not converge", h_s);
		if (!s && rho > *rho_out) {
			*rho_out = rho;
			if (out) {
				out->dim = dim;
				out->rho = rho;
				out->mass = 1 / w;
				double complex sp = clog(lam) / h_s;
				out->pole_re = creal(sp);
				out->pole_im = fabs(cimag(sp));
			}
		}
	}
	free(A);
	return s;
}

static fs_status make_computer(const fs_config *cfg, double h_s, long delay,
			       fs_computer **c, fs_error *err)
{
	fs_status s = fs_computer_create(cfg, h_s, c, err);
	if (!s && fs_computer_set_delay(*c, delay))
		s = fs_error_set(err, FS_ERR_INPUT, "sampled loop: a delay of %ld "
				 "samples is outside 0..%d", delay, FS_COMPUTER_MAX_DELAY);
	if (s)
		fs_computer_free(c);
	return s;
}

fs_status fs_sampledloop_eval(const fs_config *cfg, double h_s, long delay,
			      fs_sampledloop *out, fs_error *err)
{
	memset(out, 0, sizeof *out);
	out->h = h_s;
	out->delay = delay;
	out->computer = cfg->live.computer;
	fs_computer *c = NULL;
	fs_status s = make_computer(cfg, h_s, delay, &c, err);
	double rho;
	if (!s)
		s = radius(c, cfg, h_s, 1.0, -1, &rho, out, err);
	fs_computer_free(&c);
	if (s)
		return s;
	out->growth_per_s = log(out->rho) / h_s;
	out->stable = out->rho < 1;
	return FS_OK;
}

/* The gain (from 1 towards `to`) at which the loop first loses stability,
 * by a geometric scan of FS_SAMPLEDLOOP_GAIN_STEPS and bisection to 1e-4;
 * `to` itself when it never does. */
static fs_status gain_limit(fs_computer *c, const fs_config *cfg, double h_s,
			    double to, double *k, fs_error *err)
{
	double prev = 1, rho = 0;
	fs_status s = FS_OK;
	*k = to;
	for (int i = 1; i <= FS_SAMPLEDLOOP_GAIN_STEPS; i++) {
		double g = pow(to, (double)i / FS_SAMPLEDLOOP_GAIN_STEPS);
		if ((s = radius(c, cfg, h_s, g, -1, &rho, NULL, err)))
			return s;
		if (rho < 1) {
			prev = g;
			continue;
		}
		double lo = prev, hi = g; /* stable at lo, not at hi */
		while (fabs(hi / lo - 1) > 1e-4) {
			double mid = sqrt(lo * hi);
			if ((s = radius(c, cfg, h_s, mid, -1, &rho, NULL, err)))
				return s;
			if (rho < 1)
				lo = mid;
			else
				hi = mid;
		}
		*k = 0.5 * (lo + hi);
		return FS_OK;
	}
	return FS_OK;
}

fs_status fs_sampledloop_margins(const fs_config *cfg, double h_s, long delay,
				 fs_sampledloop_margin *m, fs_error *err)
{
	fs_computer *c = NULL;
	fs_status s = make_computer(cfg, h_s, delay, &c, err);
	if (!s)
		s = gain_limit(c, cfg, h_s, FS_SAMPLEDLOOP_GAIN_MAX, &m->gain_up, err);
	if (!s)
		s = gain_limit(c, cfg, h_s, 1 / FS_SAMPLEDLOOP_GAIN_MAX, &m->gain_down, err);
	m->delay_margin = -1;
	for (long d = delay + 1; !s && d <= delay + FS_SAMPLEDLOOP_DELAY_MAX; d++) {
		double rho; /* a delay the computer does not know of */
		s = radius(c, cfg, h_s, 1.0, d, &rho, NULL, err);
		if (!s && rho >= 1) {
			m->delay_margin = d - delay;
			break;
		}
	}
	fs_computer_free(&c);
	return s;
}

fs_status fs_sampledloop_critical(const fs_config *cfg, long delay, double lo_s,
				  double hi_s, double rel_tol, double *tc, fs_error *err)
{
	if (!(lo_s > 0 && hi_s > lo_s && rel_tol > 0))
		return fs_error_set(err, FS_ERR_INPUT, "sampled loop: the critical "
				    "period needs 0 < LO < HI and a positive tolerance "
				    "(got %g:%g, %g)", lo_s, hi_s, rel_tol);
	fs_sampledloop r;
	fs_status s = fs_sampledloop_eval(cfg, lo_s, delay, &r, err);
	if (s)
		return s;
	*tc = lo_s;
	if (!r.stable)
		return FS_ERR_RANGE;
	if ((s = fs_sampledloop_eval(cfg, hi_s, delay, &r, err)))
		return s;
	*tc = hi_s;
	if (r.stable)
		return FS_ERR_RANGE;
	double lo = lo_s, hi = hi_s;
	while (hi - lo > rel_tol * lo) {
		double mid = sqrt(lo * hi);
		if ((s = fs_sampledloop_eval(cfg, mid, delay, &r, err)))
			return s;
		if (r.stable)
			lo = mid;
		else
			hi = mid;
	}
	*tc = 0.5 * (lo + hi);
	return FS_OK;
}

/* Is the continuous stand loop (the analog continuous, cfg's actuator)
 * stable?  From its closed-loop poles (margins.h). */
static fs_status continuous_stable(const fs_config *cfg, bool *stable, fs_error *err)
{
	fs_loop *loop = NULL;
	fs_margins m;
	fs_status s = fs_standloop_create(cfg, 0, &loop, err);
	if (!s)
		s = fs_margins_compute(loop, NULL, &m, err);
	fs_loop_free(&loop);
	if (s)
		return s;
	*stable = m.closed_loop_stable;
	fs_margins_clear(&m);
	return FS_OK;
}

/* The largest |pole| (rad/s) of the continuous stand loop, open and
 * closed: its fastest mode. */
static fs_status fastest_mode(const fs_config *cfg, double *w, fs_error *err)
{
	fs_loop *loop = NULL;
	*w = 0;
	fs_status s = fs_standloop_create(cfg, 0, &loop, err);
	for (int k = 0; !s && k < 2; k++) {
		double *p = NULL;
		size_t n = 0;
		s = k ? fs_loop_closed_loop_poles(loop, &p, &n, err)
		      : fs_loop_open_loop_poles(loop, &p, &n, err);
		for (size_t i = 0; !s && i < n; i++)
			if (hypot(p[2 * i], p[2 * i + 1]) > *w)
				*w = hypot(p[2 * i], p[2 * i + 1]);
		free(p);
	}
	fs_loop_free(&loop);
	return s;
}

fs_status fs_sampledloop_band(const fs_config *cfg, double h_s, long delay,
			      double *tu, double *tc, fs_error *err)
{
	*tu = *tc = 0;
	fs_sampledloop r;
	double w = 0;
	fs_status s = fastest_mode(cfg, &w, err);
	if (s)
		return s;
	/* aliasing needs a mode near the Nyquist frequency pi / T: below a
	   tenth of the period at which the fastest reaches it, none can */
	double foot = h_s / FS_SAMPLEDLOOP_BAND_SPAN;
	if (w > 0 && FS_SAMPLEDLOOP_BAND_RESOLVED * 3.14159265358979323846 / w > foot)
		foot = FS_SAMPLEDLOOP_BAND_RESOLVED * 3.14159265358979323846 / w;
	/* the grid is 10^(i / STEPS) s, the same for every h_s, so that every
	   rate finds the same band and the same critical period; upwards from
	   its foot, to the first unstable period (a period's loop costs more
	   the longer it is) */
	const double n = FS_SAMPLEDLOOP_BAND_STEPS;
	double i0 = floor(n * log10(foot)) + 1;
	double i1 = ceil(n * log10(h_s)) - 1, prev = 0;
	for (double i = i0; !s && i <= i1; i++) {
		double t = pow(10, i / n);
		if (!(t < h_s))
			break;
		if ((s = fs_sampledloop_eval(cfg, t, delay, &r, err)))
			return s;
		if (r.stable) {
			prev = t;
			continue;
		}
		*tu = t;
		if (prev == 0) /* unstable at the grid's foot: no critical period */
			return FS_OK;
		s = fs_sampledloop_critical(cfg, delay, prev, t, 1e-3, tc, err);
		return s == FS_ERR_RANGE ? FS_OK : s;
	}
	return s;
}

/* The refusal of a loop stable at h_s only past a band of unstable
 * shorter periods (tu the longest of them, tc the critical period). */
static void band_refusal(const fs_config *cfg, double h_s, long delay, double tu,
			 double tc, char *why, size_t n)
{
	int k = snprintf(why, n, "the sampled loop (%s computer, T = %g s, delay %ld "
			 "samples) is stable at this period only past a band of "
			 "unstable shorter ones (unstable at T = %.4g s): the stand's "
			 "modes fall between the samples and its stability hangs on "
			 "their exact frequencies, which no rig keeps; ",
			 fs_live_computer_names[cfg->live.computer], h_s, delay, tu);
	char *rest = why + (k > 0 && (size_t)k < n ? k : 0);
	size_t left = k > 0 && (size_t)k < n ? n - (size_t)k : 0;
	if (tc > 0)
		snprintf(rest, left, "raise live.rate above %.0f Hz (critical period "
			 "%.4g s)", 1.0 / tc, tc);
	else
		snprintf(rest, left, "no rate up to %g Hz is stable throughout: shorten "
			 "the delay (live.delay_samples)", FS_SAMPLEDLOOP_BAND_SPAN / h_s);
}

fs_status fs_sampledloop_arming(const fs_config *cfg, const char *preset, double h_s,
				long delay, fs_sampledloop *out, bool *ok, char *why,
				size_t n, fs_error *err)
{
	*why = 0;
	fs_status s = fs_sampledloop_eval(cfg, h_s, delay, out, err);
	if (s)
		return s;
	*ok = out->stable;
	double tu = 0, tc = 0;
	bool cont = true;
	if (*ok && (s = fs_sampledloop_band(cfg, h_s, delay, &tu, &tc, err)))
		return s;
	if (*ok && tu > 0 && (s = continuous_stable(cfg, &cont, err)))
		return s;
	if (*ok && tu > 0 && cont) {
		*ok = false;
		band_refusal(cfg, h_s, delay, tu, tc, why, n);
		return FS_OK;
	}
	if (*ok && tu == 0)
		return FS_OK;
	const char *name = fs_live_computer_names[cfg->live.computer];
	int k = snprintf(why, n, "the sampled loop (%s computer, T = %g s, delay %ld "
			 "samples) is unstable: spectral radius %.6f, growth %.3g /s at "
			 "%.4g Hz (`flightstand margins --preset %s --live --set "
			 "live.rate=%g`); ", name, h_s, delay, out->rho, out->growth_per_s,
			 out->pole_im / (2 * 3.14159265358979323846), preset, 1 / h_s);
	if (*ok) /* stable here, unstable below, and the continuous loop too */
		k = snprintf(why, n, "the sampled loop (%s computer, T = %g s) is "
			     "stable at this period but not at shorter ones (T = %.4g s): ",
			     name, h_s, tu);
	*ok = false;
	char *rest = why + (k > 0 && (size_t)k < n ? k : 0);
	size_t left = k > 0 && (size_t)k < n ? n - (size_t)k : 0;
	if (tu == 0 && (s = continuous_stable(cfg, &cont, err)))
		return s;
	if (!cont) {
		snprintf(rest, left, "the continuous stand loop is unstable too "
			 "(`flightstand margins --preset %s`): no sample rate helps; "
			 "change the actuator (a faster servo) or the stabilizer", preset);
		return FS_OK;
	}
	if (cfg->live.computer == FS_LIVE_COMPUTER_HELD) {
		fs_config m = *cfg;
		m.live.computer = FS_LIVE_COMPUTER_MODEL;
		fs_sampledloop alt;
		if ((s = fs_sampledloop_eval(&m, h_s, delay, &alt, err)))
			return s;
		if (alt.stable) {
			snprintf(rest, left, "use live.computer: model (spectral radius "
				 "%.6f at this rate)", alt.rho);
			return FS_OK;
		}
	}
	s = fs_sampledloop_critical(cfg, delay, 1e-3 * h_s, h_s, 1e-3, &tc, err);
	if (s == FS_ERR_RANGE)
		snprintf(rest, left, "no rate up to %g Hz is stable with this delay: "
			 "shorten the delay (live.delay_samples)", 1e3 / h_s);
	else if (!s)
		snprintf(rest, left, "raise live.rate above %.0f Hz (critical period "
			 "%.4g s)", 1.0 / tc, tc);
	return s == FS_ERR_RANGE ? FS_OK : s;
}
