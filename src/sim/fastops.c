/*
 * fastops.c - small-system N_Vector kernels and dense LU solver (fastops.h).
 * Each kernel computes exactly what the serial SUNDIALS kernel of the same
 * name computes; only the loops are simpler.
 */
#include "sim/fastops.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sunmatrix/sunmatrix_dense.h>

#define LEN(v) ((int)NV_LENGTH_S(v))
#define DAT(v) NV_DATA_S(v)

static void lin_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
	const sunrealtype *xd = DAT(x), *yd = DAT(y);
	sunrealtype *zd = DAT(z);
	for (int i = 0, n = LEN(x); i < n; i++)
		zd[i] = a * xd[i] + b * yd[i];
}

static void scale(sunrealtype c, N_Vector x, N_Vector z)
{
	const sunrealtype *xd = DAT(x);
	sunrealtype *zd = DAT(z);
	for (int i = 0, n = LEN(x); i < n; i++)
		zd[i] = c * xd[i];
}

static void constant(sunrealtype c, N_Vector z)
{
	sunrealtype *zd = DAT(z);
	for (int i = 0, n = LEN(z); i < n; i++)
		zd[i] = c;
}

static sunrealtype wsqrsum(N_Vector x, N_Vector w)
{
	const sunrealtype *xd = DAT(x), *wd = DAT(w);
	sunrealtype s = 0;
	for (int i = 0, n = LEN(x); i < n; i++) {
		sunrealtype p = xd[i] * wd[i];
		s += p * p;
	}
	return s;
}

static sunrealtype wrmsnorm(N_Vector x, N_Vector w)
{
	return sqrt(wsqrsum(x, w) / LEN(x));
}

/* z = sum_j c[j] X[j]; z may be X[0] */
static int lin_comb(int nv, sunrealtype *c, N_Vector *X, N_Vector z)
{
	int n = LEN(z);
	sunrealtype *zd = DAT(z);
	const sunrealtype *x0 = DAT(X[0]);
	for (int i = 0; i < n; i++)
		zd[i] = c[0] * x0[i];
	for (int j = 1; j < nv; j++) {
		const sunrealtype *xj = DAT(X[j]);
		for (int i = 0; i < n; i++)
			zd[i] += c[j] * xj[i];
	}
	return 0;
}

/* Z[j] = a[j] x + Y[j] */
static int scale_add_multi(int nv, sunrealtype *a, N_Vector x, N_Vector *Y,
			   N_Vector *Z)
{
	int n = LEN(x);
	const sunrealtype *xd = DAT(x);
	for (int j = 0; j < nv; j++) {
		const sunrealtype *yd = DAT(Y[j]);
		sunrealtype *zd = DAT(Z[j]);
		for (int i = 0; i < n; i++)
			zd[i] = a[j] * xd[i] + yd[i];
	}
	return 0;
}

void fs_fastops_vector(N_Vector v)
{
	v->ops->nvlinearsum = lin_sum;
	v->ops->nvscale = scale;
	v->ops->nvconst = constant;
	v->ops->nvwsqrsumlocal = wsqrsum;
	v->ops->nvwrmsnorm = wrmsnorm;
	v->ops->nvlinearcombination = lin_comb;
	v->ops->nvscaleaddmulti = scale_add_multi;
}

/* ------------------------------------------------------------ dense LU */

typedef struct {
	int n;
	double *lu;   /* row-major factors, unit lower L below the diagonal */
	int *piv;     /* row swapped with row k at step k                   */
	long last_flag;
} dense_lu;

