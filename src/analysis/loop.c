/*
 * loop.c - the open loop of loop.h as one balanced state space, its exact
 * discretisation with sampler, optional zero-order hold and transport lag,
 * and its frequency response (SADSAP, seed 001 §3.2; Kroeger Chapter VIII,
 * eqs. 8.1-8.2).
 *
 * Every form becomes x' = A x + B u, y = C x + D u:
 *  - tf: the controllable canonical form in the scaled variable
 *    s = w0 sigma (w0 the geometric mean of the pole magnitudes);
 *  - zpk: a cascade of first- and second-order sections, each in a scaled
 *    companion form, so that no high-order polynomial is ever formed;
 *  - ss: as given.
 * A is then balanced and reduced once to upper Hessenberg form H = U^T A U,
 * so that each response (jwI - H) x = U^T B costs O(n^2).
 *
 * Sampling (period T, delay D = mT + tau, 0 <= tau < T), with
 * Phi = e^{AT}:
 *  - ZOH: x_{k+1} = Phi x_k + G0 u_{k-m} + G1 u_{k-m-1},
 *      G0 = int_0^{T-tau} e^{As} ds B,
 *      G1 = e^{A(T-tau)} int_0^{tau} e^{As} ds B,
 *    y_k = C x_k + D u(kT - D), i.e. D u_{k-m} (tau = 0) or D u_{k-m-1}
 *    (tau > 0, the held value then is the previous one);
 *  - impulse sampler (star transform of G(s) e^{-sD}, g(0+) convention,
 *    scaled by T as MATLAB's c2d 'impulse'):
 *    tau = 0: x_{k+1} = Phi x_k + T Phi B u_{k-m}, y_k = C x_k + T C B u_{k-m};
 *    tau > 0: x_{k+1} = Phi x_k + T e^{A(T-tau)} B u_{k-m}, y_k = C x_k
 *    (the modified z-transform);
 *  - FOH (triangle hold, MATLAB's c2d 'foh'; Franklin, Powell & Workman
 *    §6.3.2), tau = 0 only: with G1 = int_0^T e^{As} ds B and
 *    G2 = (1/T) int_0^T e^{As} (T - s) ds B,
 *    xi_{k+1} = Phi xi_k + (Phi G2 + G1 - G2) u_{k-m},
 *    y_k = C xi_k + (C G2 + D) u_{k-m}.
 * Both integrals come from one matrix exponential of [[A, B], [0, 0]] h
 * (Van Loan), by the shared scaling-and-squaring Padé routine of expm.h.
 * The response is
 *   L(z) = K z^{-m} [C (zI - Phi)^{-1} (G0 + G1 z^{-1}) + d0 + d1 z^{-1}]
 * at z = e^{jwT}; the delayed inputs become extra states only for the
 * closed-loop and open-loop poles.
 */
#include "analysis/loop.h"
#include "sim/expm.h"

#include <complex.h>
/* glibc defines CMPLX for GCC only; clang has the same builtin */
#if !defined(CMPLX) && defined(__clang__)
#define CMPLX(x, y) __builtin_complex((double)(x), (double)(y))
#endif
#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_poly.h>
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FS_LOOP_MAX_ORDER 512          /* states of G                      */
#define FS_LOOP_MAX_DELAY_STATES 4096  /* whole-sample delays for poles    */
#define FS_LOOP_CONJ_TOL 1e-9          /* conjugate match, relative        */
#define FS_LOOP_ZERO_BETA_TOL 1e-9     /* QZ: |beta| below this = infinite */
#define FS_LOOP_STACK_N 32             /* response workspace on the stack  */
#define FS_LOOP_NOISE_FACTOR 10.0      /* rounding-error estimate x eps     */
#define FS_LOOP_ROOT_MAX 1e150         /* |zero|, |pole|: their squares and
					  products stay finite              */
#define FS_LOOP_ENTRY_MAX 1e300        /* |entry| of A: GSL's balance stays
					  finite                            */

struct fs_loop {
	int n;
	double *a, *b, *c;  /* balanced continuous state space, row-major   */
	double d;
	double k;           /* gain of fs_loop_set_gain                     */
	double delay_s, ts_s;
	fs_hold hold;
	size_t nz;
	double *zeros;      /* continuous zeros, (re, im) pairs             */
	double *h, *hb, *hc; /* Hessenberg form of a, U^T b, c U            */
	/* sampled (ts_s > 0) */
	int m;              /* whole samples of the delay                   */
	double *phi, *g0, *g1; /* Phi, input at lag m, at lag m + 1         */
	double e0, e1;      /* feedthrough at lag m, at lag m + 1           */
	double *ph, *pb0, *pb1, *pc; /* Hessenberg form of phi, U^T g0, ... */
};

static double *dalloc(size_t n)
{
	return calloc(n ? n : 1, sizeof(double));
}

/* ---- construction --------------------------------------------------- */

static fs_loop *loop_alloc(int n)
{
	fs_loop *l = calloc(1, sizeof *l);
	if (!l)
		return NULL;
	size_t nn = (size_t)n;
	l->n = n;
	l->k = 1.0;
	l->a = dalloc(nn * nn);
	l->b = dalloc(nn);
	l->c = dalloc(nn);
	l->h = dalloc(nn * nn);
	l->hb = dalloc(nn);
	l->hc = dalloc(nn);
	if (!l->a || !l->b || !l->c || !l->h || !l->hb || !l->hc)
		fs_loop_free(&l);
	return l;
}

static void free_sampled(fs_loop *l)
{
	double **p[] = { &l->phi, &l->g0, &l->g1, &l->ph, &l->pb0, &l->pb1,
			 &l->pc };
	for (size_t i = 0; i < sizeof p / sizeof p[0]; i++) {
		free(*p[i]);
		*p[i] = NULL;
	}
}

void fs_loop_free(fs_loop **l)
{
	if (!l || !*l)
		return;
	fs_loop *p = *l;
	free_sampled(p);
	free(p->a), free(p->b), free(p->c), free(p->h), free(p->hb);
	free(p->hc), free(p->zeros);
	free(p);
	*l = NULL;
}

/* h = U^T m U upper Hessenberg, u orthogonal (both n x n, row-major). */
static int hessenberg(int n, const double *m, double *h, double *u)
{
	size_t nn = (size_t)n;
	memcpy(h, m, nn * nn * sizeof *h);
	memset(u, 0, nn * nn * sizeof *u);
	for (int i = 0; i < n; i++)
		u[i * n + i] = 1.0;
	if (n < 3)
		return GSL_SUCCESS;
	gsl_matrix_view H = gsl_matrix_view_array(h, nn, nn);
	gsl_matrix_view U = gsl_matrix_view_array(u, nn, nn);
	gsl_vector *tau = gsl_vector_alloc(nn);
	if (!tau)
		return GSL_ENOMEM;
	int rc = gsl_linalg_hessenberg_decomp(&H.matrix, tau);
	if (!rc)
		rc = gsl_linalg_hessenberg_unpack(&H.matrix, tau, &U.matrix);
	if (!rc)
		rc = gsl_linalg_hessenberg_set_zero(&H.matrix);
	gsl_vector_free(tau);
	return rc;
}

