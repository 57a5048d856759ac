/*
 * expm.c - matrix exponential and polynomial-hold discretisation (expm.h).
 */
#include "sim/expm.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) && !defined(__clang__)
#define FS_VECTORISE __attribute__((optimize("tree-vectorize")))
#else
#define FS_VECTORISE
#endif

/* c = a b, n x n row-major (i-k-j: the inner loop runs along rows, which
 * the compiler vectorises); c must not alias a or b.  For the n of a stand
 * (15 to 40) this is several times GSL's reference CBLAS. */
FS_VECTORISE
static void matmul(int n, const double *restrict a, const double *restrict b,
		   double *restrict c)
{
	size_t nn = (size_t)n;
	for (size_t i = 0; i < nn; i++) {
		double *restrict ci = c + i * nn;
		for (size_t j = 0; j < nn; j++)
			ci[j] = 0;
		for (size_t k = 0; k < nn; k++) {
			double aik = a[i * nn + k];
			const double *restrict bk = b + k * nn;
			for (size_t j = 0; j < nn; j++)
				ci[j] += aik * bk[j];
		}
	}
}

/* out = e^{m t} (n x n, row-major): scaling and squaring with the (6, 6)
 * Padé approximant, ||m t / 2^j||_inf <= 1/2 (Golub & Van Loan 9.3.1).
 * N = E + X O and D = E - X O from the even and odd parts
 * E = c0 + c2 X^2 + c4 X^4 + c6 X^6, O = c1 + c3 X^2 + c5 X^4
 * (Paterson-Stockmeyer: 4 products instead of 5), then D R = N by GSL's
 * LU with partial pivoting, then j squarings. */
static int pade(int n, const double *m, double t, double *out)
{
	size_t nn = (size_t)n, sz = nn * nn;
	double norm = 0;
	for (int i = 0; i < n; i++) {
		double r = 0;
		for (int j = 0; j < n; j++)
			r += fabs(m[i * n + j] * t);
		norm = fmax(norm, r);
	}
	int j = norm > 0.5 ? (int)ceil(log2(norm)) + 1 : 0;
	double sc = ldexp(t, -j);
	fs_gsl_errors_off();
	/* X, X^2, X^4, X^6, then E (in X4's place), O, X O, N, D */
	double *w = malloc(sizeof(double) * sz * 8);
	gsl_permutation *p = gsl_permutation_alloc(nn);
	if (!w || !p) {
		free(w);
		gsl_permutation_free(p);
		return GSL_ENOMEM;
	}
	double *X = w, *X2 = X + sz, *X4 = X2 + sz, *X6 = X4 + sz, *O = X6 + sz,
	       *XO = O + sz, *N = XO + sz, *D = N + sz;
	for (size_t k = 0; k < sz; k++)
		X[k] = m[k] * sc;
	double c[7] = {1};
	const int q = 6;
	for (int k = 1; k <= q; k++)
		c[k] = c[k - 1] * (double)(q - k + 1) / (double)(k * (2 * q - k + 1));
	matmul(n, X, X, X2);
	matmul(n, X2, X2, X4);
	matmul(n, X2, X4, X6);
	for (size_t k = 0; k < sz; k++) {
		double id = k % (nn + 1) == 0 ? 1.0 : 0.0;
		O[k] = c[1] * id + c[3] * X2[k] + c[5] * X4[k];
		X4[k] = c[0] * id + c[2] * X2[k] + c[4] * X4[k] + c[6] * X6[k]; /* E */
	}
	matmul(n, X, O, XO);
	for (size_t k = 0; k < sz; k++) {
		N[k] = X4[k] + XO[k];
		D[k] = X4[k] - XO[k];
	}
	int sg, rc;
	gsl_matrix_view Dv = gsl_matrix_view_array(D, nn, nn);
	gsl_matrix_view Nv = gsl_matrix_view_array(N, nn, nn);
	rc = gsl_linalg_LU_decomp(&Dv.matrix, p, &sg);
	for (size_t col = 0; !rc && col < nn; col++) {
		gsl_vector_view v = gsl_matrix_column(&Nv.matrix, col);
		rc = gsl_linalg_LU_svx(&Dv.matrix, p, &v.vector);
	}
	/* R = N, squared j times (ping-pong between N and X) */
	double *R = N, *T = X;
	for (int k = 0; !rc && k < j; k++) {
		matmul(n, R, R, T);
		double *sw = R;
		R = T;
		T = sw;
	}
	if (!rc)
		memcpy(out, R, sizeof(double) * sz);
	free(w);
	gsl_permutation_free(p);
	return rc;
}

fs_status fs_expm(int n, const double *A, double t, double *out)
{
	if (n < 1 || !A || !out || !isfinite(t))
		return FS_ERR_INPUT;
	for (int i = 0; i < n * n; i++)
		if (!isfinite(A[i]))
			return FS_ERR_SOLVER;
	int rc = pade(n, A, t, out);
	if (rc == GSL_ENOMEM)
		return FS_ERR_NOMEM;
	return rc ? FS_ERR_SOLVER : FS_OK;
}

fs_status fs_expm_hold(int n, int m, const double *A, const double *B,
		       double h, int deg, double *Phi, double *gam)
{
	if (n < 1 || m < 0 || deg < 0 || deg > FS_EXPM_MAX_DEGREE || !(h > 0))
		return FS_ERR_INPUT;
	int na = n + m * (deg + 1);
	size_t nn = (size_t)na * (size_t)na;
	double *M = calloc(nn, sizeof *M), *E = malloc(nn * sizeof *E);
	if (!M || !E) {
		free(M), free(E);
		return FS_ERR_NOMEM;
	}
	/* [[A h, B h, 0 ..], [0, 0, I ..], ..]: the chain w_j' = w_{j+1} in
	   s / h makes w_0 = (s/h)^j / j! for a start at block j */
	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			M[i * na + j] = A[i * n + j] * h;
		for (int j = 0; j < m; j++)
			M[i * na + n + j] = B[i * m + j] * h;
	}
	for (int b = 0; b < deg; b++)
		for (int j = 0; j < m; j++) {
			int r = n + b * m + j, c = n + (b + 1) * m + j;
			M[r * na + c] = 1.0;
		}
	fs_status s = fs_expm(na, M, 1.0, E);
	if (!s) {
		for (int i = 0; i < n; i++) {
			memcpy(Phi + i * n, E + i * na, sizeof(double) * (size_t)n);
			for (int b = 0; b <= deg; b++)
				memcpy(gam + (size_t)b * n * m + (size_t)i * m,
				       E + i * na + n + b * m, sizeof(double) * (size_t)m);
		}
	}
	free(M), free(E);
	return s;
}
