/*
 * fourier.h - Fourier series of unequally spaced points (docs/design.md §4.8; seed
 * 002, WES 1965, Appendix A "Fourier Series Curve Fit for Unequally Spaced
 * Points", J. F. Smith after Zettlemoyer and Bowman).
 *
 *   f(t) = a0/2 + sum_{i=1..N} c_i sin(2 pi i t / P + alpha_i)      (A eq. 4)
 *
 * with the Euler coefficients (A eqs. 1-3, written there with 2p = P)
 *
 *   a0  = (2/P) ∫ f dt,  a_i = (2/P) ∫ f cos(2 pi i t/P) dt,
 *   b_i = (2/P) ∫ f sin(2 pi i t/P) dt,
 *
 * integrated EXACTLY over the piecewise-linear interpolant of the points
 * ("straight lines are calculated between each set of data points ... used
 * as the f(x) in the interval"), one segment at a time in closed form: no
 * resampling, no FFT.  A polyline's coefficients are therefore its exact
 * Fourier coefficients.
 *
 * Conventions (see fourier.c for the seed evidence):
 *  - t is absolute, as in the 1965 program (SINF(Z*XPI*T(I)/PT+Y)): the
 *    series is periodic with period P and reproduces the profile on
 *    [x0, x0 + P], x0 the first abscissa.
 *  - P defaults to the span x_last - x0 (the program's PTT = T(M) - T(1)).
 *    A longer P closes the profile with a straight line from the last point
 *    back to the first value at x0 + P (what a 1965 user did by punching one
 *    more card, cf. "test site 15/2 ... with extended flat"); a shorter P
 *    cuts the profile at x0 + P (interpolated there) and ignores later
 *    points.
 *  - c_i = sqrt(a_i^2 + b_i^2) >= 0 and alpha_i = atan2(a_i, b_i) in
 *    (-pi, pi], radians (docs/design.md §4.8).  The program printed the equivalent
 *    pair c_i sign(b_i), atan(a_i/b_i) (principal value, radians, "ANGLE
 *    (RAD)"); fs_fourier_term also returns that form.
 */
#ifndef FS_FOURIER_H
#define FS_FOURIER_H

#include <stddef.h>

#include "base/status.h"

#define FS_FOURIER_MAX_TERMS 1000

/* A user period within this fraction of the span is the span itself (so that
 * x0 + P rounding off the last abscissa does not add a sliver segment). */
#define FS_FOURIER_PERIOD_REL_TOL 1e-12

typedef struct fs_fourier fs_fourier;

/* Term n (1 … N) of the series. */
typedef struct {
	int n;
	double a, b;       /* Euler cosine and sine coefficients (A eqs. 2, 3) */
	double c, alpha;   /* amplitude >= 0, phase atan2(a, b), rad          */
	double c_1965;     /* the program's amplitude: c with the sign of b   */
	double alpha_1965; /* the program's ATANF(A/B), rad, in [-pi/2, pi/2] */
} fs_fourier_term;

/* Fit at input point k, as the program's TABULATION printed it. */
typedef struct {
	double x, y;       /* the input point                                 */
	double fit;        /* the series at x ("CAL F(X)")                    */
	double error;      /* fit - y                                         */
	double error_pct;  /* 100 |error / y|; NAN when y = 0 (the program
			      printed 0.00 there)                             */
} fs_fourier_point;

/* Fits `terms` terms (1 … FS_FOURIER_MAX_TERMS) to the n >= 2 points
 * (x[k], y[k]) (copied), x strictly increasing, all finite, over period
 * period (> 0 and finite; 0 = the span x[n-1] - x[0], see the conventions
 * above).  Also evaluates the fit at every input point in [x0, x0 + P].
 * Returns FS_OK and *out, to be released with fs_fourier_free, or
 * FS_ERR_INPUT (message names the offending point or argument) or
 * FS_ERR_NOMEM, with *out = NULL and a message in err (may be NULL). */
fs_status fs_fourier_create(const double *x, const double *y, size_t n,
			    int terms, double period,
			    fs_fourier **out /* OUT */, fs_error *err);

/* Releases *f and sets *f = NULL; f or *f may be NULL. */
void fs_fourier_free(fs_fourier **f);

int fs_fourier_terms(const fs_fourier *f);     /* N                          */
/* The Nyquist-like limit of the fit: half the points in the period.  More
 * terms than this are not determined by the points (a polyline's higher
 * harmonics only echo its corners), as the 1965 program's own limit of 52
 * terms for at most 100 points says. */
int fs_fourier_term_limit(const fs_fourier *f);
double fs_fourier_period(const fs_fourier *f); /* P, units of x              */
double fs_fourier_origin(const fs_fourier *f); /* x0, first abscissa         */
double fs_fourier_a0(const fs_fourier *f);     /* twice the mean over P      */

/* Term n, 1 <= n <= N; FS_ERR_RANGE (out untouched) otherwise. */
fs_status fs_fourier_term_get(const fs_fourier *f, int n,
			      fs_fourier_term *out /* OUT */);

/* The series at t (any t: it is periodic), in units of y. */
double fs_fourier_eval(const fs_fourier *f, double t);

/* Input points evaluated (those with x <= x0 + P) and point k of them
 * (FS_ERR_RANGE, out untouched, for k out of range). */
size_t fs_fourier_point_count(const fs_fourier *f);
fs_status fs_fourier_point_get(const fs_fourier *f, size_t k,
			       fs_fourier_point *out /* OUT */);

/* Largest |fit - y| over the evaluated points, units of y. */
double fs_fourier_max_error(const fs_fourier *f);

/* Max error / (max y - min y) of the evaluated points: "the maximum
 * departure ... was 1.5% of the total height" (seed 002 ¶11).  NAN for a
 * flat profile. */
double fs_fourier_max_error_rel_height(const fs_fourier *f);

/* Max error / max |y|: the program's "FULL SCALE ERROR" ("the maximum
 * absolute error divided by the maximum f(x)", Appendix A Output).  NAN when
 * every y is 0. */
double fs_fourier_max_error_rel_full_scale(const fs_fourier *f);

/* Samples the series on t0, t0 + step, … up to t1 (t1 itself included as the
 * last sample, within step/1e9), for use as a table (e.g.
 * fs_thrust_create_table).  Needs finite t0 < t1, step > 0 and at most
 * max_samples samples.  On FS_OK *t and *y are malloc'd arrays of *n values
 * the caller free()s; on failure (FS_ERR_INPUT, FS_ERR_RANGE, FS_ERR_NOMEM)
 * they are NULL and *n = 0. */
fs_status fs_fourier_sample(const fs_fourier *f, double t0, double t1,
			    double step, size_t max_samples,
			    double **t /* OUT */, double **y /* OUT */,
			    size_t *n /* OUT */, fs_error *err);

/* Reads a CSV of "x,y" rows: an optional header line (the first non-comment
 * line, if its first field is not a number), '#' comments, blank lines.
 * Rejects, naming path:line, an unparsable or non-finite field, a row
 * without exactly two fields, an x not greater than the one before (a
 * duplicate is called one), and fewer than 2 points (FS_ERR_INPUT; FS_ERR_IO
 * if the file cannot be read; FS_ERR_NOMEM).  On FS_OK *x and *y are
 * malloc'd arrays of *n points the caller free()s; on failure NULL, 0. */
fs_status fs_fourier_load_csv(const char *path, double **x /* OUT */,
			      double **y /* OUT */, size_t *n /* OUT */,
			      fs_error *err);

#endif
