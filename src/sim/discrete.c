/*
 * discrete.c - the exact discrete stepper of discrete.h: the whole system
 * of a mode for offline runs (fs_dstep), with the stand's computer
 * continuous or sampled (the held computer folded into the state, or a
 * computer.h object called each sample).
 */
#include "sim/discrete.h"
#include "sim/expm.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ============================================================== dstep */

/* Breakpoints closer to a sample than this fraction of h are on it. */
#define FS_DSTEP_GRID_EPS 1e-9
/* Mass nodes above which the stepper halves its internal step instead,
 * and the most internal steps per output sample. */
#define FS_DSTEP_NODE_BUDGET 1024
#define FS_DSTEP_MAX_SUB 64
/* First node spacing: relative change of w = 1/M_m per node interval. */
#define FS_DSTEP_FIRST_DW 0.02
/* Entries after the last node that the step kernel may read (and drop). */
#define FS_DSTEP_PAD 4

typedef struct {
	long k;          /* sample interval [t_k, t_{k+1}] it falls in        */
	double tau;      /* its time, s                                       */
	double *gam;     /* (deg + 1) x N: response to (r/sigma)^j / j! of the
			    thrust from tau to t_{k+1}, sigma = t_{k+1} - tau */
} event;

struct fs_dstep {
	const fs_system *sys;
	double h_out;    /* output period                                    */
	int sub;         /* internal steps per output sample: h = h_out/sub  */
	double step_tol; /* per-step transition tolerance: mass_tol / N_burn */
	const fs_thrust *th;
	int n;           /* the system's states                              */
	int N;           /* stepped states: n, or n + 3 (sampled computer)   */
	int ni;          /* input columns                                    */
	int deg;         /* thrust polynomial degree: 1, or 3 for Steffen    */
	double h, duration;
	fs_dstep_opts opts;
	/* mass nodes, ascending in w = 1/M_m */
	int nn;
	double *w;
	int ncol;             /* N + (deg + 1) ni                          */
	/* thrust columns: b0, b1 (x w = 1/M_m), b2 (x g = 1/(M_v + M_m)),
	   those that are not zero, so that Gam depends on the mass only
	   through A (an O(h) effect) and not through the weights */
	int nthr, thr_kind[4];
	double *thr_vec;      /* nthr x n                                  */
	double mv;
	double *m;            /* nn x [Phi | Gam] column-major N x ncol    */
	/* off-grid breakpoints, by time */
	event *ev;
	int nev, next_ev;
	/* knots of the thrust (breakpoints, and table knots), ascending */
	double *knot;
	size_t nknot, next_knot;
	/* the thrust on the knot interval next_knot (from knot[next_knot - 1],
	   or 0, to knot[next_knot], or past the end) as a polynomial in
	   u = (s - poly_c) / poly_L, made once per interval */
	size_t poly_k;
	double poly_c, poly_rL, poly_hL, poly_q[4]; /* 1/L, h/L */
	/* sampled computer */
	fs_analog an;
	int ix0;              /* the analog's x0 in the stand state        */
	bool ideal;           /* ideal actuator: x0 actual = held command  */
	int ixa;              /* a servo's x_a among the states, else -1   */
	long delay;           /* the computer's transport delay, samples   */
	double line[FS_COMPUTER_MAX_DELAY + 1]; /* line[j] = u_{k-1-j}     */
	double *rest;         /* command_input: the node before ignition   */
	/* state */
	double *buf;          /* the one block z, z1 and tmp live in       */
	void (*kernel)(int, int, const double *restrict, const double *restrict,
		       double, const double *restrict, double *restrict);
	double *z, *z1, *tmp;  /* z, z1: [state | input coefficients] */
	long k;
	int cursor;           /* node interval of the last step            */
	fs_dstep_stats st;
};

static double *dzalloc(size_t n)
{
	return calloc(n ? n : 1, sizeof(double));
}

/* The command comes from outside the analog's rows (a computer object, or
 * the caller): those rows stand still. */
static bool own_command(const fs_dstep *d)
{
	return d->opts.computer || d->opts.command_input;
}

/* A (N x N) and B (N x ni) of the stepped system at motor mass mm. */
static void step_coeffs(const fs_dstep *d, double mm, double *A, double *B)
{
	int n = d->n, N = d->N, ni = d->ni, nis = fs_system_n_inputs(d->sys);
	double *As = malloc(sizeof(double) * (size_t)n * (size_t)n);
	double *Bs = malloc(sizeof(double) * (size_t)n * (size_t)nis);
	memset(A, 0, sizeof(double) * (size_t)N * (size_t)N);
	memset(B, 0, sizeof(double) * (size_t)N * (size_t)ni);
	if (!As || !Bs) {
		free(As), free(Bs);
		A[0] = NAN; /* surfaces as a discretisation failure */
		return;
	}
	fs_system_coeffs(d->sys, mm, As, Bs);
	bool analog[2 * FS_ANALOG_MAX + 8] = {false};
	for (int i = 0; d->opts.sampled_computer && i < d->an.n; i++)
		analog[d->an.state[i]] = true;
	/* the thrust columns, each weighted per step by 1, w or g; then the
	   sensor columns (continuous analog only: sampled, they are in u_h) */
	for (int r = 0; r < n; r++) {
		if (analog[r])
			continue;
		for (int c = 0; c < n; c++)
			A[r * N + c] = As[r * n + c];
		for (int q = 0; q < d->nthr; q++)
			B[r * ni + q] = d->thr_vec[(size_t)q * (size_t)n + (size_t)r];
		for (int k = d->nthr; k < ni; k++)
			B[r * ni + k] = Bs[r * nis + 1 + (k - d->nthr)];
	}
	if (d->opts.sampled_computer) {
		/* plant rows: the actuator command is the held y_h (n + 2) */
		int ix0 = d->an.state[d->an.ix0];
		for (int r = 0; r < n; r++)
			if (!analog[r]) {
				A[r * N + n + 2] = As[r * n + ix0];
				A[r * N + ix0] = 0;
			}
		/* analog rows: the analog alone, fed by the held u_h (n, n + 1);
		   with a computer object they stay zero (its own states are
		   copied in at each sample) */
		int na = own_command(d) ? 0 : d->an.n;
		for (int i = 0; i < na; i++) {
			int r = d->an.state[i];
			for (int j = 0; j < na; j++)
				A[r * N + d->an.state[j]] = d->an.A[i * na + j];
			A[r * N + n] = d->an.B[2 * i];
			A[r * N + n + 1] = d->an.B[2 * i + 1];
		}
	}
	free(As), free(Bs);
}