/* ub = U^T b (b may be NULL: zero), cu = c U (either may be NULL). */
static void transform(int n, const double *u, const double *b, double *ub,
		      const double *c, double *cu)
{
	for (int j = 0; j < n; j++) {
		double sb = 0, sc = 0;
		for (int i = 0; i < n; i++) {
			if (b)
				sb += u[i * n + j] * b[i];
			if (c)
				sc += c[i] * u[i * n + j];
		}
		if (ub)
			ub[j] = sb;
		if (cu)
			cu[j] = sc;
	}
}

/* Balances a (a <- S^-1 a S, b <- S^-1 b, c <- c S) and forms h, hb, hc. */
static fs_status check_entries(const fs_loop *l, fs_error *err);

static fs_status finish_continuous(fs_loop *l, fs_error *err)
{
	int n = l->n;
	size_t nn = (size_t)n;
	if (n == 0)
		return FS_OK;
	/* a scaling GSL's balance cannot represent never reaches it: it
	 * loops on an entry near DBL_MAX */
	fs_status st = check_entries(l, err);
	if (st)
		return st;
	fs_gsl_errors_off();
	gsl_matrix_view A = gsl_matrix_view_array(l->a, nn, nn);
	gsl_vector *s = gsl_vector_alloc(nn);
	double *u = dalloc(nn * nn);
	int rc = s && u ? gsl_linalg_balance_matrix(&A.matrix, s) : GSL_ENOMEM;
	if (!rc) {
		for (int i = 0; i < n; i++) {
			double si = gsl_vector_get(s, (size_t)i);
			l->b[i] /= si;
			l->c[i] *= si;
		}
		rc = hessenberg(n, l->a, l->h, u);
	}
	if (!rc)
		transform(n, u, l->b, l->hb, l->c, l->hc);
	gsl_vector_free(s);
	free(u);
	if (rc == GSL_ENOMEM)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER, "loop: Hessenberg "
				    "reduction failed (%s)", gsl_strerror(rc));
	return FS_OK;
}

static fs_status check_finite(const double *v, int n, const char *what,
			      fs_error *err)
{
	for (int i = 0; i < n; i++)
		if (!isfinite(v[i]))
			return fs_error_set(err, FS_ERR_INPUT, "loop: %s[%d] = %g "
					    "is not finite", what, i, v[i]);
	return FS_OK;
}

/* Each of the n complex values (re, im pairs) within FS_LOOP_ROOT_MAX. */
static fs_status check_roots(const double *v, int n, const char *what,
			     fs_error *err)
{
	for (int i = 0; i < n; i++)
		if (hypot(v[2 * i], v[2 * i + 1]) > FS_LOOP_ROOT_MAX)
			return fs_error_set(err, FS_ERR_INPUT, "loop: %s %d (%g%+gj) "
					    "is beyond %g rad/s in magnitude; give the "
					    "loop in other time units (s -> ms) or drop "
					    "it", what, i + 1, v[2 * i], v[2 * i + 1],
					    FS_LOOP_ROOT_MAX);
	return FS_OK;
}

/* The state matrix of l, which GSL balances, has every entry within
 * FS_LOOP_ENTRY_MAX, and B, C, D are finite; a gain past what the
 * scan resolves is the margins' to refuse, with its own message. */
static fs_status check_entries(const fs_loop *l, fs_error *err)
{
	size_t n = (size_t)l->n;
	for (size_t i = 0; i < n * n; i++)
		if (!(fabs(l->a[i]) <= FS_LOOP_ENTRY_MAX))
			return fs_error_set(err, FS_ERR_INPUT, "loop: the state matrix "
					    "has an entry of %g, beyond %g: scale the "
					    "coefficients (other time units)", l->a[i],
					    FS_LOOP_ENTRY_MAX);
	for (size_t i = 0; i < n; i++)
		if (!isfinite(l->b[i]) || !isfinite(l->c[i]))
			return fs_error_set(err, FS_ERR_INPUT, "loop: the gain and "
					    "coefficients overflow double precision: "
					    "scale the gain");
	if (!isfinite(l->d))
		return fs_error_set(err, FS_ERR_INPUT, "loop: the direct gain "
				    "overflows double precision: scale the gain");
	return FS_OK;
}

/* Geometric mean of the nonzero root magnitudes of the monic
 * s^n + a[1] s^{n-1} + ... + a[n] (a[0] = 1): |a_j|^(1/(n-j)) with a_j the
 * lowest nonzero coefficient; 1 when all are zero. */
static double root_scale(const double *a, int n)
{
	for (int j = n; j >= 1; j--)
		if (a[j] != 0)
			return pow(fabs(a[j]), 1.0 / j);
	return 1.0;
}

/* Roots of p (highest first, p[0] != 0, degree deg) into pairs z; trailing
 * zero coefficients give roots at s = 0 exactly. */
static int poly_roots(const double *p, int deg, double *z)
{
	int nzero = 0;
	while (nzero < deg && p[deg - nzero] == 0)
		nzero++;
	memset(z, 0, 2 * (size_t)deg * sizeof *z);
	int dr = deg - nzero;
	if (dr < 1)
		return GSL_SUCCESS;
	double *lo = dalloc((size_t)dr + 1);
	gsl_poly_complex_workspace *w =
		gsl_poly_complex_workspace_alloc((size_t)dr + 1);
	int rc = lo && w ? GSL_SUCCESS : GSL_ENOMEM;
	for (int i = 0; !rc && i <= dr; i++)
		lo[i] = p[dr - i];
	if (!rc)
		rc = gsl_poly_complex_solve(lo, (size_t)dr + 1, w, z + 2 * nzero);
	gsl_poly_complex_workspace_free(w);
	free(lo);
	return rc;
}

static fs_status tf_zeros(fs_loop *l, const double *num, int deg,
			  fs_error *err)
{
	if (deg < 1)
		return FS_OK;
	l->zeros = dalloc(2 * (size_t)deg);
	if (!l->zeros)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	fs_gsl_errors_off();
	int rc = poly_roots(num, deg, l->zeros);
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER, "loop: roots of the "
				    "numerator failed (%s)", gsl_strerror(rc));
	l->nz = (size_t)deg;
	return FS_OK;
}

