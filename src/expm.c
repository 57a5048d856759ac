/*
 * expm.c - matrix exponential and polynomial-hold discretisation (expm.h).
 */
#include "expm.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* out = e^{m t} (n x n, row-major): scaling and squaring with the (6, 6)
 * Padé approximant, ||m t / 2^j||_inf <= 1/2 (Golub & Van Loan 9.3.1). */
static int pade(int n, const double *m, double t, double *out)
{
	size_t nn = (size_t)n;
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
	gsl_matrix *A = gsl_matrix_alloc(nn, nn), *X = gsl_matrix_alloc(nn, nn),
		   *T = gsl_matrix_alloc(nn, nn), *N = gsl_matrix_alloc(nn, nn),
		   *D = gsl_matrix_alloc(nn, nn);
	gsl_permutation *p = gsl_permutation_alloc(nn);
	int rc = A && X && T && N && D && p ? GSL_SUCCESS : GSL_ENOMEM;
	if (!rc) {
		for (int r = 0; r < n; r++)
			for (int c = 0; c < n; c++)
				gsl_matrix_set(A, (size_t)r, (size_t)c,
					       m[r * n + c] * sc);
		gsl_matrix_memcpy(X, A);
		gsl_matrix_set_identity(N);
		gsl_matrix_set_identity(D);
		double c = 0.5;
		gsl_matrix_memcpy(T, A);
		gsl_matrix_scale(T, c);
		gsl_matrix_add(N, T);
		gsl_matrix_sub(D, T);
		const int q = 6;
		for (int k = 2; k <= q; k++) {
			c *= (double)(q - k + 1) / (double)(k * (2 * q - k + 1));
			gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, A, X, 0.0, T);
			gsl_matrix_memcpy(X, T);
			gsl_matrix_scale(T, c);
			gsl_matrix_add(N, T);
			if (k % 2)
				gsl_matrix_sub(D, T);
			else
				gsl_matrix_add(D, T);
		}
		int sg;
		rc = gsl_linalg_LU_decomp(D, p, &sg);
		for (size_t col = 0; !rc && col < nn; col++) {
			gsl_vector_view v = gsl_matrix_column(N, col);
			rc = gsl_linalg_LU_svx(D, p, &v.vector);
		}
		for (int k = 0; !rc && k < j; k++) {
			gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1.0, N, N, 0.0, T);
			gsl_matrix_memcpy(N, T);
		}
		for (int r = 0; !rc && r < n; r++)
			for (int c2 = 0; c2 < n; c2++)
				out[r * n + c2] = gsl_matrix_get(N, (size_t)r,
								 (size_t)c2);
	}
	gsl_matrix_free(A), gsl_matrix_free(X), gsl_matrix_free(T);
	gsl_matrix_free(N), gsl_matrix_free(D);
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
