/*
 * standloop.c - the stand's actuator loop as an fs_loop and the sample-period
 * study (standloop.h).
 */
#include "analysis/standloop.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <complex.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_linalg.h>

#include "sim/integrate.h"
#include "sim/system.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

typedef struct {
	int n;
	double *A, *B, *C; /* open loop, row-major */
} open_loop;

static void open_loop_clear(open_loop *o)
{
	free(o->A);
	memset(o, 0, sizeof *o);
}

static fs_status open_loop_get(const fs_config *cfg, double t, open_loop *o,
			       fs_error *err)
{
	memset(o, 0, sizeof *o);
	fs_config c = *cfg;
	c.run.mode = FS_MODE_STAND;
	fs_system *sys;
	fs_status s = fs_system_create(&c, FS_MODE_STAND, &sys, err);
	if (s)
		return s;
	int n = fs_system_dim(sys);
	o->n = n;
	o->A = malloc(sizeof(double) * (size_t)(n * n + 2 * n));
	if (!o->A)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	else {
		o->B = o->A + n * n;
		o->C = o->B + n;
		s = fs_system_open_loop(sys, t, o->A, o->B, o->C, err);
	}
	fs_system_free(&sys);
	if (s)
		open_loop_clear(o);
	return s;
}

fs_status fs_standloop_create(const fs_config *cfg, double t_s, fs_loop **out,
			      fs_error *err)
{
	*out = NULL;
	open_loop o;
	fs_status s = open_loop_get(cfg, t_s, &o, err);
	if (s)
		return s;
	/* unity negative feedback: L = −C (sI − A)^-1 B; the sign goes into C
	   so that the loop's own gain stays 1 for the caller to set */
	for (int i = 0; i < o.n; i++)
		o.C[i] = -o.C[i];
	s = fs_loop_create_ss(o.n, o.A, o.B, o.C, 0.0, out, err);
	open_loop_clear(&o);
	if (s)
		fs_loop_free(out);
	return s;
}

fs_status fs_standloop_create_sampled(const fs_config *cfg, double t_s,
				      double ts_s, fs_hold hold, double delay_s,
				      fs_loop **out, fs_error *err)
{
	fs_status s = fs_standloop_create(cfg, t_s, out, err);
	if (!s)
		s = fs_loop_set_sampling(*out, ts_s, hold, err);
	if (!s && delay_s > 0)
		s = fs_loop_set_delay(*out, delay_s, err);
	if (s)
		fs_loop_free(out);
	return s;
}

/* Stable: every closed-loop pole inside the unit circle. */
static fs_status stable_at(const fs_config *cfg, fs_hold hold, double frac,
			   double ts, bool *stable, fs_error *err)
{
	fs_loop *l;
	fs_status s = fs_standloop_create_sampled(cfg, 0, ts, hold, frac * ts, &l, err);
	if (s)
		return s;
	double *p = NULL;
	size_t n = 0;
	s = fs_loop_closed_loop_poles(l, &p, &n, err);
	*stable = true;
	for (size_t i = 0; !s && i < n; i++)
		if (hypot(p[2 * i], p[2 * i + 1]) >= 1.0)
			*stable = false;
	free(p);
	fs_loop_free(&l);
	return s;
}

fs_status fs_standloop_critical_period(const fs_config *cfg, fs_hold hold,
				       double delay_frac, double ts_lo,
				       double ts_hi, double rel_tol,
				       double *ts_crit, fs_error *err)
{
	bool st_lo, st_hi;
	fs_status s = stable_at(cfg, hold, delay_frac, ts_lo, &st_lo, err);
	if (!s)
		s = stable_at(cfg, hold, delay_frac, ts_hi, &st_hi, err);
	if (s)
		return s;
	if (!st_lo) {
		*ts_crit = ts_lo;
		return fs_error_set(err, FS_ERR_RANGE,
			"sampled stand loop unstable already at T = %g s", ts_lo);
	}
	if (st_hi) {
		*ts_crit = ts_hi;
		return fs_error_set(err, FS_ERR_RANGE,
			"sampled stand loop still stable at T = %g s", ts_hi);
	}
	while (ts_hi - ts_lo > rel_tol * ts_hi) {
		double mid = sqrt(ts_lo * ts_hi);
		bool st;
		if ((s = stable_at(cfg, hold, delay_frac, mid, &st, err)))
			return s;
		if (st)
			ts_lo = mid;
		else
			ts_hi = mid;
	}
	*ts_crit = ts_lo;
	return FS_OK;
}