fs_status fs_loop_create_tf(const double *num, int n_num, const double *den,
			    int n_den, fs_loop **out, fs_error *err)
{
	fs_error_clear(err);
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: out is NULL");
	*out = NULL;
	if (!num || !den || n_num < 1 || n_den < 1)
		return fs_error_set(err, FS_ERR_INPUT, "loop: numerator and "
				    "denominator need at least one coefficient");
	fs_status s = check_finite(num, n_num, "num", err);
	if (!s)
		s = check_finite(den, n_den, "den", err);
	if (s)
		return s;
	while (n_den > 0 && den[0] == 0)
		den++, n_den--;
	while (n_num > 1 && num[0] == 0)
		num++, n_num--;
	if (n_den == 0)
		return fs_error_set(err, FS_ERR_INPUT, "loop: the denominator is "
				    "identically zero");
	int n = n_den - 1;
	if (n_num - 1 > n)
		return fs_error_set(err, FS_ERR_INPUT, "loop: improper transfer "
				    "function (numerator degree %d > denominator "
				    "degree %d); the loop must be proper",
				    n_num - 1, n);
	if (n > FS_LOOP_MAX_ORDER)
		return fs_error_set(err, FS_ERR_RANGE, "loop: order %d exceeds "
				    "%d", n, FS_LOOP_MAX_ORDER);
	fs_loop *l = loop_alloc(n);
	double *a = dalloc((size_t)n + 1), *bn = dalloc((size_t)n + 1);
	if (!l || !a || !bn) {
		free(a), free(bn), fs_loop_free(&l);
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	}
	/* monic a, numerator padded to degree n */
	for (int i = 0; i <= n; i++)
		a[i] = den[i] / den[0];
	for (int i = 0; i < n_num; i++)
		bn[n + 1 - n_num + i] = num[i] / den[0];
	l->d = bn[0];
	/* controllable canonical form in sigma = s / w0, state x_j scaled by
	 * w0^j: A[0][j] = -a_{j+1} / w0^j, A[j+1][j] = w0,
	 * C[j] = (b_{j+1} - d a_{j+1}) / w0^j */
	double w0 = root_scale(a, n), sc = 1.0;
	for (int j = 0; j < n; j++) {
		l->a[j] = -a[j + 1] / sc;
		l->c[j] = (bn[j + 1] - l->d * a[j + 1]) / sc;
		if (j + 1 < n)
			l->a[(j + 1) * n + j] = w0;
		sc *= w0;
	}
	if (n > 0)
		l->b[0] = 1.0;
	free(a), free(bn);
	s = tf_zeros(l, num, n_num - 1, err);
	if (!s)
		s = finish_continuous(l, err);
	if (s)
		fs_loop_free(&l);
	*out = l;
	return s;
}

/* ---- zpk: cascade of sections ---------------------------------------- */

/* A real section num(s)/den(s) of order 1 or 2, den monic. */
typedef struct {
	int order, nzeros;
	double den[3], num[3]; /* highest first, length order + 1 */
} section;

/* Appends a section to the cascade (a, b, c, d of order *n, capacity nmax):
 * A = [[A_p, 0], [B_s C_p, A_s]], B = [B_p; B_s D_p], C = [D_s C_p, C_s],
 * D = D_s D_p. */
static void cascade(fs_loop *l, int *n, const section *s)
{
	int o = s->order, np = *n, N = l->n;
	double as[4], bs[2] = { 1, 0 }, cs[2], ds = s->num[0];
	double a1 = o == 2 ? s->den[1] : 0, a0 = s->den[o];
	double b1 = o == 2 ? s->num[1] : 0, b0 = s->num[o];
	if (o == 1) {
		as[0] = -a0;
		cs[0] = b0 - ds * a0;
	} else {
		double w = a0 != 0 ? sqrt(fabs(a0)) : a1 != 0 ? fabs(a1) : 1.0;
		as[0] = -a1, as[1] = -a0 / w, as[2] = w, as[3] = 0;
		cs[0] = b1 - ds * a1;
		cs[1] = (b0 - ds * a0) / w;
	}
	for (int i = 0; i < o; i++) {
		for (int j = 0; j < np; j++)
			l->a[(np + i) * N + j] = bs[i] * l->c[j];
		for (int j = 0; j < o; j++)
			l->a[(np + i) * N + np + j] = as[i * o + j];
		l->b[np + i] = bs[i] * l->d;
	}
	for (int j = 0; j < np; j++)
		l->c[j] *= ds;
	for (int j = 0; j < o; j++)
		l->c[np + j] = cs[j];
	l->d *= ds;
	*n = np + o;
}

/* Splits pairs v (n of them) into real values and upper-half complex values
 * (their conjugates matched and dropped).  Returns -1 on an unmatched one. */
static int split_conj(const double *v, int n, double *re, int *nre,
		      double *cx, int *ncx)
{
	char *used = calloc((size_t)n + 1, 1);
	if (!used)
		return -2;
	*nre = *ncx = 0;
	int bad = -1;
	for (int i = 0; i < n && bad < 0; i++) {
		double x = v[2 * i], y = v[2 * i + 1];
		if (y == 0) {
			re[(*nre)++] = x;
			continue;
		}
		if (y < 0 || used[i])
			continue;
		int best = -1;
		double bd = INFINITY;
		for (int j = 0; j < n; j++) {
			if (used[j] || v[2 * j + 1] >= 0)
				continue;
			double dd = hypot(v[2 * j] - x, v[2 * j + 1] + y);
			if (dd < bd)
				bd = dd, best = j;
		}
		if (best < 0 || bd > FS_LOOP_CONJ_TOL * hypot(x, y))
			bad = i;
		else {
			used[best] = 1;
			cx[2 * *ncx] = x, cx[2 * *ncx + 1] = y;
			(*ncx)++;
		}
	}
	for (int i = 0; i < n && bad < 0; i++)
		if (v[2 * i + 1] < 0 && !used[i])
			bad = i;
	free(used);
	return bad;
}

static fs_status zpk_sections(const double *zeros, int nzr, const double *poles,
			      int np, section *sec, int *nsec, fs_error *err)
{
	size_t cap = 2 * (size_t)(np + nzr) + 2;
	double *buf = dalloc(4 * cap);
	if (!buf)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	double *pr = buf, *pc = buf + cap, *zr = buf + 2 * cap, *zc = buf + 3 * cap;
	int npr, npc, nzr_, nzc;
	int bp = split_conj(poles, np, pr, &npr, pc, &npc);
	int bz = bp < 0 ? split_conj(zeros, nzr, zr, &nzr_, zc, &nzc) : -1;
	if (bp >= 0 || bz >= 0 || bp == -2 || bz == -2) {
		const double *v = bp >= 0 ? poles : zeros;
		int i = bp >= 0 ? bp : bz;
		free(buf);
		if (bp == -2 || bz == -2)
			return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
		return fs_error_set(err, FS_ERR_INPUT, "loop: %s %d (%g%+gj) has no "
				    "conjugate in the list; list both of every "
				    "complex pair", bp >= 0 ? "pole" : "zero",
				    i + 1, v[2 * i], v[2 * i + 1]);
	}
	int ns = 0;
	for (int i = 0; i < npc; i++) /* complex pole pairs */
		sec[ns++] = (section){ 2, 0, { 1, -2 * pc[2 * i],
			     pc[2 * i] * pc[2 * i] + pc[2 * i + 1] * pc[2 * i + 1] },
			     { 0, 0, 1 } };
	for (int i = 0; i + 1 < npr; i += 2) /* real pole pairs */
		sec[ns++] = (section){ 2, 0, { 1, -(pr[i] + pr[i + 1]),
			     pr[i] * pr[i + 1] }, { 0, 0, 1 } };
	if (npr % 2)
		sec[ns++] = (section){ 1, 0, { 1, -pr[npr - 1], 0 }, { 0, 1, 0 } };
	int si = 0; /* complex zero pairs into second-order sections */
	for (int i = 0; i < nzc; i++, si++)
		sec[si] = (section){ 2, 2, { sec[si].den[0], sec[si].den[1],
			     sec[si].den[2] }, { 1, -2 * zc[2 * i],
			     zc[2 * i] * zc[2 * i] + zc[2 * i + 1] * zc[2 * i + 1] } };
	for (int i = 0; i < nzr_; i++) { /* real zeros where there is room */
		while (sec[si].nzeros == sec[si].order)
			si++;
		section *s = &sec[si];
		double *q = s->num;
		if (s->order == 1) /* (s - z) over s - p */
			q[0] = 1, q[1] = -zr[i];
		else if (s->nzeros == 0)
			q[0] = 0, q[1] = 1, q[2] = -zr[i];
		else /* (s - z0)(s - z) */
			q[0] = 1, q[1] = q[2] - zr[i], q[2] = -zr[i] * q[2];
		s->nzeros++;
	}
	*nsec = ns;
	free(buf);
	return FS_OK;
}