static SUNLinearSolver_Type ls_type(SUNLinearSolver S)
{
	(void)S;
	return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID ls_id(SUNLinearSolver S)
{
	(void)S;
	return SUNLINEARSOLVER_CUSTOM;
}

static int ls_init(SUNLinearSolver S)
{
	((dense_lu *)S->content)->last_flag = 0;
	return SUNLS_SUCCESS;
}

/* Gaussian elimination with partial pivoting; returns 0 or k+1 when the
 * pivot of column k is zero (as SUNDIALS' GETRF does). */
static long factor(dense_lu *d)
{
	int n = d->n;
	double *a = d->lu;
	for (int k = 0; k < n; k++) {
		int p = k;
		for (int i = k + 1; i < n; i++)
			if (fabs(a[i * n + k]) > fabs(a[p * n + k]))
				p = i;
		d->piv[k] = p;
		if (a[p * n + k] == 0)
			return k + 1;
		if (p != k)
			for (int j = 0; j < n; j++) {
				double t = a[k * n + j];
				a[k * n + j] = a[p * n + j];
				a[p * n + j] = t;
			}
		double inv = 1.0 / a[k * n + k];
		for (int i = k + 1; i < n; i++) {
			double l = a[i * n + k] *= inv;
			for (int j = k + 1; j < n; j++)
				a[i * n + j] -= l * a[k * n + j];
		}
	}
	return 0;
}

static int ls_setup(SUNLinearSolver S, SUNMatrix A)
{
	dense_lu *d = S->content;
	int n = d->n;
	for (int j = 0; j < n; j++) {
		const sunrealtype *col = SUNDenseMatrix_Column(A, j);
		for (int i = 0; i < n; i++)
			d->lu[i * n + j] = col[i];
	}
	d->last_flag = factor(d);
	return d->last_flag ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int ls_solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b,
		    sunrealtype tol)
{
	(void)A, (void)tol;
	dense_lu *d = S->content;
	int n = d->n;
	const double *a = d->lu;
	double *xd = DAT(x);
	if (x != b)
		memcpy(xd, DAT(b), sizeof(double) * (size_t)n);
	for (int k = 0; k < n; k++) { /* P b, then L y = P b */
		int p = d->piv[k];
		if (p != k) {
			double t = xd[k];
			xd[k] = xd[p];
			xd[p] = t;
		}
	}
	for (int i = 1; i < n; i++) {
		double s = xd[i];
		for (int j = 0; j < i; j++)
			s -= a[i * n + j] * xd[j];
		xd[i] = s;
	}
	for (int i = n - 1; i >= 0; i--) { /* U x = y */
		double s = xd[i];
		for (int j = i + 1; j < n; j++)
			s -= a[i * n + j] * xd[j];
		xd[i] = s / a[i * n + i];
	}
	d->last_flag = 0;
	return SUNLS_SUCCESS;
}

static sunindextype ls_last_flag(SUNLinearSolver S)
{
	return ((dense_lu *)S->content)->last_flag;
}

static int ls_free(SUNLinearSolver S)
{
	if (!S)
		return SUNLS_SUCCESS;
	dense_lu *d = S->content;
	if (d) {
		free(d->lu);
		free(d->piv);
		free(d);
	}
	S->content = NULL;
	SUNLinSolFreeEmpty(S);
	return SUNLS_SUCCESS;
}

SUNLinearSolver fs_fastops_dense_solver(int n, SUNContext ctx)
{
	SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
	dense_lu *d = calloc(1, sizeof *d);
	if (!S || !d) {
		free(d);
		if (S)
			SUNLinSolFreeEmpty(S);
		return NULL;
	}
	d->n = n;
	d->lu = malloc(sizeof(double) * (size_t)n * (size_t)n);
	d->piv = malloc(sizeof(int) * (size_t)n);
	S->content = d;
	S->ops->gettype = ls_type;
	S->ops->getid = ls_id;
	S->ops->initialize = ls_init;
	S->ops->setup = ls_setup;
	S->ops->solve = ls_solve;
	S->ops->lastflag = ls_last_flag;
	S->ops->free = ls_free;
	if (!d->lu || !d->piv) {
		ls_free(S);
		return NULL;
	}
	return S;
}