/* ---------------------------------------------------- time simulation */

typedef struct {
	const open_loop *o;
	double u; /* the held actuator command */
} held;

static int held_rhs(double t, const double *y, double *yd, void *ud)
{
	(void)t;
	const held *h = ud;
	int n = h->o->n;
	for (int i = 0; i < n; i++) {
		double acc = h->o->B[i] * h->u;
		const double *row = h->o->A + (size_t)i * (size_t)n;
		for (int j = 0; j < n; j++)
			acc += row[j] * y[j];
		yd[i] = acc;
	}
	return 0;
}

static int held_jac(double t, double *J, void *ud)
{
	(void)t;
	const held *h = ud;
	memcpy(J, h->o->A, sizeof(double) * (size_t)(h->o->n * h->o->n));
	return 0;
}

static double output(const open_loop *o, const double *y)
{
	double v = 0;
	for (int i = 0; i < o->n; i++)
		v += o->C[i] * y[i];
	return v;
}

/* Integrates from t0 to t1 with the command held at h->u. */
static fs_status hold(fs_integ *in, held *h, double t0, double t1, double *y,
		      fs_error *err)
{
	(void)h;
	if (t1 <= t0)
		return FS_OK;
	fs_status s = fs_integ_init(in, t0, y, NULL, 0, err);
	return s ? s : fs_integ_advance(in, t1, y, err);
}

fs_status fs_standloop_simulate(const fs_config *cfg, double ts, double delay,
				int n_periods, double *growth, fs_error *err)
{
	if (!(ts > 0) || !(delay >= 0) || n_periods < 8)
		return fs_error_set(err, FS_ERR_INPUT,
			"sampled simulation: need T > 0, delay >= 0, >= 8 periods");
	open_loop o;
	fs_status s = open_loop_get(cfg, 0, &o, err);
	if (s)
		return s;
	int n = o.n, lag = (int)floor(delay / ts);
	double frac = delay - lag * ts; /* applied frac after a sample */
	double *y = calloc((size_t)n, sizeof(double));
	double *queue = calloc((size_t)lag + 2, sizeof(double));
	held h = {&o, 0};
	fs_integ *in = NULL;
	fs_integ_opts opt = {1e-9, 1e-15, 0, 1000000, 0};
	if (!y || !queue)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_integ_create(n, held_rhs, held_jac, NULL, &h, &opt, &in, err);
	int ix0 = -1; /* C picks x0 itself here (open_loop_get, not negated) */
	for (int i = 0; i < n; i++)
		if (o.C[i] == 1.0)
			ix0 = i;
	if (!s && ix0 >= 0)
		y[ix0] = 1.0; /* the disturbance */
	double first = 0, last = 0;
	for (int k = 0; !s && k < n_periods; k++) {
		double t = k * ts, yk = output(&o, y);
		if (k < n_periods / 4)
			first = fmax(first, fabs(yk));
		if (k >= n_periods - n_periods / 4)
			last = fmax(last, fabs(yk));
		/* the sample taken now is applied lag periods and frac later */
		memmove(queue + 1, queue, sizeof(double) * (size_t)(lag + 1));
		queue[0] = yk;
		s = hold(in, &h, t, t + frac, y, err);
		h.u = queue[lag];
		if (!s)
			s = hold(in, &h, t + frac, t + ts, y, err);
	}
	*growth = first > 0 ? last / first : INFINITY;
	fs_integ_free(&in);
	free(y);
	free(queue);
	open_loop_clear(&o);
	return s;
}

/* ------------------------------------------------ Kroeger's form, 8.2 */

/* I(jw) = e_x0' (jw − A_aa)^-1 b_F over the analog's states, where b_F is
 * each analog row's coefficient of F (its x_m column over K_om). */