fs_status fs_loop_create_zpk(const double *zeros, int n_zeros,
			     const double *poles, int n_poles, double k,
			     fs_loop **out, fs_error *err)
{
	fs_error_clear(err);
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: out is NULL");
	*out = NULL;
	if (n_zeros < 0 || n_poles < 0 || (n_zeros && !zeros) ||
	    (n_poles && !poles))
		return fs_error_set(err, FS_ERR_INPUT, "loop: bad zero or pole "
				    "list");
	if (n_zeros > n_poles)
		return fs_error_set(err, FS_ERR_INPUT, "loop: %d zeros and %d "
				    "poles: improper; the loop must be proper "
				    "(zeros <= poles)", n_zeros, n_poles);
	if (n_poles > FS_LOOP_MAX_ORDER)
		return fs_error_set(err, FS_ERR_RANGE, "loop: order %d exceeds "
				    "%d", n_poles, FS_LOOP_MAX_ORDER);
	fs_status s = check_finite(zeros, 2 * n_zeros, "zeros", err);
	if (!s)
		s = check_finite(poles, 2 * n_poles, "poles", err);
	if (!s && !isfinite(k))
		s = fs_error_set(err, FS_ERR_INPUT, "loop: gain k = %g is not "
				 "finite", k);
	if (!s)
		s = check_roots(zeros, n_zeros, "zero", err);
	if (!s)
		s = check_roots(poles, n_poles, "pole", err);
	if (s)
		return s;
	section *sec = calloc((size_t)n_poles + 1, sizeof *sec);
	int ns = 0;
	s = sec ? zpk_sections(zeros, n_zeros, poles, n_poles, sec, &ns, err)
		: fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	fs_loop *l = s ? NULL : loop_alloc(n_poles);
	if (!s && !l)
		s = fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	if (!s) {
		int n = 0;
		l->d = 1.0;
		for (int i = 0; i < ns; i++)
			cascade(l, &n, &sec[i]);
		for (int j = 0; j < l->n; j++)
			l->c[j] *= k;
		l->d *= k;
		l->nz = (size_t)n_zeros;
		l->zeros = dalloc(2 * l->nz);
		if (!l->zeros)
			s = fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
		else if (l->nz)
			memcpy(l->zeros, zeros, 2 * l->nz * sizeof(double));
	}
	free(sec);
	if (!s)
		s = finish_continuous(l, err);
	if (s)
		fs_loop_free(&l);
	*out = l;
	return s;
}

/* ---- ss ------------------------------------------------------------- */

/* Invariant zeros: finite generalised eigenvalues of
 * ([[A, B], [-C, -D]], [[I, 0], [0, 0]]). */
static fs_status ss_zeros(fs_loop *l, fs_error *err)
{
	size_t n1 = (size_t)l->n + 1;
	gsl_matrix *M = gsl_matrix_calloc(n1, n1), *N = gsl_matrix_calloc(n1, n1);
	gsl_vector_complex *alpha = gsl_vector_complex_alloc(n1);
	gsl_vector *beta = gsl_vector_alloc(n1);
	gsl_eigen_gen_workspace *w = gsl_eigen_gen_alloc(n1);
	l->zeros = dalloc(2 * n1);
	int rc = M && N && alpha && beta && w && l->zeros ? 0 : GSL_ENOMEM;
	for (int i = 0; !rc && i < l->n; i++) {
		for (int j = 0; j < l->n; j++)
			gsl_matrix_set(M, (size_t)i, (size_t)j, l->a[i * l->n + j]);
		gsl_matrix_set(M, (size_t)i, n1 - 1, l->b[i]);
		gsl_matrix_set(M, n1 - 1, (size_t)i, -l->c[i]);
		gsl_matrix_set(N, (size_t)i, (size_t)i, 1.0);
	}
	if (!rc) {
		gsl_matrix_set(M, n1 - 1, n1 - 1, -l->d);
		fs_gsl_errors_off();
		rc = gsl_eigen_gen(M, N, alpha, beta, w);
	}
	for (size_t i = 0; !rc && i < n1; i++) {
		gsl_complex al = gsl_vector_complex_get(alpha, i);
		double be = gsl_vector_get(beta, i), mag = hypot(GSL_REAL(al),
								 GSL_IMAG(al));
		if (fabs(be) <= FS_LOOP_ZERO_BETA_TOL * mag || be == 0)
			continue;
		l->zeros[2 * l->nz] = GSL_REAL(al) / be;
		l->zeros[2 * l->nz + 1] = GSL_IMAG(al) / be;
		l->nz++;
	}
	gsl_matrix_free(M), gsl_matrix_free(N);
	gsl_vector_complex_free(alpha), gsl_vector_free(beta);
	gsl_eigen_gen_free(w);
	if (rc == GSL_ENOMEM)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER, "loop: zeros of the state "
				    "space (QZ) failed (%s)", gsl_strerror(rc));
	return FS_OK;
}

fs_status fs_loop_create_ss(int n, const double *A, const double *B,
			    const double *C, double D, fs_loop **out,
			    fs_error *err)
{
	fs_error_clear(err);
	if (!out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: out is NULL");
	*out = NULL;
	if (n < 0 || n > FS_LOOP_MAX_ORDER || (n && (!A || !B || !C)))
		return fs_error_set(err, FS_ERR_INPUT, "loop: state-space order %d "
				    "(0 ... %d, with A, B, C given)", n,
				    FS_LOOP_MAX_ORDER);
	fs_status s = check_finite(A, n * n, "A", err);
	if (!s)
		s = check_finite(B, n, "B", err);
	if (!s)
		s = check_finite(C, n, "C", err);
	if (!s && !isfinite(D))
		s = fs_error_set(err, FS_ERR_INPUT, "loop: D = %g is not finite", D);
	if (s)
		return s;
	fs_loop *l = loop_alloc(n);
	if (!l)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	size_t nn = (size_t)n;
	if (n) {
		memcpy(l->a, A, nn * nn * sizeof *A);
		memcpy(l->b, B, nn * sizeof *B);
		memcpy(l->c, C, nn * sizeof *C);
	}
	l->d = D;
	s = ss_zeros(l, err);
	if (!s)
		s = finish_continuous(l, err);
	if (s)
		fs_loop_free(&l);
	*out = l;
	return s;
}

/* ---- discretisation ------------------------------------------------- */

/* e = e^{A h} (n x n) and g = int_0^h e^{As} ds B, from the exponential of
 * the augmented [[A, B], [0, 0]] h (Van Loan). */
static int exp_int(const fs_loop *l, double h, double *e, double *g)
{
	int n = l->n, n1 = n + 1;
	double *aug = dalloc((size_t)n1 * (size_t)n1);
	double *r = dalloc((size_t)n1 * (size_t)n1);
	int rc = aug && r ? GSL_SUCCESS : GSL_ENOMEM;
	for (int i = 0; !rc && i < n; i++) {
		memcpy(aug + i * n1, l->a + i * n, (size_t)n * sizeof *aug);
		aug[i * n1 + n] = l->b[i];
	}
	if (!rc)
		rc = fs_expm(n1, aug, h, r) == FS_OK ? GSL_SUCCESS : GSL_EFAILED;
	for (int i = 0; !rc && i < n; i++) {
		memcpy(e + i * n, r + i * n1, (size_t)n * sizeof *e);
		g[i] = r[i * n1 + n];
	}
	free(aug), free(r);
	return rc;
}

static void matvec(int n, const double *m, const double *x, double *y)
{
	for (int i = 0; i < n; i++) {
		double s = 0;
		for (int j = 0; j < n; j++)
			s += m[i * n + j] * x[j];
		y[i] = s;
	}
}

static void matmul(int n, const double *a, const double *b, double *y)
{
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			double s = 0;
			for (int k = 0; k < n; k++)
				s += a[i * n + k] * b[k * n + j];
			y[i * n + j] = s;
		}
}

