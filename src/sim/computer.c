/*
 * computer.c - the computer side of the stand (computer.h): the held
 * computer (the vehicle analog stepped with F and Fi held) and the model
 * computer (the analog with the motor on the strut, integrated exactly
 * over each period with the command held, re-anchored on every sample and
 * commanding the mean x0 of the period), docs/live.md "The computer".
 *
 * Equations: the analog is system.h's fs_analog (eqs. 6.9, B.2, the
 * point-O equation of Chapter VII); the motor on the strut is
 * M_m x_m'' = T - F, F = K_om (x_m - x_a) (Chapter VI); the mass estimate
 * is eq. 7.14 on the indicated impulse (eq. B.26).
 */
#include "sim/computer.h"
#include "sim/discrete.h"
#include "sim/expm.h"
#include "sim/system.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The model computer's mass nodes: the estimate may run past the curve's
 * total impulse (an over-reading force); the nodes cover this much more
 * burnt mass, and the estimate is held at their ends beyond. */
#define FS_COMPUTER_BURN_MARGIN 0.05
#define FS_COMPUTER_MAX_NODES 4096

struct fs_computer {
	fs_live_computer kind;
	int n, ix0;
	double h;
	double e, f, mv;
	double m0;          /* initial motor mass                          */
	double burn_coef;   /* mass burnt per unit of indicated impulse    */
	double m_min;       /* the estimate never goes below this          */
	double m_burnt;     /* the motor's mass after the curve's impulse  */
	double mass_scale;  /* 1 + sensors.mass_error                      */
	double impulse;     /* trapezoid integral of T_ind to t_k          */
	double t_ind_prev;  /* T_ind at t_{k-1}                            */
	long k;
	size_t bytes;
	/* held: x_c <- Phi x_c + Gam [F, Fi] */
	double *phi;        /* n x n                                       */
	double *gam;        /* n x 2                                       */
	double *x, *tmp;    /* n each                                      */
	/* model: y = [x_c (n), x_m, v_m], N = n + 2; one node per mass, each
	   S = N N + 4 N + 3 values: P (N x N row-major), gu, g0, g1 (N), the
	   mean-x0 row cz (N) and scalars du, d0, d1 (model_node) */
	int N;
	double kom;         /* K_om estimate                               */
	bool servo;         /* the preset's second-order actuator: y also
			       carries x_a, v_a, and the mean-x0 row is the
			       servo's inverse (model_node)                */
	double wn, zeta;    /* its natural frequency (rad/s) and damping   */
	int nn;             /* mass nodes, uniform in w = 1/M_est           */
	double w_lo, w_hi;
	size_t S;
	double *node;       /* nn x S                                      */
	double *blend;      /* S: the node interpolated at this sample     */
	double *y, *yp, *yq; /* N each: state, prediction, scratch         */
	double line[FS_COMPUTER_MAX_DELAY + 1]; /* line[j] = u_{k-1-j}    */
	long d;             /* transport delay, samples                    */
	double T_prev;      /* thrust estimate at t_{k-1}                  */
	double blend_w;     /* the w c->blend was made at (NAN: none)      */
	double *block;      /* the one allocation                          */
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

/* ------------------------------------------------------------- held */

static fs_status held_build(fs_computer *c, const fs_analog *an, fs_error *err)
{
	int n = an->n;
	size_t words = (size_t)n * (size_t)n + 2 * (size_t)n + 2 * (size_t)n;
	c->block = calloc(words, sizeof(double));
	c->bytes = sizeof *c + words * sizeof(double);
	if (!c->block)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	c->phi = c->block;
	c->gam = c->phi + (size_t)n * (size_t)n;
	c->x = c->gam + 2 * (size_t)n;
	c->tmp = c->x + n;
	fs_status s = fs_expm_hold(n, 2, an->A, an->B, c->h, 0, c->phi, c->gam);
	if (s)
		fs_error_set(err, s, "computer: discretisation of the analog "
			     "at h = %g s failed", c->h);
	return s;
}

/* ------------------------------------------------------------ model */

static void servo_row(const fs_computer *c, const double *A, const double *B,
		      const double *P, const double *gu, const double *g0,
		      const double *g1, const double *Ph, const double *G,
		      const double *G1, double *cz, double *sc);

/* The node at motor mass 1/w: the exact discretisation over h of
 *   x_c' = A x_c + B_F F + B_i f (T - F),  F = K (x_m - u),
 *   x_m' = v_m,  v_m' = w (T - F),  z' = x0,  z(0) = 0,
 * u held, T(s) = T0 + T1 s / h (a first-order hold), into
 *   y(h) = P y + gu u + g0 T0 + g1 T1,
 *   mean x0 = z(h) / h = cz y + du u + d0 T0 + d1 T1. */
static fs_status model_node(const fs_computer *c, const fs_analog *an, double w,
			    double *out)
{
	int n = c->n, N = c->N, Na = N + 1, iz = N, ixm = n, ivm = n + 1;
	int ixa = n + 2, iva = n + 3;
	double K = c->kom;
	double *A = calloc((size_t)Na * (size_t)Na, sizeof(double));
	double *B = calloc((size_t)Na * 2, sizeof(double));
	double *Ph = calloc((size_t)Na * (size_t)Na, sizeof(double));
	double *G = calloc((size_t)Na * 4, sizeof(double));
	fs_status s = A && B && Ph && G ? FS_OK : FS_ERR_NOMEM;
	/* the compensation's weight h = 1 / (M_v + f M^) (docs/fidelity.md) */
	double hw = 1.0 / (c->mv + c->f / w);
	if (!s) {
		for (int i = 0; i < n; i++) {
			for (int j = 0; j < n; j++)
				A[i * Na + j] = an->A[i * n + j];
			double bf = an->B[2 * i] + hw * an->Bh[2 * i];
			double bi = an->B[2 * i + 1] + hw * an->Bh[2 * i + 1];
			double kf = K * (bf - c->f * bi); /* dF of K (x_m - u) */
			A[i * Na + ixm] = kf;
			if (c->servo)
				A[i * Na + ixa] = -kf;
			else
				B[i * 2] = -kf;
			B[i * 2 + 1] = c->f * bi;
		}
		A[ixm * Na + ivm] = 1;
		A[ivm * Na + ixm] = -K * w;
		if (c->servo) {
			/* x_a'' = wn^2 (u - x_a) - 2 zeta wn x_a' */
			A[ivm * Na + ixa] = K * w;
			A[ixa * Na + iva] = 1;
			A[iva * Na + ixa] = -c->wn * c->wn;
			A[iva * Na + iva] = -2 * c->zeta * c->wn;
			B[iva * 2] = c->wn * c->wn;
		} else {
			B[ivm * 2] = K * w;
		}
		B[ivm * 2 + 1] = w;
		A[iz * Na + c->ix0] = 1;
		s = fs_expm_hold(Na, 2, A, B, c->h, 1, Ph, G);
	}
	if (!s) {
		double *P = out, *gu = P + N * N, *g0 = gu + N, *g1 = g0 + N;
		double *cz = g1 + N, *sc = cz + N, rh = 1.0 / c->h;
		const double *G1 = G + (size_t)Na * 2; /* the first-order block */
		for (int i = 0; i < N; i++) {
			for (int j = 0; j < N; j++)
				P[i * N + j] = Ph[i * Na + j];
			gu[i] = G[i * 2];
			g0[i] = G[i * 2 + 1];
			g1[i] = G1[i * 2 + 1];
			cz[i] = Ph[iz * Na + i] * rh;
		}
		sc[0] = G[iz * 2] * rh;
		sc[1] = G[iz * 2 + 1] * rh;
		sc[2] = G1[iz * 2 + 1] * rh;
		if (c->servo)
			servo_row(c, A, B, P, gu, g0, g1, Ph, G, G1, cz, sc);
	}
	free(A), free(B), free(Ph), free(G);
	return s;
}

/* The servo's inverse over one period (docs/live.md, "The servo in the
 * computer"): the actuator obeys u = x_a + (2 zeta / wn) x_a' + x_a'' / wn^2
 * at every instant, so the held u that makes x_a follow the analog's x0
 * over the period is the period's mean of x0 + (2 zeta / wn) x0' +
 * x0'' / wn^2:
 *   Q = mean x0 + (2 zeta / wn) (x0(h) - x0(0)) / h
 *       + (x0'(h) - x0'(0)) / (wn^2 h),
 * x0' = a y + b_T T (the augmented system's x0 row), all linear in y, u,
 * T0, T1; written over the mean row cz, sc (the ideal actuator's Q is the
 * mean alone). */
static void servo_row(const fs_computer *c, const double *A, const double *B,
		      const double *P, const double *gu, const double *g0,
		      const double *g1, const double *Ph, const double *G,
		      const double *G1, double *cz, double *sc)
{
	int N = c->N, Na = N + 1, i0 = c->ix0;
	double rh = 1.0 / c->h, k1 = 2 * c->zeta / c->wn * rh;
	double k2 = rh / (c->wn * c->wn);
	const double *a = A + (size_t)i0 * (size_t)Na; /* x0' = a y + b_T T */
	double bT = B[i0 * 2 + 1];
	double au = 0, a0 = 0, a1 = 0;
	for (int j = 0; j < N; j++) {
		/* a (P - I) */
		double apj = -a[j];
		for (int i = 0; i < N; i++)
			apj += a[i] * P[i * N + j];
		cz[j] += k1 * (Ph[i0 * Na + j] - (j == i0)) + k2 * apj;
		au += a[j] * gu[j];
		a0 += a[j] * g0[j];
		a1 += a[j] * g1[j];
	}
	sc[0] += k1 * G[i0 * 2] + k2 * au;
	sc[1] += k1 * G[i0 * 2 + 1] + k2 * a0;
	sc[2] += k1 * G1[i0 * 2 + 1] + k2 * (a1 + bT);
}

/* Relative distance of the mean of nodes a and b from the exact m, block
 * by block (P, the input columns, the mean row), the largest. */
static double node_gap(const fs_computer *c, const double *a, const double *b,
		       const double *m)
{
	size_t N = (size_t)c->N, cut[5] = {0, N * N, N * N + 3 * N, c->S - 3, c->S};
	double worst = 0;
	for (int p = 0; p < 4; p++) {
		double diff = 0, ref = 0;
		for (size_t k = cut[p]; k < cut[p + 1]; k++) {
			diff = fmax(diff, fabs(0.5 * (a[k] + b[k]) - m[k]));
			ref = fmax(ref, fabs(m[k]));
		}
		worst = fmax(worst, ref > 0 ? diff / ref : diff);
	}
	return worst;
}

/* The nodes over [w_lo, w_hi], uniform in w, refined until the midpoints
 * are within tol (linear interpolation errs as the spacing squared). */
static fs_status model_nodes(fs_computer *c, const fs_analog *an, double tol,
			     fs_error *err)
{
	size_t S = c->S;
	double *mid = calloc(S, sizeof(double));
	if (!mid)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	int K = c->w_hi > c->w_lo ? 4 : 0;
	fs_status s = FS_OK;
	for (;;) {
		free(c->node);
		c->nn = K + 1;
		c->node = calloc(S * (size_t)c->nn, sizeof(double));
		if (!c->node) {
			s = FS_ERR_NOMEM;
			break;
		}
		for (int i = 0; !s && i <= K; i++) {
			double w = K ? c->w_lo + (c->w_hi - c->w_lo) * i / K : c->w_lo;
			s = model_node(c, an, w, c->node + S * (size_t)i);
		}
		double worst = 0;
		for (int i = 0; !s && i < K; i++) {
			double w = c->w_lo + (c->w_hi - c->w_lo) * (i + 0.5) / K;
			s = model_node(c, an, w, mid);
			if (!s)
				worst = fmax(worst, node_gap(c, c->node + S * (size_t)i,
							   c->node + S * (size_t)(i + 1), mid));
		}
		if (s || worst <= tol || K + 1 >= FS_COMPUTER_MAX_NODES)
			break;
		int next = (int)ceil(K * sqrt(worst / tol) * 1.15);
		K = next > K ? next : 2 * K;
		if (K + 1 > FS_COMPUTER_MAX_NODES)
			K = FS_COMPUTER_MAX_NODES - 1;
	}
	free(mid);
	if (s)
		return fs_error_set(err, s, "computer: discretisation of the motor "
				    "model at h = %g s failed (%s)", c->h, fs_strerror(s));
	return FS_OK;
}

static fs_status model_build(fs_computer *c, const fs_analog *an,
			     const fs_config *cfg, const fs_thrust *th, fs_error *err)
{
	c->kom = cfg->live.kom > 0 ? cfg->live.kom : cfg->model.kom;
	c->servo = cfg->actuator.kind == FS_ACT_SECOND_ORDER;
	c->wn = 2 * 3.14159265358979323846 * cfg->actuator.bandwidth_hz;
	c->zeta = cfg->actuator.zeta;
	c->N = c->n + (c->servo ? 4 : 2);
	size_t N = (size_t)c->N;
	c->S = N * N + 4 * N + 3;
	/* the estimate's range: from the full motor to past burnout */
	double total = fs_thrust_total_impulse(th);
	double burnt = isfinite(total) && total > 0
		       ? c->burn_coef * total * (1 + FS_COMPUTER_BURN_MARGIN) : 0;
	double m_end = c->mass_scale * (c->m0 - burnt);
	if (!(m_end > c->m_min))
		m_end = c->m_min;
	c->w_lo = 1.0 / (c->mass_scale * c->m0);
	c->w_hi = 1.0 / m_end;
	double tb = fs_thrust_burn_end(th) - fmax(0.0, fs_thrust_burn_start(th));
	double steps = isfinite(tb) && tb > 0 ? ceil(tb / c->h) : 1;
	fs_status s = model_nodes(c, an, FS_DSTEP_MASS_TOL / steps, err);
	if (s)
		return s;
	size_t words = c->S + 3 * N;
	c->block = calloc(words, sizeof(double));
	if (!c->block)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	c->blend = c->block;
	c->y = c->blend + c->S;
	c->yp = c->y + N;
	c->yq = c->yp + N;
	c->bytes = sizeof *c + (words + c->S * (size_t)c->nn) * sizeof(double);
	return FS_OK;
}

/* ----------------------------------------------------------- common */

static fs_status computer_build(fs_computer *c, const fs_system *sys,
				const fs_config *cfg, fs_error *err)
{
	int nmax = fs_system_dim(sys);
	fs_analog an;
	an.A = malloc(sizeof(double) * (size_t)nmax * (size_t)nmax);
	an.B = malloc(sizeof(double) * (size_t)nmax * 2);
	/* the model computer carries reference.compensation (its nodes are
	   per mass); the held one refuses a compensated stand */
	an.Bh = c->kind == FS_LIVE_COMPUTER_MODEL ? calloc((size_t)nmax * 2, sizeof(double))
						  : NULL;
	fs_status s = an.A && an.B && (an.Bh || c->kind != FS_LIVE_COMPUTER_MODEL)
			? fs_system_analog(sys, &an, err)
			: fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s) {
		c->n = an.n;
		c->ix0 = an.ix0;
		c->e = an.e;
		c->f = an.f;
		c->mv = an.mv;
		const fs_deplete *d = &cfg->model.motor;
		c->m0 = d->m0;
		c->burn_coef = burn_coefficient(d, fs_system_thrust(sys));
		c->m_min = 1e-6 * d->m0;
		c->mass_scale = 1 + cfg->sensors.mass_error;
		double total = fs_thrust_total_impulse(fs_system_thrust(sys));
		c->m_burnt = isfinite(total) && total > 0 ? c->m0 - c->burn_coef * total : c->m0;
		if (!(c->m_burnt > c->m_min))
			c->m_burnt = c->m_min;
		s = c->kind == FS_LIVE_COMPUTER_MODEL
		    ? model_build(c, &an, cfg, fs_system_thrust(sys), err)
		    : held_build(c, &an, err);
	}
	free(an.A);
	free(an.B);
	free(an.Bh);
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
	c->kind = cfg->live.computer;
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

fs_status fs_computer_set_delay(fs_computer *c, long samples)
{
	if (samples < 0 || samples > FS_COMPUTER_MAX_DELAY)
		return FS_ERR_INPUT;
	c->d = samples;
	fs_computer_reset(c);
	return FS_OK;
}

void fs_computer_reset(fs_computer *c)
{
	if (c->kind == FS_LIVE_COMPUTER_MODEL)
		memset(c->y, 0, sizeof(double) * (size_t)c->N);
	else
		memset(c->x, 0, sizeof(double) * (size_t)c->n);
	memset(c->line, 0, sizeof c->line);
	c->T_prev = 0;
	c->blend_w = NAN;
	c->impulse = 0;
	c->t_ind_prev = 0;
	c->k = 0;
}

/* Steps 1 and 2 (both computers): the mass estimate, T_ind, x_r''. */
static double estimate(fs_computer *c, double F, double a, fs_computer_out *out)
{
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
	return m;
}

static void held_step(fs_computer *c, double F, double fi, fs_computer_out *out)
{
	out->x0 = c->x[c->ix0];
	out->x0_cmd = out->x0;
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
}

/* The node interpolated linearly in w at this sample's estimate, into
 * c->blend (the estimate is held at the nodes' ends beyond them). */
static void model_blend(fs_computer *c, double m)
{
	size_t S = c->S;
	if (c->nn < 2) {
		memcpy(c->blend, c->node, sizeof(double) * S);
		return;
	}
	double w = fmin(fmax(1.0 / m, c->w_lo), c->w_hi);
	if (w == c->blend_w) /* before ignition and after burnout */
		return;
	c->blend_w = w;
	double x = (w - c->w_lo) / (c->w_hi - c->w_lo) * (c->nn - 1);
	int i = (int)x;
	if (i > c->nn - 2)
		i = c->nn - 2;
	double l = x - i;
	const double *a = c->node + S * (size_t)i, *b = a + S;
	if (l < 1e-13) {
		memcpy(c->blend, a, sizeof(double) * S);
		return;
	}
	for (size_t k = 0; k < S; k++)
		c->blend[k] = a[k] + l * (b[k] - a[k]);
}

/* y_out = P y + gu u + g0 T0 + g1 T1 (the blended node). */
static void model_advance(const fs_computer *c, const double *y, double u,
			  double T0, double T1, double *yo)
{
	int N = c->N;
	const double *P = c->blend, *gu = P + N * N, *g0 = gu + N, *g1 = g0 + N;
	for (int i = 0; i < N; i++) {
		const double *row = P + (size_t)i * (size_t)N;
		double acc = gu[i] * u + g0[i] * T0 + g1[i] * T1;
		for (int j = 0; j < N; j++)
			acc += row[j] * y[j];
		yo[i] = acc;
	}
}

/* The model computer's sample on an explicit state (y: N values, *T_prev,
 * line: d + 1 values, all updated): the command u_k; *x0_now the
 * analog's x0 at t_k.  first: no slope yet (the first sample). */
static double model_core(fs_computer *c, double F, double a, double xa, double m,
			 double *y, double *T_prev, double *line, bool first,
			 double *x0_now)
{
	int N = c->N, n = c->n;
	long d = c->d;
	model_blend(c, m);
	/* the thrust estimate and its slope (T1 = h dT/dt, backward) */
	double T0 = F + m * a, T1 = first ? 0.0 : T0 - *T_prev;
	*T_prev = T0;
	/* re-anchor the motor on the strut: x_a(t_k) is the command that
	   acted over the period that ends now, u_{k-1-d}; a servo's is its
	   measured position (the model's own when none is measured) */
	if (c->servo && isfinite(xa))
		y[n + 2] = xa;
	y[n] = F / c->kom + (c->servo ? y[n + 2] : line[d]);
	*x0_now = y[c->ix0];
	/* predict through the d committed commands u_{k-d} .. u_{k-1} */
	const double *yp = y;
	double *p0 = c->yp, *p1 = c->yq;
	for (long j = 0; j < d; j++) {
		model_advance(c, yp, line[d - 1 - j], T0 + (double)j * T1, T1, p0);
		yp = p0;
		double *t = p0;
		p0 = p1;
		p1 = t;
	}
	/* the command whose hold over period d has the analog's mean x0 */
	const double *cz = c->blend + N * N + 3 * N, *sc = cz + N;
	double mx = sc[1] * (T0 + (double)d * T1) + sc[2] * T1;
	for (int i = 0; i < N; i++)
		mx += cz[i] * yp[i];
	double u = mx / (1 - sc[0]);
	/* advance with the command that acts now */
	double u_now = d ? line[d - 1] : u;
	model_advance(c, y, u_now, T0, T1, c->yp);
	memcpy(y, c->yp, sizeof(double) * (size_t)N);
	memmove(line + 1, line, sizeof(double) * (size_t)d);
	line[0] = u;
	return u;
}

static void model_step(fs_computer *c, double F, double a, double xa, double m,
		       fs_computer_out *out)
{
	out->x0_cmd = model_core(c, F, a, xa, m, c->y, &c->T_prev, c->line, c->k == 0,
				 &out->x0);
}

fs_status fs_computer_step(fs_computer *c, double F, double a,
			   fs_computer_out *out)
{
	return fs_computer_step_lvdt(c, F, a, NAN, out);
}

fs_status fs_computer_step_lvdt(fs_computer *c, double F, double a, double x_a,
				fs_computer_out *out)
{
	if (!isfinite(F) || !isfinite(a))
		return FS_ERR_INPUT;
	double m = estimate(c, F, a, out);
	if (c->kind == FS_LIVE_COMPUTER_MODEL)
		model_step(c, F, a, x_a, m, out);
	else
		held_step(c, F, c->f * m * a, out);
	c->k++;
	return FS_OK;
}

/* ------------------------------------------------- the sampled loop */

/* The rig model of the loop: the motor on the strut (mass m, K_om), the
 * actuator ideal (x_a = the command acting) or the preset's servo. */
typedef struct {
	int np;             /* 2: x_m, v_m; 4: and x_a, v_a                */
	double phi[16], gam[4];
	double K, m, sf, sa;
	double gain;        /* on the command as the rig receives it       */
	long dp;            /* the rig's transport delay, samples          */
} loop_plant;

static fs_status plant_make(const fs_computer *c, const fs_config *cfg, double m,
			    loop_plant *p)
{
	bool servo = cfg->actuator.kind == FS_ACT_SECOND_ORDER;
	int np = p->np = servo ? 4 : 2;
	/* the rig as the preset knows it: an identified K_om (live.kom) is
	   the best knowledge of its strut */
	double A[16] = {0}, B[4] = {0};
	double K = p->K = cfg->live.kom > 0 ? cfg->live.kom : cfg->model.kom;
	p->m = m;
	p->sf = 1 + cfg->sensors.force_scale;
	p->sa = 1 + cfg->sensors.accel_scale;
	A[0 * np + 1] = 1;
	A[1 * np + 0] = -K / m;
	if (servo) {
		double w = 2 * 3.14159265358979323846 * cfg->actuator.bandwidth_hz;
		double z = cfg->actuator.zeta;
		A[1 * np + 2] = K / m;
		A[2 * np + 3] = 1;
		A[3 * np + 2] = -w * w;
		A[3 * np + 3] = -2 * z * w;
		B[3] = w * w;
	} else {
		B[1] = K / m;
	}
	return fs_expm_hold(np, 1, A, B, c->h, 0, p->phi, p->gam);
}

int fs_computer_loop_dim(const fs_computer *c, const fs_config *cfg, long rig_delay)
{
	int np = cfg->actuator.kind == FS_ACT_SECOND_ORDER ? 4 : 2;
	int nc = c->kind == FS_LIVE_COMPUTER_MODEL ? c->N + 1 : c->n;
	long L = rig_delay > c->d ? rig_delay : c->d;
	return np + nc + (int)L + 1;
}

/* One period of the closed loop with no thrust, z -> zo (linear in z):
 * [plant (np) | computer (held: x_c; model: y, T_prev) | line (L + 1)],
 * line[j] = u_{k-1-j}, L the longer of the computer's delay d (what it
 * predicts through) and the rig's dp (what the rig does). */
static void loop_step(fs_computer *c, const loop_plant *p, const double *z,
		      double *zo, double *work)
{
	int np = p->np, nc = c->kind == FS_LIVE_COMPUTER_MODEL ? c->N + 1 : c->n;
	long d = c->d, dp = p->dp, L = dp > d ? dp : d;
	const double *pl = z, *cs = z + np, *ln = z + np + nc;
	double xa = np == 4 ? pl[2] : p->gain * ln[dp];
	double Ft = p->K * (pl[0] - xa), F = p->sf * Ft, a = -p->sa * Ft / p->m;
	double mhat = c->mass_scale * p->m, u;
	double *cso = zo + np, *lno = zo + np + nc;
	memcpy(cso, cs, sizeof(double) * (size_t)nc);
	memcpy(lno, ln, sizeof(double) * (size_t)(L + 1));
	if (c->kind == FS_LIVE_COMPUTER_MODEL) {
		double x0;
		u = model_core(c, F, a, np == 4 ? pl[2] : NAN, mhat, cso, cso + c->N,
			       lno, false, &x0);
	} else {
		int n = c->n;
		double fi = c->f * mhat * a;
		u = cs[c->ix0];
		for (int i = 0; i < n; i++) {
			double acc = c->gam[2 * i] * F + c->gam[2 * i + 1] * fi;
			for (int j = 0; j < n; j++)
				acc += c->phi[(size_t)i * (size_t)n + (size_t)j] * cs[j];
			work[i] = acc;
		}
		memcpy(cso, work, sizeof(double) * (size_t)n);
	}
	/* the whole line shifts (model_core shifted its first d + 1) */
	for (long j = L; j > 0; j--)
		lno[j] = ln[j - 1];
	lno[0] = u;
	/* the rig moves by gain x the command; the computer's line keeps
	   what it wrote */
	double u_act = p->gain * (dp ? ln[dp - 1] : u);
	for (int i = 0; i < np; i++) {
		double acc = p->gam[i] * u_act;
		for (int j = 0; j < np; j++)
			acc += p->phi[i * np + j] * pl[j];
		zo[i] = acc;
	}
}

fs_status fs_computer_loop(fs_computer *c, const fs_config *cfg, double m_plant,
			   double *A, fs_error *err)
{
	return fs_computer_loop_gain(c, cfg, m_plant, 1.0, -1, A, err);
}

fs_status fs_computer_loop_gain(fs_computer *c, const fs_config *cfg, double m_plant,
				double gain, long rig_delay, double *A, fs_error *err)
{
	if (!(m_plant > 0) || !isfinite(m_plant))
		return fs_error_set(err, FS_ERR_INPUT, "computer loop: the motor "
				    "mass must be positive (got %g)", m_plant);
	loop_plant p;
	fs_status s = plant_make(c, cfg, m_plant, &p);
	p.gain = gain;
	p.dp = rig_delay < 0 ? c->d : rig_delay;
	if (s)
		return fs_error_set(err, s, "computer loop: discretisation of the "
				    "rig at h = %g s failed", c->h);
	int dim = fs_computer_loop_dim(c, cfg, p.dp);
	double *z = calloc(3 * (size_t)dim, sizeof(double));
	if (!z)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double *zo = z + dim, *work = zo + dim;
	for (int j = 0; j < dim; j++) {
		memset(z, 0, sizeof(double) * (size_t)dim);
		z[j] = 1;
		loop_step(c, &p, z, zo, work);
		for (int i = 0; i < dim; i++)
			A[(size_t)i * (size_t)dim + (size_t)j] = zo[i];
	}
	free(z);
	fs_computer_reset(c); /* its scratch was used */
	return FS_OK;
}

void fs_computer_burn_masses(const fs_computer *c, double *m_full, double *m_burnt)
{
	*m_full = c->m0;
	*m_burnt = c->m_burnt;
}

fs_live_computer fs_computer_which(const fs_computer *c) { return c->kind; }
int fs_computer_dim(const fs_computer *c) { return c->n; }
double fs_computer_period(const fs_computer *c) { return c->h; }
long fs_computer_samples(const fs_computer *c) { return c->k; }
long fs_computer_delay(const fs_computer *c) { return c->d; }
int fs_computer_mass_nodes(const fs_computer *c)
{
	return c->kind == FS_LIVE_COMPUTER_MODEL ? c->nn : 1;
}
const double *fs_computer_state(const fs_computer *c)
{
	return c->kind == FS_LIVE_COMPUTER_MODEL ? c->y : c->x;
}
size_t fs_computer_footprint(const fs_computer *c) { return c->bytes; }

void fs_computer_free(fs_computer **pc)
{
	if (!pc || !*pc)
		return;
	free((*pc)->block);
	free((*pc)->node);
	free(*pc);
	*pc = NULL;
}
