/*
 * expm.h - the one matrix exponential of libflightstand and the exact
 * discretisation of x' = A x + B u with a polynomial hold of the input.
 *
 * Scaling and squaring with the (6, 6) diagonal Padé approximant after
 * ||A t||_inf <= 1/2 (Golub & Van Loan, Matrix Computations, Algorithm
 * 9.3.1; Moler & Van Loan 2003, method 3).  It replaces GSL's
 * gsl_linalg_exponential_ss because that routine picks its Taylor degree
 * and squarings from the largest |entry| of A (GSL linalg/exponential.c,
 * sup_norm), not from an operator norm: for the 15-20 state stand
 * matrices, whose rows sum many entries of like size, the true norm is
 * several times the largest entry and the Moler-Van Loan table's accuracy
 * premise does not hold; its branch for norms above 1000 also indexes the
 * table by the mode bits instead of the precision.  The Padé routine was
 * private to analysis/loop.c; it lives here now and loop.c, discrete.c
 * and the tests share it.
 */
#ifndef FS_EXPM_H
#define FS_EXPM_H

#include "base/status.h"

/* out = e^{A t}, A and out n x n row-major (may not alias).  FS_ERR_NOMEM
 * or FS_ERR_SOLVER (singular Padé denominator, non-finite A) on failure. */
fs_status fs_expm(int n, const double *A, double t, double *out /* OUT */);

#define FS_EXPM_MAX_DEGREE 3

/* Exact discretisation over one period h of x' = A x + B u, u(s) a
 * polynomial of degree <= deg in s / h (0 = zero-order hold, 1 = first-
 * order hold, up to FS_EXPM_MAX_DEGREE):
 *
 *   x(h) = Phi x(0) + sum_j Gam_j c_j   for u(s) = sum_j c_j (s/h)^j / j!,
 *   Phi = e^{Ah},  Gam_j = int_0^h e^{A(h-s)} B (s/h)^j / j! ds,
 *
 * from one exponential of the block matrix [[A h, B h, 0..], [0, 0, I, ..],
 * ..., [0 .. 0]] (Van Loan 1978).  A is n x n, B n x m, both row-major;
 * Phi n x n; gam (deg + 1) blocks of n x m, block j at gam + j n m.
 * Allocates its workspace. */
fs_status fs_expm_hold(int n, int m, const double *A, const double *B,
		       double h, int deg, double *Phi /* OUT */,
		       double *gam /* OUT */);

#endif