/* FOH (tau = 0, l->phi and l->g0 = G1 already set): g0 <- Phi G2 + G1 - G2
 * and e0 <- C G2, G2 from the exponential of [[A, B, 0], [0, 0, 1],
 * [0, 0, 0]] T, whose (1, 3) block is int_0^T e^{As} (T - s) ds B.
 * ws holds n values. */
static int foh_input(fs_loop *l, double *ws)
{
	int n = l->n, n2 = n + 2;
	double T = l->ts_s;
	double *aug = dalloc((size_t)n2 * (size_t)n2);
	double *r = dalloc((size_t)n2 * (size_t)n2);
	int rc = aug && r ? GSL_SUCCESS : GSL_ENOMEM;
	for (int i = 0; !rc && i < n; i++) {
		memcpy(aug + i * n2, l->a + i * n, (size_t)n * sizeof *aug);
		aug[i * n2 + n] = l->b[i];
	}
	if (!rc) {
		aug[n * n2 + n + 1] = 1.0;
		rc = fs_expm(n2, aug, T, r) == FS_OK ? GSL_SUCCESS : GSL_EFAILED;
	}
	for (int i = 0; !rc && i < n; i++)
		ws[i] = r[i * n2 + n + 1] / T; /* G2 */
	if (!rc) {
		double *pg2 = dalloc((size_t)n);
		rc = pg2 ? GSL_SUCCESS : GSL_ENOMEM;
		if (!rc) {
			matvec(n, l->phi, ws, pg2);
			for (int i = 0; i < n; i++) {
				l->g0[i] += pg2[i] - ws[i];
				l->e0 += l->c[i] * ws[i];
			}
		}
		free(pg2);
	}
	free(aug), free(r);
	return rc;
}

/* Phi, G0, G1, e0, e1 and m as in the file comment, then the Hessenberg
 * form of Phi. */
static int discretise(fs_loop *l)
{
	int n = l->n;
	size_t nn = (size_t)n;
	double T = l->ts_s;
	double mf = floor(l->delay_s / T);
	double tau = l->delay_s - mf * T;
	if (tau >= T || tau < 1e-12 * T) { /* rounding of a whole multiple */
		mf += tau >= T ? 1 : 0;
		tau = 0;
	}
	if (T - tau < 1e-12 * T)
		mf += 1, tau = 0;
	l->m = (int)mf;
	l->phi = dalloc(nn * nn), l->g0 = dalloc(nn), l->g1 = dalloc(nn);
	l->ph = dalloc(nn * nn), l->pb0 = dalloc(nn), l->pb1 = dalloc(nn);
	l->pc = dalloc(nn);
	double *e1 = dalloc(nn * nn), *e2 = dalloc(nn * nn), *i2 = dalloc(nn);
	double *u = dalloc(nn * nn);
	int rc = l->phi && l->g0 && l->g1 && l->ph && l->pb0 && l->pb1 &&
			 l->pc && e1 && e2 && i2 && u ? 0 : GSL_ENOMEM;
	l->e0 = l->e1 = 0;
	if (!rc && n > 0) {
		/* e1 = e^{A(T - tau)}, G0 = int_0^{T - tau}; e2 = e^{A tau} */
		rc = exp_int(l, T - tau, e1, l->g0);
		if (!rc && tau > 0 && l->hold == FS_HOLD_FOH)
			rc = GSL_EDOM; /* refused in fs_loop_set_* */
		if (!rc && tau > 0)
			rc = exp_int(l, tau, e2, i2);
		if (!rc && tau > 0) {
			matmul(n, e1, e2, l->phi);
			matvec(n, e1, i2, l->g1); /* G1 */
		} else if (!rc) {
			memcpy(l->phi, e1, nn * nn * sizeof *e1);
		}
		if (!rc && l->hold == FS_HOLD_IMPULSE) {
			/* impulse: input T e^{A(T - tau)} B at lag m */
			matvec(n, e1, l->b, l->g0);
			for (int i = 0; i < n; i++)
				l->g0[i] *= T;
			memset(l->g1, 0, nn * sizeof *l->g1);
			if (tau == 0)
				for (int i = 0; i < n; i++)
					l->e0 += T * l->c[i] * l->b[i];
		}
		if (!rc && l->hold == FS_HOLD_FOH)
			rc = foh_input(l, i2);
		if (!rc)
			rc = hessenberg(n, l->phi, l->ph, u);
		if (!rc)
			transform(n, u, l->g0, l->pb0, l->c, l->pc);
		if (!rc)
			transform(n, u, l->g1, l->pb1, NULL, NULL);
	}
	if (l->hold == FS_HOLD_ZOH) {
		if (tau > 0)
			l->e1 = l->d;
		else
			l->e0 = l->d;
	} else if (l->hold == FS_HOLD_FOH) {
		l->e0 += l->d;
	}
	free(e1), free(e2), free(i2), free(u);
	return rc;
}

static fs_status rebuild(fs_loop *l, fs_error *err)
{
	free_sampled(l);
	if (l->ts_s <= 0)
		return FS_OK;
	if (l->delay_s / l->ts_s > FS_LOOP_MAX_DELAY_STATES)
		return fs_error_set(err, FS_ERR_RANGE, "loop: delay %g s is %g "
				    "sample periods; at most %d are supported",
				    l->delay_s, l->delay_s / l->ts_s,
				    FS_LOOP_MAX_DELAY_STATES);
	fs_gsl_errors_off();
	int rc = discretise(l);
	if (rc == GSL_ENOMEM)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER, "loop: discretisation "
				    "failed (%s)", gsl_strerror(rc));
	return FS_OK;
}

static const char *const hold_names[FS_HOLD_COUNT] = {"impulse", "zoh", "foh"};

const char *fs_hold_name(fs_hold h)
{
	return (unsigned)h < FS_HOLD_COUNT ? hold_names[h] : "?";
}