static size_t gam_size(const fs_dstep *d)
{
	return (size_t)(d->deg + 1) * (size_t)d->N * (size_t)d->ni;
}

/* Phi, Gam at motor mass 1/w for period h. */
static fs_status discretise_at(fs_dstep *d, double w, double h, int ni,
			       double *phi, double *gam)
{
	size_t NN = (size_t)d->N * (size_t)d->N;
	double *A = malloc(sizeof(double) * NN);
	double *B = malloc(sizeof(double) * (size_t)d->N * (size_t)d->ni);
	fs_status s = A && B ? FS_OK : FS_ERR_NOMEM;
	if (!s) {
		step_coeffs(d, 1.0 / w, A, B);
		if (ni < d->ni) /* only the first ni columns (the thrust's) */
			for (int i = 0; i < d->N; i++)
				for (int j = 0; j < ni; j++)
					B[i * ni + j] = B[i * d->ni + j];
		s = fs_expm_hold(d->N, ni, A, B, h, d->deg, phi, gam);
		d->st.expms++;
	}
	free(A), free(B);
	return s;
}

/* A node is the step matrix [Phi | Gam_0 .. Gam_deg] column-major, N rows
 * and ncol = N + (deg + 1) ni columns: the layout the step kernel reads. */
static size_t node_size(const fs_dstep *d)
{
	return (size_t)d->N * (size_t)(d->N + (d->deg + 1) * d->ni);
}

/* Phi (row-major) and gam ((deg + 1) blocks of N x ni) into node m. */
static void to_node(const fs_dstep *d, const double *ph, const double *ga, double *m)
{
	int N = d->N, ni = d->ni;
	for (int r = 0; r < N; r++) {
		for (int c = 0; c < N; c++)
			m[(size_t)c * N + r] = ph[(size_t)r * N + c];
		for (int j = 0; j <= d->deg; j++)
			for (int c = 0; c < ni; c++)
				m[(size_t)(N + j * ni + c) * N + r] =
					ga[(size_t)j * N * ni + (size_t)r * ni + c];
	}
}

/* The exact node at w (period h). */
static fs_status node_at(fs_dstep *d, double w, double *m)
{
	size_t NN = (size_t)d->N * (size_t)d->N;
	double *ph = dzalloc(NN), *ga = dzalloc(gam_size(d));
	fs_status s = ph && ga ? discretise_at(d, w, d->h, d->ni, ph, ga) : FS_ERR_NOMEM;
	if (!s)
		to_node(d, ph, ga, m);
	free(ph), free(ga);
	return s;
}

/* Relative infinity-norm distance of x from m, for the Phi columns and
 * for the Gam columns, whichever is larger; x = (a + b)/2 when b is not
 * NULL, else a. */
static double node_err(const fs_dstep *d, const double *a, const double *b,
		       const double *m)
{
	int N = d->N, nc = d->N + (d->deg + 1) * d->ni;
	double worst = 0;
	for (int part = 0; part < 2; part++) {
		int c0 = part ? N : 0, c1 = part ? nc : N;
		double diff = 0, ref = 0;
		for (int r = 0; r < N; r++) {
			double dr = 0, rr = 0;
			for (int c = c0; c < c1; c++) {
				size_t k = (size_t)c * N + r;
				double x = b ? 0.5 * (a[k] + b[k]) : a[k];
				dr += fabs(x - m[k]);
				rr += fabs(m[k]);
			}
			diff = fmax(diff, dr);
			ref = fmax(ref, rr);
		}
		worst = fmax(worst, ref > 0 ? diff / ref : diff);
	}
	return worst;
}

/* Phi and Gam as functions of w on [w_lo, w_hi]: the Chebyshev
 * interpolant through p + 1 exact discretisations (first-kind points,
 * barycentric form).  They are analytic in w and the burn changes w by a
 * few per cent, so a low degree is exact to rounding; the interpolant is
 * checked against exact discretisations at the ends and the middle and
 * its degree doubled until it agrees within tol_step / 4.  It feeds the
 * linear nodes of the stepper, so that a fine node spacing costs no extra
 * exponentials. */
#define FS_DSTEP_CHEB_START 4
#define FS_DSTEP_CHEB_MAX 32

typedef struct {
	int p;              /* degree                                    */
	double x[FS_DSTEP_CHEB_MAX + 1], bw[FS_DSTEP_CHEB_MAX + 1];
	double *val;        /* (p + 1) nodes                             */
} cheb;

static fs_status cheb_build(fs_dstep *d, cheb *c, int p, double lo, double hi)
{
	size_t S = node_size(d);
	c->p = p;
	free(c->val);
	c->val = dzalloc(S * (size_t)(p + 1));
	if (!c->val)
		return FS_ERR_NOMEM;
	fs_status s = FS_OK;
	for (int i = 0; !s && i <= p; i++) {
		double th = M_PI * (2 * i + 1) / (2.0 * (p + 1));
		c->x[i] = 0.5 * (lo + hi) + 0.5 * (hi - lo) * cos(th);
		c->bw[i] = (i % 2 ? -1.0 : 1.0) * sin(th);
		s = node_at(d, c->x[i], c->val + S * (size_t)i);
	}
	return s;
}