static double complex analog_response(const open_loop *o, const int *idx, int na,
				      int ix0, int ixm, double kom, double w,
				      gsl_matrix_complex *M, gsl_vector_complex *b,
				      gsl_vector_complex *x, gsl_permutation *perm)
{
	int n = o->n, row0 = -1;
	for (int i = 0; i < na; i++) {
		for (int j = 0; j < na; j++) {
			double a = o->A[idx[i] * n + idx[j]];
			gsl_matrix_complex_set(M, (size_t)i, (size_t)j,
				gsl_complex_rect(-a, i == j ? w : 0));
		}
		gsl_vector_complex_set(b, (size_t)i,
			gsl_complex_rect(o->A[idx[i] * n + ixm] / kom, 0));
		if (idx[i] == ix0)
			row0 = i;
	}
	int sgn;
	if (gsl_linalg_complex_LU_decomp(M, perm, &sgn) ||
	    gsl_linalg_complex_LU_solve(M, perm, b, x) || row0 < 0)
		return NAN;
	gsl_complex v = gsl_vector_complex_get(x, (size_t)row0);
	return GSL_REAL(v) + I * GSL_IMAG(v);
}

fs_status fs_standloop_kroeger(const fs_config *cfg, double t, const double *w,
			       size_t n, double *ai, double *ag, double *ah,
			       double *ajh, fs_error *err)
{
	fs_config c = *cfg;
	c.actuator.kind = FS_ACT_IDEAL; /* the analog alone; G is applied below */
	fs_system *sys;
	fs_status s = fs_system_create(&c, FS_MODE_STAND, &sys, err);
	if (s)
		return s;
	open_loop o = {0};
	o.n = fs_system_dim(sys);
	o.A = malloc(sizeof(double) * (size_t)(o.n * o.n + 2 * o.n));
	int *idx = malloc(sizeof(int) * (size_t)o.n);
	int ixm = fs_system_state_index(sys, "x_m"), ivm = fs_system_state_index(sys, "v_m");
	int ix0 = fs_system_state_index(sys, "x0"), na = 0;
	double mm = fs_system_motor_mass(sys, t), kom = cfg->model.kom;
	if (!o.A || !idx)
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	/* the loop broken at the actuator: x0 no longer feeds F back, so the
	   analog block alone is I(s) (the Jacobian would close the strut loop
	   once more) */
	if (!s) {
		o.B = o.A + o.n * o.n;
		o.C = o.B + o.n;
		s = fs_system_open_loop(sys, t, o.A, o.B, o.C, err);
	}
	for (int i = 0; !s && i < o.n; i++)
		if (i != ixm && i != ivm)
			idx[na++] = i;
	size_t nalloc = na ? (size_t)na : 1;
	fs_gsl_errors_off();
	gsl_matrix_complex *M = gsl_matrix_complex_alloc(nalloc, nalloc);
	gsl_vector_complex *b = gsl_vector_complex_alloc(nalloc);
	gsl_vector_complex *x = gsl_vector_complex_alloc(nalloc);
	gsl_permutation *perm = gsl_permutation_alloc(nalloc);
	if (!s && (!na || !M || !b || !x || !perm))
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double wa = 2 * M_PI * cfg->actuator.bandwidth_hz, za = cfg->actuator.zeta;
	for (size_t k = 0; !s && k < n; k++) {
		double complex Iw = analog_response(&o, idx, na, ix0, ixm, kom, w[k], M, b,
						    x, perm);
		double complex G = cfg->actuator.kind == FS_ACT_SECOND_ORDER
				   ? wa * wa / (wa * wa - w[k] * w[k] + 2 * I * za * wa * w[k])
				   : 1.0;
		double complex H = kom / (kom - mm * w[k] * w[k]);
		double complex KIG = kom * Iw * G;
		ai[k] = cabs(Iw);
		ag[k] = cabs(G);
		ah[k] = cabs(H);
		ajh[k] = cabs(KIG / (KIG + 1) * H);
	}
	gsl_matrix_complex_free(M);
	gsl_vector_complex_free(b);
	gsl_vector_complex_free(x);
	gsl_permutation_free(perm);
	free(idx);
	free(o.A);
	fs_system_free(&sys);
	return s;
}
