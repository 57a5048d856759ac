/*
 * discrete.c - the exact discrete steppers of discrete.h: the computer side
 * (fs_computer) and the whole-system stepper for offline runs (fs_dstep).
 */
#include "discrete.h"
#include "expm.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ============================================================ computer */

struct fs_computer {
	int n, ix0;
	double h;
	double e, f, mv;
	double m0;          /* initial motor mass                          */
	double burn_coef;   /* mass burnt per unit of indicated impulse    */
	double m_min;       /* the estimate never goes below this          */
	double mass_scale;  /* 1 + sensors.mass_error                      */
	double *phi;        /* n x n                                       */
	double *gam;        /* n x 2                                       */
	double *x, *tmp;    /* n each                                      */
	double impulse;     /* trapezoid integral of T_ind to t_k          */
	double t_ind_prev;  /* T_ind at t_{k-1}                            */
	long k;
	size_t bytes;
};

/* Mass burnt per unit of impulse, from the model's depletion law. */
static double burn_coefficient(const fs_deplete *d, const fs_thrust *th)
{
	double total = fs_thrust_total_impulse(th);
	double burn = fs_thrust_burn_end(th) - fs_thrust_burn_start(th);
	switch (d->kind) {
	case FS_DEPLETE_ISP:
		return 1.0 / (d->isp_s * d->g);
	case FS_DEPLETE_PROPELLANT:
		return total > 0 && isfinite(total) ? d->m_prop / total : 0;
	case FS_DEPLETE_BURN_RATE:
		return total > 0 && isfinite(burn) ? d->burn_rate * burn / total : 0;
	default:
		return 0;
	}
}

static fs_status computer_build(fs_computer *c, const fs_system *sys,
				const fs_config *cfg, fs_error *err)
{
	int nmax = fs_system_dim(sys);
	fs_analog an;
	an.A = malloc(sizeof(double) * (size_t)nmax * (size_t)nmax);
	an.B = malloc(sizeof(double) * (size_t)nmax * 2);
	fs_status s = an.A && an.B ? fs_system_analog(sys, &an, err)
			: fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s) {
		int n = an.n;
		c->n = n;
		c->ix0 = an.ix0;
		c->e = an.e;
		c->f = an.f;
		c->mv = an.mv;
		size_t words = (size_t)n * (size_t)n + 2 * (size_t)n + 2 * (size_t)n;
		c->phi = calloc(words, sizeof(double));
		c->bytes = sizeof *c + words * sizeof(double);
		if (!c->phi)
			s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	if (!s) {
		c->gam = c->phi + (size_t)c->n * (size_t)c->n;
		c->x = c->gam + 2 * (size_t)c->n;
		c->tmp = c->x + c->n;
		s = fs_expm_hold(c->n, 2, an.A, an.B, c->h, 0, c->phi, c->gam);
		if (s)
			fs_error_set(err, s, "computer: discretisation of the analog "
				     "at h = %g s failed", c->h);
	}
	if (!s) {
		const fs_deplete *d = &cfg->model.motor;
		c->m0 = d->m0;
		c->burn_coef = burn_coefficient(d, fs_system_thrust(sys));
		c->m_min = 1e-6 * d->m0;
		c->mass_scale = 1 + cfg->sensors.mass_error;
	}
	free(an.A);
	free(an.B);
	return s;
}

fs_status fs_computer_create(const fs_config *cfg, double h_s,
			     fs_computer **out, fs_error *err)
{
	*out = NULL;
	if (!(h_s > 0) || !isfinite(h_s))
		return fs_error_set(err, FS_ERR_INPUT,
			"computer: sample period must be a positive time in s "
			"(got %g)", h_s);
	fs_computer *c = calloc(1, sizeof *c);
	if (!c)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	c->h = h_s;
	fs_system *sys = NULL;
	fs_status s = fs_system_create(cfg, FS_MODE_STAND, &sys, err);
	if (!s)
		s = computer_build(c, sys, cfg, err);
	fs_system_free(&sys);
	if (s) {
		fs_computer_free(&c);
		return s;
	}
	fs_computer_reset(c);
	*out = c;
	return FS_OK;
}

void fs_computer_reset(fs_computer *c)
{
	memset(c->x, 0, sizeof(double) * (size_t)c->n);
	c->impulse = 0;
	c->t_ind_prev = 0;
	c->k = 0;
}

fs_status fs_computer_step(fs_computer *c, double F, double a,
			   fs_computer_out *out)
{
	if (!isfinite(F) || !isfinite(a))
		return FS_ERR_INPUT;
	/* eq. 7.14 with the trapezoid rule closed in M_est:
	   I_k = I_{k-1} + h/2 (T_{k-1} + F + f M a),  M = s (m0 - c I_k) */
	double half = c->k > 0 ? 0.5 * c->h : 0.0;
	double base = c->impulse + half * (c->t_ind_prev + F);
	double sc = c->mass_scale, bc = c->burn_coef;
	double m = sc * (c->m0 - bc * base) / (1 + sc * bc * half * c->f * a);
	if (!(m > c->m_min))
		m = c->m_min;
	double fi = c->f * m * a;
	double t_ind = F + fi;
	c->impulse = base + half * fi;
	c->t_ind_prev = t_ind;
	out->mass_est = m;
	out->impulse = c->impulse;
	out->T_ind = t_ind;
	out->xdd_r = c->e * t_ind / c->mv;
	out->x0 = c->x[c->ix0];
	/* x_c <- Phi x_c + Gam [F, Fi] */
	int n = c->n;
	const double *phi = c->phi, *gam = c->gam, *x = c->x;
	double *y = c->tmp;
	for (int i = 0; i < n; i++) {
		const double *row = phi + (size_t)i * (size_t)n;
		double acc = gam[2 * i] * F + gam[2 * i + 1] * fi;
		for (int j = 0; j < n; j++)
			acc += row[j] * x[j];
		y[i] = acc;
	}
	c->tmp = c->x;
	c->x = y;
	c->k++;
	out->x0_cmd = y[c->ix0];
	return FS_OK;
}

int fs_computer_dim(const fs_computer *c) { return c->n; }
double fs_computer_period(const fs_computer *c) { return c->h; }
long fs_computer_samples(const fs_computer *c) { return c->k; }
const double *fs_computer_state(const fs_computer *c) { return c->x; }
size_t fs_computer_footprint(const fs_computer *c) { return c->bytes; }

void fs_computer_free(fs_computer **pc)
{
	if (!pc || !*pc)
		return;
	free((*pc)->phi);
	free(*pc);
	*pc = NULL;
}