static void cheb_eval(const fs_dstep *d, const cheb *c, double w, double *m)
{
	size_t S = node_size(d);
	double q[FS_DSTEP_CHEB_MAX + 1], sum = 0;
	for (int i = 0; i <= c->p; i++)
		if (w == c->x[i]) {
			memcpy(m, c->val + S * (size_t)i, sizeof(double) * S);
			return;
		}
	for (int i = 0; i <= c->p; i++) {
		q[i] = c->bw[i] / (w - c->x[i]);
		sum += q[i];
	}
	for (size_t k = 0; k < S; k++)
		m[k] = 0;
	for (int i = 0; i <= c->p; i++) {
		const double *v = c->val + S * (size_t)i;
		double qi = q[i] / sum;
		for (size_t k = 0; k < S; k++)
			m[k] += qi * v[k];
	}
}

static fs_status cheb_make(fs_dstep *d, cheb *c, double lo, double hi)
{
	size_t S = node_size(d);
	double *ex = dzalloc(S), *ap = dzalloc(S);
	fs_status s = ex && ap ? FS_OK : FS_ERR_NOMEM;
	const double at[3] = {lo, 0.5 * (lo + hi), hi};
	for (int p = FS_DSTEP_CHEB_START; !s; p *= 2) {
		s = cheb_build(d, c, p, lo, hi);
		double e = 0;
		for (int k = 0; !s && k < 3; k++) {
			s = node_at(d, at[k], ex);
			cheb_eval(d, c, at[k], ap);
			e = fmax(e, node_err(d, ap, NULL, ex));
		}
		if (s || e <= 0.25 * d->step_tol || 2 * p > FS_DSTEP_CHEB_MAX) {
			d->st.mass_err = fmax(d->st.mass_err, e);
			break;
		}
	}
	free(ex), free(ap);
	return s;
}

/* The nodes over [w_lo, w_hi], uniform in w, into d->w and d->m: linear
 * interpolation errs as the spacing squared, so a failed check of the
 * interval midpoints predicts the count that passes.  FS_ERR_RANGE (no
 * message) when that count passes budget: the caller sub-steps. */
static fs_status make_nodes(fs_dstep *d, double w_lo, double w_hi, int budget,
			    fs_error *err)
{
	size_t S = node_size(d);
	double *mid = dzalloc(S);
	cheb cb = {0};
	fs_status s = mid ? FS_OK : FS_ERR_NOMEM;
	bool burn = w_hi > w_lo;
	if (!s && burn)
		s = cheb_make(d, &cb, w_lo, w_hi);
	/* counted in double: a burn that takes the mass out of range
	   (thrust.peak = 1e300) must not overflow the int (docs/robustness.md) */
	double kd = burn ? ceil((w_hi - w_lo) / w_lo / FS_DSTEP_FIRST_DW) : 0;
	if (!s && !(kd >= 0 && kd <= 1e6)) {
		free(mid);
		free(cb.val);
		return fs_error_set(err, FS_ERR_INPUT, "discrete: the motor mass "
				    "leaves the range the integrator can follow over "
				    "the burn (1/mass from %g to %g); check thrust.peak "
				    "and the motor's mass and depletion", w_lo, w_hi);
	}
	int K = (int)kd;
	for (int tries = 0; !s; tries++) {
		free(d->w), free(d->m);
		d->w = dzalloc((size_t)K + 1);
		/* zeroed, with the FS_DSTEP_PAD entries the kernel may read */
		d->m = dzalloc(S * ((size_t)K + 1) + FS_DSTEP_PAD);
		if (!d->w || !d->m) {
			s = FS_ERR_NOMEM;
			break;
		}
		d->nn = K + 1;
		for (int i = 0; !s && i <= K; i++) {
			d->w[i] = !K ? w_lo : i == K ? w_hi : w_lo + (w_hi - w_lo) * i / K;
			if (burn)
				cheb_eval(d, &cb, d->w[i], d->m + S * (size_t)i);
			else
				s = node_at(d, d->w[i], d->m + S * (size_t)i);
		}
		double worst = 0;
		for (int i = 0; !s && i < K; i++) {
			cheb_eval(d, &cb, 0.5 * (d->w[i] + d->w[i + 1]), mid);
			worst = fmax(worst, node_err(d, d->m + S * (size_t)i,
						     d->m + S * (size_t)(i + 1), mid));
		}
		if (s || worst <= d->step_tol || K + 1 >= FS_DSTEP_MAX_NODES ||
		    tries > 8) {
			d->st.mass_err = fmax(d->st.mass_err, worst);
			break;
		}
		int next = (int)ceil(K * sqrt(worst / d->step_tol) * 1.15);
		if (next > budget) {
			s = FS_ERR_RANGE; /* the caller sub-steps instead */
			break;
		}
		K = next > K ? (next < FS_DSTEP_MAX_NODES ? next : FS_DSTEP_MAX_NODES - 1)
			     : 2 * K;
	}
	free(mid);
	free(cb.val);
	d->ncol = d->N + (d->deg + 1) * d->ni;
	d->st.mass_nodes = d->nn;
	if (s == FS_ERR_RANGE)
		return s;
	if (s)
		return fs_error_set(err, s, "discrete: discretisation at h = %g s "
				    "failed (%s)", d->h, fs_strerror(s));
	return FS_OK;
}

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Breakpoints and table knots, ascending, duplicates removed. */
static fs_status make_knots(fs_dstep *d)
{
	const double *bp, *kt;
	size_t nbp = fs_thrust_breakpoints(d->th, &bp);
	size_t nk = fs_thrust_knots(d->th, &kt, NULL, NULL);
	d->knot = dzalloc(nbp + nk);
	if (!d->knot)
		return FS_ERR_NOMEM;
	size_t m = 0;
	for (size_t i = 0; i < nbp; i++)
		d->knot[m++] = bp[i];
	for (size_t i = 0; i < nk; i++)
		d->knot[m++] = kt[i];
	qsort(d->knot, m, sizeof(double), cmp_double);
	size_t u = 0;
	for (size_t i = 0; i < m; i++)
		if (u == 0 || d->knot[i] > d->knot[u - 1])
			d->knot[u++] = d->knot[i];
	d->nknot = u;
	return FS_OK;
}

