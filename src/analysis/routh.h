/*
 * routh.h - the Routh–Hurwitz array of a real polynomial of any order, with
 * both special cases, cross-checked against the polynomial's roots.
 *
 * Kroeger (1964), Appendix B "Routh's Stability Criteria" and Chapter VI:
 * the array a0 a2 a4 … / a1 a3 a5 … / b1 b3 … with b1 = (a1 a2 − a0 a3)/a1
 * etc.; the number of sign changes of the first column is the number of
 * right-half-plane roots.  The quartic of the two-mass stability model
 * (eq. 6.18) and its conditions n1 > 0, n2 − n3/n1 > 0, n3 − n1 n4/m1 > 0,
 * n4 > 0 (eqs. 6.19–6.23; S_k > 1 from 6.22) are provided for Appendix B;
 * eq. 6.54 is the stabilizer-damper quartic Kroeger checks the same way.
 *
 * Special cases (docs/design.md §4.5):
 *  - a zero first-column element with the rest of its row non-zero is
 *    replaced by epsilon = eps_rel times the row's largest magnitude
 *    (epsilon method); the signs are those of the limit epsilon -> 0+, and
 *    the array is rebuilt with a 100 times smaller epsilon to confirm it;
 *  - a row of zeros is replaced by the coefficients of the derivative of the
 *    auxiliary polynomial formed from the row above.  The auxiliary
 *    polynomial's roots are symmetric about the origin; those of its roots
 *    that are on the imaginary axis are counted as deg A − 2 × (sign changes
 *    from the auxiliary row down).
 * A root at s = 0 counts as on the imaginary axis (it is neither in the left
 * nor in the right half plane), so s^2 (s + 1)(s + 2) has rhp 0, imag 2.
 *
 * Order 12+ with roots spread over decades overflows or loses all digits in
 * a naive array, so the polynomial is first scaled, s = omega0 sigma, with
 * omega0 the geometric mean of the magnitudes of its non-zero roots,
 * |c_last/c_n|^(1/m) (exact: the product of the roots), and every row is
 * divided by its largest magnitude.  Neither changes a sign.
 */
#ifndef FS_ROUTH_H
#define FS_ROUTH_H

#include <stdbool.h>

#include "base/status.h"

#define FS_ROUTH_MAX_DEGREE 512

typedef struct fs_routh fs_routh;

typedef enum {
	FS_ROUTH_EPSILON,  /* zero first element replaced by +epsilon        */
	FS_ROUTH_ZERO_ROW  /* row of zeros replaced by dA/ds of the row above */
} fs_routh_kind;

/* One special case met while building the array. */
typedef struct {
	int row;            /* 0 = the s^n row … degree = the s^0 row          */
	fs_routh_kind kind;
} fs_routh_special;

/* Tolerances (all relative, dimensionless). */
typedef struct {
	double zero_tol; /* an element a b − c d is zero when its magnitude is
			    <= zero_tol (|a b| + |c d|): cancellation (1e-11) */
	double eps_rel;  /* epsilon = eps_rel × row's largest magnitude (1e-9) */
	double imag_tol; /* a root is on the imaginary axis when
			    |Re| <= imag_tol |root| (1e-8)                    */
	bool scale;      /* scale s by omega0 before building (true)          */
} fs_routh_opts;

/* Fills o with the defaults given above. */
void fs_routh_opts_default(fs_routh_opts *o /* OUT */);

/* Builds the Routh array of c_n s^n + … + c_1 s + c_0, coef = {c_n, …, c_0}
 * (degree + 1 values, highest power first; copied).  Needs
 * 1 <= degree <= FS_ROUTH_MAX_DEGREE, finite coefficients and c_n != 0 (no
 * leading zeros are stripped).  Also finds the roots (GSL companion matrix,
 * on the scaled polynomial, exact zero roots deflated first) and compares
 * their count in the right half plane and on the imaginary axis with the
 * array's; a disagreement clears the consistent flag and sets a warning, it
 * is not an error.
 * Returns FS_OK and *out, to be released with fs_routh_free; FS_ERR_INPUT or
 * FS_ERR_RANGE (bad argument or a coefficient range beyond double), or
 * FS_ERR_NOMEM with *out = NULL and a message in err (may be NULL). */
fs_status fs_routh_create(const double *coef, int degree,
			  fs_routh **out /* OUT */, fs_error *err);

/* As fs_routh_create with tolerances opts (NULL = defaults). */
fs_status fs_routh_create_opts(const double *coef, int degree,
			       const fs_routh_opts *opts,
			       fs_routh **out /* OUT */, fs_error *err);

/* Releases *r and sets *r = NULL; r or *r may be NULL. */
void fs_routh_free(fs_routh **r);

/* The polynomial's degree n. */
int fs_routh_degree(const fs_routh *r);