bool fs_hold_parse(const char *s, fs_hold *out)
{
	for (int i = 0; s && i < FS_HOLD_COUNT; i++)
		if (!strcmp(s, hold_names[i])) {
			*out = (fs_hold)i;
			return true;
		}
	return false;
}

fs_hold fs_loop_hold(const fs_loop *l)
{
	return l && l->ts_s > 0 ? l->hold : FS_HOLD_ZOH;
}

/* The FOH realisation above needs a delay of whole samples. */
static fs_status check_foh_delay(const fs_loop *l, double ts, fs_hold h,
				 double delay, fs_error *err)
{
	if (h != FS_HOLD_FOH || ts <= 0 || delay == 0)
		return FS_OK;
	double m = delay / ts;
	if (fabs(m - round(m)) <= 1e-9 * fmax(1, m))
		return FS_OK;
	(void)l;
	return fs_error_set(err, FS_ERR_INPUT, "loop: a first-order hold takes "
			    "a delay of whole sample periods (%g s is %g of "
			    "T = %g s); use --hold zoh or a multiple of T",
			    delay, m, ts);
}

fs_status fs_loop_set_sampling(fs_loop *l, double ts_s, fs_hold hold,
			       fs_error *err)
{
	fs_error_clear(err);
	if (!l)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL loop");
	if (!(ts_s > 0) || !isfinite(ts_s))
		return fs_error_set(err, FS_ERR_INPUT, "loop: sample period %g s: "
				    "must be finite and > 0", ts_s);
	if ((unsigned)hold >= FS_HOLD_COUNT)
		return fs_error_set(err, FS_ERR_INPUT, "loop: unknown hold %d "
				    "(expected zoh, foh or impulse)", (int)hold);
	if (hold == FS_HOLD_IMPULSE && l->d != 0)
		return fs_error_set(err, FS_ERR_INPUT, "loop: an impulse sampler "
				    "(no hold) needs a strictly proper G "
				    "(feedthrough D = %g); use --hold zoh or foh",
				    l->d);
	fs_status s = check_foh_delay(l, ts_s, hold, l->delay_s, err);
	if (s)
		return s;
	double ts0 = l->ts_s;
	fs_hold h0 = l->hold;
	l->ts_s = ts_s;
	l->hold = hold;
	s = rebuild(l, err);
	if (s) {
		l->ts_s = ts0, l->hold = h0;
		rebuild(l, NULL);
	}
	return s;
}

fs_status fs_loop_set_delay(fs_loop *l, double delay_s, fs_error *err)
{
	fs_error_clear(err);
	if (!l)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL loop");
	if (!(delay_s >= 0) || !isfinite(delay_s))
		return fs_error_set(err, FS_ERR_INPUT, "loop: delay %g s: must be "
				    "finite and >= 0", delay_s);
	fs_status s0 = check_foh_delay(l, l->ts_s, l->hold, delay_s, err);
	if (s0)
		return s0;
	double d0 = l->delay_s;
	l->delay_s = delay_s;
	fs_status s = rebuild(l, err);
	if (s) {
		l->delay_s = d0;
		rebuild(l, NULL);
	}
	return s;
}

fs_status fs_loop_set_gain(fs_loop *l, double k, fs_error *err)
{
	fs_error_clear(err);
	if (!l)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL loop");
	if (!isfinite(k))
		return fs_error_set(err, FS_ERR_INPUT, "loop: gain %g is not "
				    "finite", k);
	l->k = k;
	return FS_OK;
}

bool fs_loop_is_sampled(const fs_loop *l)
{
	return l && l->ts_s > 0;
}

double fs_loop_sample_period(const fs_loop *l)
{
	return l ? l->ts_s : 0;
}

double fs_loop_delay(const fs_loop *l)
{
	return l ? l->delay_s : 0;
}

/* ---- response ------------------------------------------------------- */

static inline double cabs1(double complex z)
{
	return fabs(creal(z)) + fabs(cimag(z));
}

/* a * b without the C99 Annex G inf/nan recovery (a library call per
 * product): the inner loops below are four times faster with it. */
static inline double complex cmul(double complex a, double complex b)
{
	double ar = creal(a), ai = cimag(a), br = creal(b), bi = cimag(b);
	return CMPLX(ar * br - ai * bi, ar * bi + ai * br);
}

/* c . x with (zI - H) x = b0 + w1 b1 (b1 may be NULL), H upper Hessenberg:
 * Gaussian elimination with partial pivoting between neighbouring rows,
 * O(n^2).  ws holds n * n + n complex values.  *terms = sum |c_k x_k|.
 * Infinite at a pole. */
static double complex hess_solve(int n, const double *h, const double *b0,
				 const double *b1, double complex w1,
				 const double *c, double complex z,
				 double complex *ws, double *terms)
{
	double complex *M = ws, *x = ws + (size_t)n * (size_t)n;
	for (int i = 0; i < n; i++) {
		for (int j = i > 0 ? i - 1 : 0; j < n; j++)
			M[i * n + j] = -h[i * n + j];
		M[i * n + i] += z;
		x[i] = b1 ? b0[i] + w1 * b1[i] : b0[i]; /* real * complex */
	}
	for (int k = 0; k + 1 < n; k++) {
		double complex *rk = M + k * n, *r1 = M + (k + 1) * n;
		if (cabs1(r1[k]) > cabs1(rk[k])) {
			for (int j = k; j < n; j++) {
				double complex t = rk[j];
				rk[j] = r1[j], r1[j] = t;
			}
			double complex t = x[k];
			x[k] = x[k + 1], x[k + 1] = t;
		}
		if (rk[k] == 0)
			continue;
		double complex f = r1[k] / rk[k];
		for (int j = k + 1; j < n; j++)
			r1[j] -= cmul(f, rk[j]);
		x[k + 1] -= cmul(f, x[k]);
	}
	double complex y = 0;
	double t = 0;
	for (int k = n - 1; k >= 0; k--) {
		double complex s = x[k];
		for (int j = k + 1; j < n; j++)
			s -= cmul(M[k * n + j], x[j]);
		if (M[k * n + k] == 0) {
			*terms = INFINITY;
			return INFINITY;
		}
		x[k] = s / M[k * n + k];
		y += c[k] * x[k];
		t += fabs(c[k]) * cabs1(x[k]);
	}
	*terms = t;
	return y;
}

void fs_loop_response_noise(const fs_loop *l, double w, double *re,
			    double *im, double *noise)
{
	double complex stack[FS_LOOP_STACK_N * (FS_LOOP_STACK_N + 1)];
	double complex *ws = stack, L;
	double terms;
	int n = l->n;
	if (n > FS_LOOP_STACK_N) {
		ws = malloc((size_t)n * ((size_t)n + 1) * sizeof *ws);
		if (!ws) {
			*re = *im = NAN;
			if (noise)
				*noise = INFINITY;
			return;
		}
	}
	if (l->ts_s > 0) {
		double complex z = cexp(I * w * l->ts_s), zi = conj(z);
		L = hess_solve(n, l->ph, l->pb0, l->pb1, zi, l->pc, z, ws, &terms) +
		    l->e0 + l->e1 * zi;
		terms += fabs(l->e0) + fabs(l->e1);
		if (l->m)
			L *= cexp(-I * w * l->ts_s * l->m);
	} else {
		L = hess_solve(n, l->h, l->hb, NULL, 0, l->hc, I * w, ws, &terms) +
		    l->d;
		terms += fabs(l->d);
		if (l->delay_s > 0)
			L *= cexp(-I * w * l->delay_s);
	}
	L *= l->k;
	if (ws != stack)
		free(ws);
	*re = creal(L);
	*im = cimag(L);
	if (noise)
		*noise = FS_LOOP_NOISE_FACTOR * (n + 1) * DBL_EPSILON *
			 fabs(l->k) * terms;
}