/* Is time t inside sample interval k, away from both ends? */
static bool inside(const fs_dstep *d, double t, long *k)
{
	double x = t / d->h;
	double kf = floor(x + FS_DSTEP_GRID_EPS);
	if (x - kf <= FS_DSTEP_GRID_EPS || kf + 1 - x <= FS_DSTEP_GRID_EPS)
		return false;
	*k = (long)kf;
	return true;
}

static double wmid(const fs_dstep *d, long k)
{
	return 1.0 / fs_system_motor_mass(d->sys, ((double)k + 0.5) * d->h);
}

/* One correction per knot strictly inside a sample (thrust column only,
 * at that sample's mass). */
static fs_status make_events(fs_dstep *d, fs_error *err)
{
	long total = (long)floor(d->duration / d->h + 1e-9);
	size_t cap = d->nknot;
	d->ev = calloc(cap ? cap : 1, sizeof *d->ev);
	if (!d->ev)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	size_t G1 = (size_t)(d->deg + 1) * (size_t)d->N * (size_t)d->nthr;
	double *phi = dzalloc((size_t)d->N * (size_t)d->N);
	if (!phi)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	fs_status s = FS_OK;
	for (size_t i = 0; !s && i < d->nknot; i++) {
		long k;
		if (!inside(d, d->knot[i], &k) || k >= total || k < 0)
			continue;
		event *e = &d->ev[d->nev];
		e->k = k;
		e->tau = d->knot[i];
		e->gam = dzalloc(G1);
		if (!e->gam) {
			s = FS_ERR_NOMEM;
			break;
		}
		d->nev++;
		double sigma = (double)(k + 1) * d->h - e->tau;
		s = discretise_at(d, wmid(d, k), sigma, d->nthr, phi, e->gam);
	}
	free(phi);
	d->st.off_grid = d->nev;
	if (s)
		return fs_error_set(err, s, "discrete: breakpoint correction failed (%s)",
				    fs_strerror(s));
	return FS_OK;
}

static fs_status sampled_setup(fs_dstep *d, fs_error *err)
{
	int n = d->n;
	d->an.A = dzalloc((size_t)n * (size_t)n);
	d->an.B = dzalloc((size_t)n * 2);
	/* a computer object carries what it carries (the model computer: the
	   compensation too); only the folded held computer refuses it */
	d->an.Bh = own_command(d) ? dzalloc((size_t)n * 2) : NULL;
	if (!d->an.A || !d->an.B || (own_command(d) && !d->an.Bh))
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	fs_status s = fs_system_analog(d->sys, &d->an, err);
	if (s)
		return s;
	d->ix0 = d->an.state[d->an.ix0];
	/* an ideal actuator stands at the held command; a servo has its own
	   position state and the command is its input */
	d->ixa = fs_system_state_index(d->sys, "x_a");
	d->ideal = d->ixa < 0;
	return FS_OK;
}

typedef void (*step_kernel_fn)(int N, int ncol, const double *restrict M,
			       const double *restrict D, double lambda,
			       const double *restrict x, double *restrict y);
static step_kernel_fn pick_kernel(void);