/* Frequency scale omega0 (1 when scaling is off): element values are those of
 * the array of p(omega0 sigma), rows normalised. */
double fs_routh_omega0(const fs_routh *r);

/* Rows of the array: degree + 1; row i is the s^(degree − i) row. */
int fs_routh_rows(const fs_routh *r);

/* Entries in row i, floor((degree − i)/2) + 1; 0 for a row out of range. */
int fs_routh_row_length(const fs_routh *r, int row);

/* Element (row, col) of the normalised array (largest magnitude of each row
 * is 1; an epsilon is a small positive number); 0 outside the array, as the
 * array is padded with zeros. */
double fs_routh_element(const fs_routh *r, int row, int col);

/* First column, fs_routh_rows() values, owned by r (valid until freed). */
const double *fs_routh_first_column(const fs_routh *r);

/* Sign changes of the first column, in the limit epsilon -> 0+. */
int fs_routh_sign_changes(const fs_routh *r);

/* Right-half-plane roots by Routh's theorem (= the sign changes). */
int fs_routh_rhp(const fs_routh *r);

/* Roots on the imaginary axis (s = 0 included) found by the array: the
 * auxiliary polynomial's imaginary-axis roots; 0 without a row of zeros
 * (the epsilon method cannot see them, the root cross-check can). */
int fs_routh_imag_axis(const fs_routh *r);

/* Special cases met, in row order; fs_routh_special_case returns case i
 * (0 <= i < count; row −1 when out of range). */
int fs_routh_special_count(const fs_routh *r);
fs_routh_special fs_routh_special_case(const fs_routh *r, int i);

/* "epsilon" or "zero_row" (static string). */
const char *fs_routh_kind_name(fs_routh_kind k);

/* Roots of the (unscaled) polynomial: count (degree, or 0 if GSL failed),
 * and root i in *re, *im (FS_ERR_RANGE for i out of range, NAN stored). */
int fs_routh_root_count(const fs_routh *r);
fs_status fs_routh_root(const fs_routh *r, int i, double *re /* OUT */,
			double *im /* OUT */);

/* The roots' own counts: real part > 0, and on the imaginary axis by
 * opts.imag_tol (exact zero roots included); −1 if GSL failed. */
int fs_routh_root_rhp(const fs_routh *r);
int fs_routh_root_imag_axis(const fs_routh *r);

/* True when the array and the roots agree (and, with an epsilon, a smaller
 * epsilon gives the same count); otherwise fs_routh_warning says why. */
bool fs_routh_consistent(const fs_routh *r);

/* One-line warning, "" when consistent; owned by r. */
const char *fs_routh_warning(const fs_routh *r);

/* ---- Appendix B / Chapter VI two-mass stability model (Figure 6-5) ---- */

/* Coefficients of the quartic 6.18, highest power first, for stabilizer
 * coefficients sk, sc, masses m1, m2, spring k and damper c (any consistent
 * units; lb-sec^2/in, lb/in, lb-sec/in in Kroeger).  With a^2 = K/M1,
 * b^2 = K/M2, 2 zeta1 a = C/M1, 2 zeta2 b = C/M2 (the definitions after
 * eq. 6.17), from the determinant of the transformed 6.15/6.16:
 *   coef = {1, 2(S_c zeta1 a + zeta2 b),
 *           S_k a^2 + 4 zeta1 zeta2 a b (S_c − 1) + b^2,
 *           2 a b [zeta2 a (S_k − 1) + zeta1 b (S_c − 1)],
 *           a^2 b^2 (S_k − 1)}.
 * Returns FS_ERR_INPUT (coef untouched) unless m1, m2, k > 0, c >= 0 and all
 * are finite. */
fs_status fs_routh_kroeger_quartic(double sk, double sc, double m1, double m2,
				   double k, double c, double coef[5] /* OUT */);

/* Conditions 6.19–6.22 on the quartic r^4 + n1 r^3 + n2 r^2 + n3 r + n4. */
typedef struct {
	double n[4];     /* n1 … n4 (coefficients of 6.18, leading 1)        */
	double m1;       /* n2 − n3/n1 (eq. 6.23); NAN if n1 = 0              */
	double m3;       /* n3 − n1 n4/m1; NAN if m1 = 0 or NAN               */
	bool holds[4];   /* holds[0] = 6.19 n1 > 0, [1] = 6.20 m1 > 0,
			    [2] = 6.21 m3 > 0, [3] = 6.22 n4 > 0              */
	bool stable;     /* all four hold                                    */
} fs_routh_kroeger_cond;

/* Evaluates 6.19–6.22 for the quartic of fs_routh_kroeger_quartic.  Returns
 * FS_ERR_INPUT as that function (out untouched). */
fs_status fs_routh_kroeger_conditions(double sk, double sc, double m1,
				      double m2, double k, double c,
				      fs_routh_kroeger_cond *out /* OUT */);

#endif