void fs_loop_response(const fs_loop *l, double w, double *re, double *im)
{
	fs_loop_response_noise(l, w, re, im, NULL);
}

/* ---- poles ---------------------------------------------------------- */

static fs_status eigen(int n, double *m, double **poles, size_t *n_out,
		       fs_error *err)
{
	*poles = NULL;
	*n_out = 0;
	if (n == 0)
		return FS_OK;
	size_t nn = (size_t)n;
	/* GSL's balancing never ends on an inf or NaN entry (gain 1e308) */
	for (size_t i = 0; i < nn * nn; i++)
		if (!isfinite(m[i]))
			return fs_error_set(err, FS_ERR_RANGE, "loop: the state matrix "
					    "overflows double precision (an entry is %g); "
					    "scale the gain or the coefficients into "
					    "|x| < 1e300", m[i]);
	gsl_matrix_view M = gsl_matrix_view_array(m, nn, nn);
	gsl_vector_complex *ev = gsl_vector_complex_alloc(nn);
	gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(nn);
	double *p = dalloc(2 * nn);
	fs_gsl_errors_off();
	int rc = ev && w && p ? 0 : GSL_ENOMEM;
	if (!rc) {
		gsl_eigen_nonsymm_params(0, 1, w); /* balance */
		rc = gsl_eigen_nonsymm(&M.matrix, ev, w);
	}
	for (size_t i = 0; !rc && i < nn; i++) {
		gsl_complex z = gsl_vector_complex_get(ev, i);
		p[2 * i] = GSL_REAL(z), p[2 * i + 1] = GSL_IMAG(z);
	}
	gsl_vector_complex_free(ev);
	gsl_eigen_nonsymm_free(w);
	if (rc) {
		free(p);
		return rc == GSL_ENOMEM
			       ? fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory")
			       : fs_error_set(err, FS_ERR_SOLVER, "loop: eigenvalues "
					      "failed (%s)", gsl_strerror(rc));
	}
	*poles = p;
	*n_out = nn;
	return FS_OK;
}

/* The discrete open loop with the delayed inputs as states,
 * xi = [x; u_{k-1}; ...; u_{k-M}]: ad (N x N), bd, cd (gain included),
 * dd; N = n + M. */
static int discrete_ss(const fs_loop *l, double **ad, double **bd, double **cd,
		       double *dd)
{
	int n = l->n, m = l->m;
	bool lag1 = l->e1 != 0;
	for (int i = 0; i < n; i++)
		lag1 = lag1 || l->g1[i] != 0;
	int M = m + (lag1 ? 1 : 0), N = n + M;
	*ad = dalloc((size_t)N * (size_t)N);
	*bd = dalloc((size_t)N);
	*cd = dalloc((size_t)N);
	if (!*ad || !*bd || !*cd)
		return -1;
	double *A = *ad, *B = *bd, *C = *cd;
	for (int i = 0; i < n; i++) {
		memcpy(A + i * N, l->phi + i * n, (size_t)n * sizeof *A);
		C[i] = l->k * l->c[i];
	}
	/* lag j enters column n + j - 1 (j >= 1) or the input (j = 0) */
	for (int lag = m; lag <= m + 1 && lag <= M; lag++) {
		const double *g = lag == m ? l->g0 : l->g1;
		double e = l->k * (lag == m ? l->e0 : l->e1);
		for (int i = 0; i < n; i++) {
			if (lag == 0)
				B[i] = g[i];
			else
				A[i * N + n + lag - 1] = g[i];
		}
		if (lag == 0)
			*dd = e;
		else
			C[n + lag - 1] = e;
	}
	if (M > 0)
		B[n] = 1.0;
	for (int i = 1; i < M; i++)
		A[(n + i) * N + n + i - 1] = 1.0;
	return N;
}