static fs_status thrust_columns(fs_dstep *d, fs_error *err)
{
	size_t n = (size_t)d->n;
	double *v = dzalloc(4 * n);
	d->thr_vec = dzalloc(4 * n);
	if (!v || !d->thr_vec) {
		free(v);
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	fs_system_thrust_vectors(d->sys, v, v + n, v + 2 * n, v + 3 * n);
	d->mv = fs_system_vehicle_mass(d->sys);
	d->nthr = 0;
	for (int q = 0; q < 4; q++) {
		bool any = false;
		for (size_t i = 0; i < n; i++)
			any |= v[q * n + i] != 0;
		if (!any && !(q == 2 && d->nthr == 0))
			continue;
		memcpy(d->thr_vec + (size_t)d->nthr * n, v + q * n, sizeof(double) * n);
		d->thr_kind[d->nthr++] = q;
	}
	free(v);
	return FS_OK;
}

/* Internal steps while the mass changes (at least 1). */
static double burn_steps(const fs_dstep *d)
{
	double a = fs_thrust_burn_start(d->th), b = fs_thrust_burn_end(d->th);
	b = fmin(isfinite(b) ? b : d->duration, d->duration);
	double n = (b - fmax(a, 0.0)) / d->h;
	return n > 1 ? ceil(n) : 1;
}

static void dstep_range(const fs_dstep *d, double *w_lo, double *w_hi)
{
	/* M_m falls monotonically: its extremes are at the ends */
	double a = 1.0 / fs_system_motor_mass(d->sys, 0.5 * d->h);
	long last = (long)floor(d->duration / d->h + 1e-9);
	double b = wmid(d, last > 0 ? last - 1 : 0);
	*w_lo = fmin(a, b);
	*w_hi = fmax(a, b);
}

fs_status fs_dstep_create(const fs_system *sys, double h_s, double duration_s,
			  const fs_dstep_opts *opts, fs_dstep **out, fs_error *err)
{
	*out = NULL;
	if (!(h_s > 0) || !isfinite(h_s) || !(duration_s > 0))
		return fs_error_set(err, FS_ERR_INPUT,
			"discrete: sample period and duration must be positive "
			"(got h = %g s, duration %g s)", h_s, duration_s);
	fs_dstep *d = calloc(1, sizeof *d);
	if (!d)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	d->sys = sys;
	d->poly_k = SIZE_MAX; /* no knot interval's polynomial yet */
	d->th = fs_system_thrust(sys);
	d->n = fs_system_dim(sys);
	d->h = h_s;
	d->duration = duration_s;
	if (opts)
		d->opts = *opts;
	if (!(d->opts.mass_tol > 0))
		d->opts.mass_tol = FS_DSTEP_MASS_TOL;
	fs_interp ip;
	fs_thrust_knots(d->th, NULL, NULL, &ip);
	d->deg = ip == FS_INTERP_STEFFEN ? 3 : 1;
	fs_status s = FS_OK;
	if (d->opts.sampled_computer) {
		if (fs_system_mode(sys) != FS_MODE_STAND)
			s = fs_error_set(err, FS_ERR_INPUT, "discrete: a sampled "
					 "computer needs run.mode stand");
		else
			s = sampled_setup(d, err);
		d->N = d->n + 3;
	} else {
		d->N = d->n;
	}
	if (!s)
		s = thrust_columns(d, err);
	d->ni = d->nthr + (d->opts.sampled_computer ? 0 : fs_system_n_inputs(sys) - 1);
	/* sub-steps of h / m when the mass nodes at h would pass the budget:
	   Phi varies faster with the mass the longer the step */
	d->h_out = h_s;
	d->sub = 1;
	for (;;) {
		d->h = h_s / d->sub;
		double w_lo = 0, w_hi = 0;
		if (s)
			break;
		dstep_range(d, &w_lo, &w_hi);
		d->step_tol = d->opts.mass_tol / burn_steps(d);
		bool last = d->opts.sampled_computer || d->sub >= FS_DSTEP_MAX_SUB;
		s = make_nodes(d, w_lo, w_hi, last ? FS_DSTEP_MAX_NODES : FS_DSTEP_NODE_BUDGET,
			       err);
		if (s != FS_ERR_RANGE)
			break;
		s = FS_OK;
		d->sub *= 2;
	}
	if (!s && make_knots(d))
		s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = make_events(d, err);
	if (!s && d->opts.sampled_computer && d->opts.command_input) {
		/* zeroed, with the kernel's pad */
		d->rest = dzalloc(node_size(d) + FS_DSTEP_PAD);
		s = d->rest ? node_at(d, 1.0 / fs_system_motor_mass(sys, 0.0), d->rest)
			    : FS_ERR_NOMEM;
		if (s)
			s = fs_error_set(err, s, "discrete: discretisation at rest "
					 "failed (%s)", fs_strerror(s));
	}
	size_t N = (size_t)d->N;
	if (!s) {
		/* z and z1 each [state (N) | input coefficients c], so that the
		   kernel reads z as it is; tmp, N, for the plant's view */
		d->buf = d->z = dzalloc(2 * (size_t)d->ncol + N);
		if (!d->z)
			s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	}
	if (s) {
		fs_dstep_free(&d);
		return s;
	}
	d->z1 = d->z + d->ncol;
	d->tmp = d->z1 + d->ncol;
	d->kernel = pick_kernel();
	*out = d;
	return FS_OK;
}

void fs_dstep_reset(fs_dstep *d, const double *y0)
{
	memset(d->z, 0, sizeof(double) * (size_t)d->N);
	memcpy(d->z, y0, sizeof(double) * (size_t)d->n);
	d->k = 0;
	d->next_ev = 0;
	d->next_knot = 0;
	d->poly_k = SIZE_MAX;
	d->cursor = 0;
	d->st.steps = 0;
	memset(d->line, 0, sizeof d->line);
	d->delay = d->opts.computer ? fs_computer_delay(d->opts.computer) : 0;
	if (d->opts.computer)
		fs_computer_reset(d->opts.computer);
}

/* Thrust over [a, b] (a piece: no knot inside) as a polynomial in
 * x = (s - t0) / h of degree deg: coefficients p[0..deg], from values at
 * interior Chebyshev points (exact for the piece's own polynomial). */
static void piece_poly_scaled(const fs_dstep *d, double a, double b, double t0,
			      double scale, double *p)
{
	/* cos((2i + 1) pi / 2m) for m = 2 and m = 4 */
	static const double ch2[2] = {0.70710678118654752, -0.70710678118654752};
	static const double ch4[4] = {0.92387953251128674, 0.38268343236508977,
				      -0.38268343236508977, -0.92387953251128674};
	int m = d->deg + 1;
	double x[4], v[4];
	for (int i = 0; i < m; i++) {
		double c = m == 2 ? ch2[i] : ch4[i];
		double s = 0.5 * (a + b) + 0.5 * (b - a) * c;
		x[i] = (s - t0) / scale;
		v[i] = fs_thrust_eval(d->th, s);
	}
	/* Newton divided differences, then to monomials */
	for (int j = 1; j < m; j++)
		for (int i = m - 1; i >= j; i--)
			v[i] = (v[i] - v[i - 1]) / (x[i] - x[i - j]);
	double q[4] = {0};
	q[0] = v[m - 1];
	int dq = 0;
	for (int i = m - 2; i >= 0; i--) {
		/* q <- q (x - x_i) + v_i */
		for (int j = dq + 1; j >= 1; j--)
			q[j] = q[j - 1] - x[i] * q[j];
		q[0] = -x[i] * q[0] + v[i];
		dq++;
	}
	for (int j = 0; j < m; j++)
		p[j] = q[j];
}

static void piece_poly(const fs_dstep *d, double a, double b, double t0,
		       double *p)
{
	piece_poly_scaled(d, a, b, t0, d->h, p);
}

/* Coefficients d_j of p in (r / sigma)^j / j!, r = s - tau, for p in
 * x = (s - t0)/h: d_j = (sigma/h)^j p^{(j)}(x_tau) with x-derivatives. */
static void shift_poly(int deg, const double *p, double x_tau, double ratio,
		       double *out)
{
	/* i! / (i - j)!, row j, column i */
	static const double falling[4][4] = {
		{1, 1, 1, 1}, {0, 1, 2, 3}, {0, 0, 2, 6}, {0, 0, 0, 6}};
	double rj = 1;
	for (int j = 0; j <= deg; j++) {
		double acc = 0;
		for (int i = deg; i >= j; i--)
			acc = acc * x_tau + p[i] * falling[j][i];
		out[j] = acc * rj;
		rj *= ratio;
	}
}

/* The thrust's first piece in the step from t0 (it lies on the knot
 * interval next_knot): cj[j] = h^j T^(j)(t0), its coefficients of
 * (r/h)^j / j!.  The interval's polynomial is made once
 * (piece_poly_scaled over the whole interval), so that a step costs a
 * Taylor shift, not deg + 1 evaluations of the curve and a division. */
static void thrust_piece(fs_dstep *d, double t0, double *cj)
{
	size_t k = d->next_knot;
	if (k != d->poly_k) {
		double c = k ? d->knot[k - 1] : 0.0;
		double e = k < d->nknot ? d->knot[k] : fmax(c, d->duration) + d->h_out;
		if (!(e > c))
			e = c + d->h;
		d->poly_c = c;
		d->poly_rL = 1.0 / (e - c);
		d->poly_hL = d->h * d->poly_rL;
		piece_poly_scaled(d, c, e, c, e - c, d->poly_q);
		d->poly_k = k;
	}
	shift_poly(d->deg, d->poly_q, (t0 - d->poly_c) * d->poly_rL, d->poly_hL, cj);
}

/* y = ((1 - lambda) M + lambda D) x, M and D column-major N x ncol (D may
 * be NULL: y = M x).  Register-blocked: rows in vectors of 4 (GCC's vector
 * extensions: AVX2 + FMA where the CPU has them, SSE2 otherwise), up to
 * four vectors (16 rows) of y held in registers over all the columns, so
 * each column costs its loads and FMAs only; the last vector of a block
 * may read up to 3 entries past its column (the next column's, or the
 * FS_DSTEP_PAD entries that end the node array) and drops them.  Each
 * block of rows is one fixed-size case the compiler unrolls (KERNEL_BLOCK). */
#if defined(__GNUC__)
typedef double fs_v4 __attribute__((vector_size(32), aligned(8), may_alias));

#define V4_LOAD(p) (*(const fs_v4 *)(p))

/* One block of NV <= 4 row vectors (rows r0 .. r0 + 4 NV - 1) over all
 * columns, the accumulators in registers; FMA(a, b, c) = a b + c. */
#define KERNEL_BLOCK(FMA)                                                     \
	fs_v4 a0 = {0, 0, 0, 0}, a1 = a0, a2 = a0, a3 = a0;                   \
	if (D) {                                                              \
		for (int j = 0; j < ncol; j++) {                              \
			double xa = (1 - lambda) * x[j], xb = lambda * x[j];  \
			fs_v4 va = {xa, xa, xa, xa}, vb = {xb, xb, xb, xb};   \
			const double *cm = M + (size_t)j * (size_t)N + r0;    \
			const double *cd = D + (size_t)j * (size_t)N + r0;    \
			a0 = FMA(V4_LOAD(cd), vb, FMA(V4_LOAD(cm), va, a0));  \
			if (NV > 1)                                           \
				a1 = FMA(V4_LOAD(cd + 4), vb, FMA(V4_LOAD(cm + 4), va, a1)); \
			if (NV > 2)                                           \
				a2 = FMA(V4_LOAD(cd + 8), vb, FMA(V4_LOAD(cm + 8), va, a2)); \
			if (NV > 3)                                           \
				a3 = FMA(V4_LOAD(cd + 12), vb, FMA(V4_LOAD(cm + 12), va, a3)); \
		}                                                             \
	} else {                                                              \
		for (int j = 0; j < ncol; j++) {                              \
			double xa = x[j];                                     \
			fs_v4 va = {xa, xa, xa, xa};                          \
			const double *cm = M + (size_t)j * (size_t)N + r0;    \
			a0 = FMA(V4_LOAD(cm), va, a0);                        \
			if (NV > 1)                                           \
				a1 = FMA(V4_LOAD(cm + 4), va, a1);            \
			if (NV > 2)                                           \
				a2 = FMA(V4_LOAD(cm + 8), va, a2);            \
			if (NV > 3)                                           \
				a3 = FMA(V4_LOAD(cm + 12), va, a3);           \
		}                                                             \
	}                                                                     \
	const fs_v4 acc[4] = {a0, a1, a2, a3};                                \
	int nr = N - r0 < 4 * NV ? N - r0 : 4 * NV;                           \
	for (int r = 0; r < nr; r++)                                          \
		y[r0 + r] = acc[r / 4][r % 4];

#define FMA_PLAIN(a, b, c) ((a) * (b) + (c))

static inline __attribute__((always_inline)) void
kernel_block(const int NV, int N, int r0, int ncol, const double *restrict M,
	     const double *restrict D, double lambda, const double *restrict x,
	     double *restrict y)
{
	KERNEL_BLOCK(FMA_PLAIN)
}

/* Rows in blocks of 16, the last block NV = ceil(rows left / 4). */
#define KERNEL_LOOP(BLOCK)                                                    \
	for (int r0 = 0; r0 < N; r0 += 16) {                                  \
		switch ((N - r0 + 3) / 4) {                                   \
		case 1: BLOCK(1, N, r0, ncol, M, D, lambda, x, y); break;    \
		case 2: BLOCK(2, N, r0, ncol, M, D, lambda, x, y); break;    \
		case 3: BLOCK(3, N, r0, ncol, M, D, lambda, x, y); break;    \
		default: BLOCK(4, N, r0, ncol, M, D, lambda, x, y); break;   \
		}                                                             \
	}

static void step_kernel(int N, int ncol, const double *restrict M,
			const double *restrict D, double lambda,
			const double *restrict x, double *restrict y)
{
	KERNEL_LOOP(kernel_block)
}

#if defined(__GNUC__) && defined(__x86_64__)
#include <immintrin.h>
#define FS_HAVE_AVX2_KERNEL 1
#define FMA_AVX2(a, b, c) ((fs_v4)_mm256_fmadd_pd((__m256d)(a), (__m256d)(b), (__m256d)(c)))

static inline __attribute__((always_inline, target("avx2,fma"))) void
kernel_block_avx2(const int NV, int N, int r0, int ncol, const double *restrict M,
		  const double *restrict D, double lambda, const double *restrict x,
		  double *restrict y)
{
	KERNEL_BLOCK(FMA_AVX2)
}

__attribute__((target("avx2,fma")))
static void step_kernel_avx2(int N, int ncol, const double *restrict M,
			     const double *restrict D, double lambda,
			     const double *restrict x, double *restrict y)
{
	KERNEL_LOOP(kernel_block_avx2)
}
#endif

#else /* no vector extensions: the same product, column by column */

static void step_kernel(int N, int ncol, const double *restrict M,
			const double *restrict D, double lambda,
			const double *restrict x, double *restrict y)
{
	for (int r = 0; r < N; r++)
		y[r] = 0;
	for (int j = 0; j < ncol; j++) {
		double xa = D ? (1 - lambda) * x[j] : x[j], xb = lambda * x[j];
		const double *cm = M + (size_t)j * (size_t)N;
		const double *cd = D ? D + (size_t)j * (size_t)N : NULL;
		for (int r = 0; r < N; r++)
			y[r] += cm[r] * xa + (cd ? cd[r] * xb : 0.0);
	}
}

#endif /* __GNUC__ */

static step_kernel_fn pick_kernel(void)
{
#ifdef FS_HAVE_AVX2_KERNEL
	if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma"))
		return step_kernel_avx2;
#endif
	return step_kernel;
}

/* Locates the node interval of w, moving the cursor (w changes slowly). */
static int locate(fs_dstep *d, double w, double *lambda)
{
	int i = d->cursor;
	while (i + 1 < d->nn - 1 && w > d->w[i + 1])
		i++;
	while (i > 0 && w < d->w[i])
		i--;
	d->cursor = i;
	if (d->nn < 2) {
		*lambda = 0;
		return 0;
	}
	double l = (w - d->w[i]) / (d->w[i + 1] - d->w[i]);
	/* at a node to rounding: one matrix (the mass before ignition and
	   after burnout is a node) */
	*lambda = l < 1e-13 ? 0.0 : l > 1 - 1e-13 ? 1.0 : l;
	return i;
}

/* The stand's state as the instruments see it at t_k, before the new
 * command: with an ideal actuator x0 is the command held over the sample
 * that ends now (z[n + 2]), not the analog's x0. */
static void plant_view(const fs_dstep *d, double *y)
{
	const double *z = d->z;
	for (int i = 0; i < d->n; i++) /* a dozen entries: no call to memcpy */
		y[i] = z[i];
	if (d->opts.sampled_computer && d->ideal)
		y[d->ix0] = d->z[d->n + 2];
}

/* The sample of the computer at t_k (fs_computer_step): u_h = [F_meas,
 * Fi] measured now, y_h = the analog's x0 now, held until t_{k+1}. */
static void sampled_reset(fs_dstep *d, double t)
{
	int n = d->n;
	double F, Fi;
	if (d->opts.command_input)
		return; /* the caller's, in z[n + 2] already */
	plant_view(d, d->tmp);
	if (d->opts.computer) {
		/* the computer's command of t_k (a refused sample repeats the
		   last one), acting after the transport delay; its analog shown */
		double a;
		fs_computer_out o;
		fs_system_measured_xdd(d->sys, t, d->tmp, &F, &a);
		double xa = d->ixa >= 0 ? d->tmp[d->ixa] : NAN; /* the LVDT */
		double u = fs_computer_step_lvdt(d->opts.computer, F, a, xa, &o) == FS_OK
			   ? o.x0_cmd : d->line[0];
		long dl = d->delay;
		d->z[n + 2] = dl ? d->line[dl - 1] : u;
		memmove(d->line + 1, d->line, sizeof(double) * (size_t)dl);
		d->line[0] = u;
		const double *xc = fs_computer_state(d->opts.computer);
		for (int i = 0; i < d->an.n; i++)
			d->z[d->an.state[i]] = xc[i];
		return;
	}
	fs_system_measured(d->sys, t, d->tmp, &F, &Fi);
	d->z[n] = F;
	d->z[n + 1] = Fi;
	d->z[n + 2] = d->z[d->ix0];
}

/* One internal step t_k -> t_{k+1}, k counting internal steps. */
static void internal_step(fs_dstep *d)
{
	int N = d->N, ni = d->ni, deg = d->deg;
	double h = d->h, t0 = (double)d->k * h, t1 = (double)(d->k + 1) * h;
	if (d->opts.sampled_computer)
		sampled_reset(d, t0);
	/* the thrust's first piece, on [t0, first knot inside or t1] */
	while (d->next_knot < d->nknot && d->knot[d->next_knot] <= t0 + FS_DSTEP_GRID_EPS * h)
		d->next_knot++;
	double cj[4] = {0};
	thrust_piece(d, t0, cj);
	/* the weights of the thrust columns at the sample's midpoint mass */
	double wm = wmid(d, d->k), wq[4];
	for (int q = 0; q < d->nthr; q++)
		wq[q] = d->thr_kind[q] == 0 ? 1.0 : d->thr_kind[q] == 1 ? wm
			: d->thr_kind[q] == 2 ? wm / (d->mv * wm + 1.0)
			: fs_system_comp_weight(d->sys, 1.0 / wm);
	double *c = d->z + N; /* (deg + 1) x ni, block j at c + j ni */
	memset(c, 0, sizeof(double) * (size_t)(deg + 1) * (size_t)ni);
	for (int j = 0; j <= deg; j++)
		for (int q = 0; q < d->nthr; q++)
			c[j * ni + q] = cj[j] * wq[q];
	if (ni > d->nthr) { /* the sensor inputs with a first-order hold */
		double u0[FS_SYSTEM_MAX_INPUTS], u1[FS_SYSTEM_MAX_INPUTS];
		fs_system_inputs(d->sys, t0, u0);
		fs_system_inputs(d->sys, t1, u1);
		for (int m = d->nthr; m < ni; m++) {
			int u = 1 + m - d->nthr;
			c[m] = u0[u];
			c[ni + m] = u1[u] - u0[u];
		}
	}
	double lambda;
	int i = locate(d, wm, &lambda);
	/* z1 = (M_i + lambda D_i) [z; c] */
	double *z1 = d->z1, *xe = d->z;
	size_t MS = (size_t)N * (size_t)d->ncol;
	const double *m = d->m + MS * (size_t)i;
	/* one matrix at a node (before ignition, after burnout), two between */
	if (lambda >= 1)
		d->kernel(N, d->ncol, m + MS, NULL, 0, xe, z1);
	else
		d->kernel(N, d->ncol, m, lambda > 0 ? m + MS : NULL, lambda, xe, z1);
	/* breakpoints inside: the jump of the polynomial, from there on */
	while (d->next_ev < d->nev && d->ev[d->next_ev].k < d->k)
		d->next_ev++;
	/* the first piece in x = (s - t0) / h: p_j = c_j / j! */
	double prev[4];
	if (d->next_ev < d->nev && d->ev[d->next_ev].k == d->k) {
		prev[0] = cj[0], prev[1] = cj[1];
		prev[2] = 0.5 * cj[2], prev[3] = cj[3] * (1.0 / 6.0);
	}
	while (d->next_ev < d->nev && d->ev[d->next_ev].k == d->k) {
		const event *e = &d->ev[d->next_ev++];
		d->next_knot++;
		double b_end = t1;
		if (d->next_knot < d->nknot && d->knot[d->next_knot] < t1 - FS_DSTEP_GRID_EPS * h)
			b_end = d->knot[d->next_knot];
		double q[4] = {0}, dq[4], dp[4];
		piece_poly(d, e->tau, b_end, t0, q);
		double sigma = t1 - e->tau, xt = (e->tau - t0) / h;
		shift_poly(deg, q, xt, sigma / h, dq);
		shift_poly(deg, prev, xt, sigma / h, dp);
		for (int j = 0; j <= deg; j++)
			dq[j] -= dp[j];
		int nt = d->nthr;
		for (int j = 0; j <= deg; j++)
			for (int r = 0; r < N; r++)
				for (int q = 0; q < nt; q++)
					z1[r] += e->gam[((size_t)j * (size_t)N + (size_t)r) * (size_t)nt + (size_t)q] *
						 dq[j] * wq[q];
		memcpy(prev, q, sizeof prev);
	}
	double *sw = d->z;
	d->z = z1;
	d->z1 = sw;
	d->k++;
	d->st.steps++;
}

fs_status fs_dstep_advance(fs_dstep *d, double *y, fs_error *err)
{
	(void)err;
	for (int i = 0; i < d->sub; i++)
		internal_step(d);
	plant_view(d, y);
	return FS_OK;
}

void fs_dstep_advance_held(fs_dstep *d, double u, double *y)
{
	d->z[d->n + 2] = u;
	internal_step(d);
	plant_view(d, y);
}

void fs_dstep_advance_rest(fs_dstep *d, double u, double *y)
{
	int N = d->N;
	d->z[d->n + 2] = u;
	memset(d->z + N, 0, sizeof(double) * (size_t)(d->ncol - N)); /* no thrust */
	d->kernel(N, d->ncol, d->rest, NULL, 0, d->z, d->z1);
	double *sw = d->z;
	d->z = d->z1;
	d->z1 = sw;
	plant_view(d, y);
}

void fs_dstep_get_stats(const fs_dstep *d, fs_dstep_stats *st)
{
	*st = d->st;
	st->sub = d->sub;
	st->step_tol = d->step_tol;
}

void fs_dstep_free(fs_dstep **pd)
{
	if (!pd || !*pd)
		return;
	fs_dstep *d = *pd;
	free(d->w), free(d->m);
	for (int i = 0; i < d->nev; i++)
		free(d->ev[i].gam);
	free(d->ev);
	free(d->knot);
	free(d->rest);
	free(d->an.A), free(d->an.B), free(d->an.Bh), free(d->thr_vec);
	free(d->buf); /* z and z1 swap every step */
	free(d);
	*pd = NULL;
}