fs_status fs_loop_open_loop_poles(const fs_loop *l, double **poles,
				  size_t *n_out, fs_error *err)
{
	fs_error_clear(err);
	if (!l || !poles || !n_out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL argument");
	if (l->ts_s <= 0) {
		size_t nn = (size_t)l->n;
		double *a = dalloc(nn * nn);
		if (!a)
			return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
		memcpy(a, l->a, nn * nn * sizeof *a);
		fs_status s = eigen(l->n, a, poles, n_out, err);
		free(a);
		return s;
	}
	double *ad, *bd, *cd, dd = 0;
	int N = discrete_ss(l, &ad, &bd, &cd, &dd);
	fs_status s = N < 0 ? fs_error_set(err, FS_ERR_NOMEM, "loop: out of "
					   "memory")
			    : eigen(N, ad, poles, n_out, err);
	free(ad), free(bd), free(cd);
	return s;
}

fs_status fs_loop_closed_loop_poles(const fs_loop *l, double **poles,
				    size_t *n_out, fs_error *err)
{
	fs_error_clear(err);
	if (!l || !poles || !n_out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL argument");
	*poles = NULL;
	*n_out = 0;
	if (l->ts_s <= 0 && l->delay_s > 0)
		return fs_error_set(err, FS_ERR_INPUT, "loop: a continuous loop "
				    "with a transport lag (%g s) has infinitely "
				    "many closed-loop poles; sample it "
				    "(fs_loop_set_sampling) or decide stability "
				    "with the Nyquist count", l->delay_s);
	double *a, *b, *c, d = 0;
	int N;
	if (l->ts_s > 0) {
		N = discrete_ss(l, &a, &b, &c, &d);
	} else {
		N = l->n;
		size_t nn = (size_t)N;
		a = dalloc(nn * nn), b = dalloc(nn), c = dalloc(nn);
		if (a && b && c) {
			memcpy(a, l->a, nn * nn * sizeof *a);
			memcpy(b, l->b, nn * sizeof *b);
			for (int i = 0; i < N; i++)
				c[i] = l->k * l->c[i];
			d = l->k * l->d;
		} else {
			N = -1;
		}
	}
	fs_status s = FS_OK;
	if (N < 0)
		s = fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	else if (1 + d == 0)
		s = fs_error_set(err, FS_ERR_INPUT, "loop: 1 + L(inf) = 0: the "
				 "closed loop L/(1 + L) is not proper (feedthrough "
				 "%g)", d);
	if (!s) {
		/* u = -y = -(c xi + d u)  =>  xi' = (A - b c / (1 + d)) xi */
		for (int i = 0; i < N; i++)
			for (int j = 0; j < N; j++)
				a[i * N + j] -= b[i] * c[j] / (1 + d);
		s = eigen(N, a, poles, n_out, err);
	}
	free(a), free(b), free(c);
	return s;
}

fs_status fs_loop_zeros(const fs_loop *l, double **zeros, size_t *n_out,
			fs_error *err)
{
	fs_error_clear(err);
	if (!l || !zeros || !n_out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL argument");
	*zeros = NULL;
	*n_out = 0;
	if (!l->nz)
		return FS_OK;
	*zeros = dalloc(2 * l->nz);
	if (!*zeros)
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	memcpy(*zeros, l->zeros, 2 * l->nz * sizeof(double));
	*n_out = l->nz;
	return FS_OK;
}

double fs_loop_gain(const fs_loop *l)
{
	return l->k;
}

/* ---- bilinear characteristic polynomial ------------------------------- */

fs_status fs_loop_bilinear_charpoly(const fs_loop *l, double *coef, int max,
				    int *deg, fs_error *err)
{
	if (!fs_loop_is_sampled(l))
		return fs_error_set(err, FS_ERR_INPUT, "loop: the bilinear "
				    "polynomial is for a sampled loop");
	double *p = NULL;
	size_t n = 0;
	fs_status st = fs_loop_closed_loop_poles(l, &p, &n, err);
	if (st)
		return st;
	double complex *c = calloc(n + 1, sizeof *c);
	if (!c) {
		free(p);
		return fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	}
	/* prod over poles of ((1 + z_i) w + (1 - z_i)), lowest power first */
	int d = 0;
	c[0] = 1;
	for (size_t i = 0; i < n; i++) {
		double complex z = p[2 * i] + I * p[2 * i + 1];
		double complex a = 1 + z, b = 1 - z;
		if (cabs(a) <= 1e-12) { /* z = -1: a root at w = infinity */
			for (int k = 0; k <= d; k++)
				c[k] *= b;
			continue;
		}
		c[d + 1] = 0;
		for (int k = d + 1; k >= 1; k--)
			c[k] = c[k] * b + c[k - 1] * a;
		c[0] *= b;
		d++;
	}
	free(p);
	if (d > max) {
		free(c);
		return fs_error_set(err, FS_ERR_RANGE, "loop: characteristic "
				    "polynomial of degree %d (at most %d)", d, max);
	}
	double top = cabs(c[d]) > 0 ? cabs(c[d]) : 1;
	for (int k = 0; k <= d; k++)
		coef[d - k] = creal(c[k]) / top; /* conjugate pairs: real */
	*deg = d;
	free(c);
	return FS_OK;
}

/* ---- the closed loop's zeros and step response ------------------------- */

fs_status fs_loop_closed_loop_zeros(const fs_loop *l, double **zeros,
				    size_t *n_out, fs_error *err)
{
	fs_error_clear(err);
	if (!l || !zeros || !n_out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL argument");
	if (l->ts_s <= 0)
		return fs_loop_zeros(l, zeros, n_out, err);
	*zeros = NULL;
	*n_out = 0;
	/* the invariant zeros of the discrete open loop (delay states in):
	   those of L(z), and so of L / (1 + L) */
	double *a, *b, *c, d = 0;
	int N = discrete_ss(l, &a, &b, &c, &d);
	fs_loop *z = NULL;
	fs_status s = N < 0 ? fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory")
			    : fs_loop_create_ss(N, a, b, c, d, &z, err);
	free(a), free(b), free(c);
	if (!s)
		s = fs_loop_zeros(z, zeros, n_out, err);
	fs_loop_free(&z);
	return s;
}

fs_status fs_loop_closed_loop_step(const fs_loop *l, double t_end, size_t n,
				   double *t, double *y, size_t *n_out,
				   fs_error *err)
{
	fs_error_clear(err);
	if (!l || !t || !y || !n_out)
		return fs_error_set(err, FS_ERR_INPUT, "loop: NULL argument");
	*n_out = 0;
	if (!(t_end > 0) || !isfinite(t_end) || n < 2)
		return fs_error_set(err, FS_ERR_INPUT, "step: %zu points over %g s: "
				    "need at least 2 points over a time > 0", n, t_end);
	if (l->ts_s <= 0 && l->delay_s > 0)
		return fs_error_set(err, FS_ERR_INPUT, "step: a continuous loop with a "
				    "transport lag (%g s) is a delay equation; sample it "
				    "(--ts) for its step response", l->delay_s);
	bool sampled = l->ts_s > 0;
	double *a, *b, *c, d = 0;
	int N;
	if (sampled) {
		N = discrete_ss(l, &a, &b, &c, &d);
	} else {
		N = l->n;
		size_t nn = (size_t)N;
		a = dalloc(nn * nn), b = dalloc(nn), c = dalloc(nn);
		if (a && b && c) {
			memcpy(a, l->a, nn * nn * sizeof *a);
			memcpy(b, l->b, nn * sizeof *b);
			for (int i = 0; i < N; i++)
				c[i] = l->k * l->c[i];
			d = l->k * l->d;
		} else {
			N = -1;
		}
	}
	fs_status s = FS_OK;
	size_t nn = N > 0 ? (size_t)N : 1;
	double *phi = N >= 0 ? dalloc(nn * nn) : NULL, *gam = N >= 0 ? dalloc(nn) : NULL;
	double *x = N >= 0 ? dalloc(nn) : NULL, *xn = N >= 0 ? dalloc(nn) : NULL;
	if (N < 0 || !phi || !gam || !x || !xn)
		s = fs_error_set(err, FS_ERR_NOMEM, "loop: out of memory");
	else if (1 + d == 0)
		s = fs_error_set(err, FS_ERR_INPUT, "loop: 1 + L(inf) = 0: the "
				 "closed loop L/(1 + L) is not proper (feedthrough %g)", d);
	/* r = 1, u = r - y, y = (c x + d u):  y = (c x + d) / (1 + d),
	   the state driven by b u = b (1 - c x) / (1 + d) */
	for (int i = 0; !s && i < N; i++) {
		for (int j = 0; j < N; j++)
			a[i * N + j] -= b[i] * c[j] / (1 + d);
		b[i] /= 1 + d;
	}
	double h = t_end / (double)(n - 1);
	if (sampled) { /* one value a sample, held between them */
		h = l->ts_s;
		size_t m = (size_t)floor(t_end / h + 1e-9) + 1;
		n = m < n ? m : n;
		if (!s) {
			memcpy(phi, a, nn * nn * sizeof *phi);
			memcpy(gam, b, nn * sizeof *gam);
		}
	} else if (!s && N > 0) { /* exact over each step: the input is constant */
		s = fs_expm_hold(N, 1, a, b, h, 0, phi, gam);
		if (s)
			fs_error_set(err, s, "step: the closed loop's matrix exponential "
				     "failed (%s)", s == FS_ERR_NOMEM ? "out of memory"
				     : "not finite");
	}
	for (size_t k = 0; !s && k < n; k++) {
		double cx = 0;
		for (int i = 0; i < N; i++)
			cx += c[i] * x[i];
		t[k] = (double)k * h;
		y[k] = (cx + d) / (1 + d);
		for (int i = 0; i < N; i++) {
			double v = gam[i];
			for (int j = 0; j < N; j++)
				v += phi[i * N + j] * x[j];
			xn[i] = v;
		}
		memcpy(x, xn, nn * sizeof *x);
		if (!isfinite(y[k])) {
			n = k;
			break;
		}
	}
	if (!s)
		*n_out = n;
	free(a), free(b), free(c), free(phi), free(gam), free(x), free(xn);
	return s;
}
