/*
 * loop.h - a single-input single-output open loop L for the stability
 * analyses (SADSAP, seed 001 §3.2; Kroeger Chapter VIII, eqs. 8.1-8.2):
 * a continuous rational or state-space part, optionally sampled at period
 * T with a zero-order, first-order or no hold, and a transport lag D (any fraction
 * or multiple of T), all exact (no Padé).
 *
 * Frequency response:
 *   continuous:  L(jw) = G(jw) e^{-jwD}
 *   sampled:     L(e^{jwT}) = the pulse transfer function of
 *                [ZOH] -> G(s) -> e^{-sD} -> sampler, computed exactly from
 *                the state-space form (modified z-transform for the
 *                fractional part of D).
 * The closed loop is L/(1 + L) with unity negative feedback; its stability
 * is decided from its poles (continuous: a rational G with D = 0; sampled:
 * the eigenvalues of the discrete closed-loop state matrix, delay states
 * included).
 */
#ifndef FS_LOOP_H
#define FS_LOOP_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"

typedef struct fs_loop fs_loop;

/* G(s) = num(s)/den(s), coefficients HIGHEST power first; deg num <= deg
 * den (proper).  Copied. */
fs_status fs_loop_create_tf(const double *num, int n_num, const double *den,
			    int n_den, fs_loop **out /* OUT */, fs_error *err);

/* G(s) = k prod(s - z_i) / prod(s - p_i); complex zeros and poles given as
 * (re, im) pairs, conjugates listed both. */
fs_status fs_loop_create_zpk(const double *zeros, int n_zeros,
			     const double *poles, int n_poles, double k,
			     fs_loop **out /* OUT */, fs_error *err);

/* G(s) = C (sI - A)^-1 B + D, A n x n row-major, B n x 1, C 1 x n. */
fs_status fs_loop_create_ss(int n, const double *A, const double *B,
			    const double *C, double D, fs_loop **out /* OUT */,
			    fs_error *err);

/* The hold between the sampler and G, with MATLAB's c2d conventions:
 *  - FS_HOLD_ZOH: zero-order hold, c2d(G, T, 'zoh');
 *  - FS_HOLD_FOH: triangle (first-order, non-causal) hold, c2d(G, T, 'foh'):
 *      H(z) = (z - 1)^2 / (T z) Z{G(s) / s^2}; whole-sample delays only;
 *  - FS_HOLD_IMPULSE: no hold, an impulse sampler scaled by T,
 *      c2d(G, T, 'impulse'): H(z) = T sum_k g(kT) z^-k, so that H follows
 *      G at low frequency (G strictly proper).
 * The values of false and true keep their old meaning (impulse, ZOH). */
typedef enum { FS_HOLD_IMPULSE = 0, FS_HOLD_ZOH = 1, FS_HOLD_FOH = 2,
	       FS_HOLD_COUNT } fs_hold;

/* "impulse", "zoh", "foh"; and the parse of them (false when unknown). */
const char *fs_hold_name(fs_hold h);
bool fs_hold_parse(const char *s, fs_hold *out /* OUT */);

/* Samples the loop at period ts_s (> 0) with hold h. */
fs_status fs_loop_set_sampling(fs_loop *l, double ts_s, fs_hold h,
			       fs_error *err);

/* The hold last set (ZOH for a continuous loop). */
fs_hold fs_loop_hold(const fs_loop *l);

/* Transport lag (s, >= 0). */
fs_status fs_loop_set_delay(fs_loop *l, double delay_s, fs_error *err);

/* Multiplies the loop by a gain k. */
fs_status fs_loop_set_gain(fs_loop *l, double k, fs_error *err);

/* The gain last set (1 for a new loop). */
double fs_loop_gain(const fs_loop *l);

bool fs_loop_is_sampled(const fs_loop *l);
double fs_loop_sample_period(const fs_loop *l); /* 0 if continuous */
double fs_loop_delay(const fs_loop *l);         /* transport lag, s */

/* L at angular frequency w (rad/s): re, im.  For a sampled loop w should be
 * within (0, pi/T]; the response is periodic beyond. */
void fs_loop_response(const fs_loop *l, double w, double *re /* OUT */,
		      double *im /* OUT */);

/* As fs_loop_response, and *noise (may be NULL): an estimate of the
 * rounding error of L there, from the magnitudes of the terms summed in
 * C x.  Where |L| is not well above it (a sampled loop of high relative
 * degree near pi/T), the phase of L is meaningless. */
void fs_loop_response_noise(const fs_loop *l, double w, double *re /* OUT */,
			    double *im /* OUT */, double *noise /* OUT */);

/* Closed-loop poles (s or z plane, as the loop is continuous or sampled)
 * into a newly allocated (re, im) array of *n_out pairs; free() it. */
fs_status fs_loop_closed_loop_poles(const fs_loop *l, double **poles /* OUT */,
				    size_t *n_out /* OUT */, fs_error *err);

/* The closed-loop characteristic polynomial of a sampled loop mapped to
 * the w plane by the bilinear z = (1 + w) / (1 - w), highest power first,
 * into coef[0..*deg] (max + 1 room): its right-half-plane roots are the
 * closed-loop poles outside the unit circle, so that a Routh array of it
 * (routh.h) decides the sampled loop's stability as Routh does the
 * continuous one's.  Built from the closed-loop poles (delay states
 * included); a pole at z = -1 maps to w = infinity and lowers the degree.
 * FS_ERR_INPUT for a continuous loop or a degree above max. */
fs_status fs_loop_bilinear_charpoly(const fs_loop *l, double *coef /* OUT */,
				    int max, int *deg /* OUT */, fs_error *err);

/* Open-loop poles (unstable ones matter for the Nyquist count). */
fs_status fs_loop_open_loop_poles(const fs_loop *l, double **poles /* OUT */,
				  size_t *n_out /* OUT */, fs_error *err);

/* Zeros of the continuous part G(s) (s plane, whether or not the loop is
 * sampled; the zeros of the pulse transfer function are not computed) into
 * a newly allocated (re, im) array of *n_out pairs; free() it (NULL when
 * there are none).  The frequency grids of margins.h are placed by them. */
fs_status fs_loop_zeros(const fs_loop *l, double **zeros /* OUT */,
			size_t *n_out /* OUT */, fs_error *err);

/* Zeros of the closed loop L / (1 + L) (those of L): in the s plane
 * (fs_loop_zeros) for a continuous loop, in the z plane (the invariant
 * zeros of the pulse transfer function, delay states included) for a
 * sampled one; a newly allocated (re, im) array of *n_out pairs, NULL
 * when there are none; free() it. */
fs_status fs_loop_closed_loop_zeros(const fs_loop *l, double **zeros /* OUT */,
				    size_t *n_out /* OUT */, fs_error *err);

/* The closed loop's response y(t) to a unit step of the reference (u = r
 * - y, unity negative feedback), from rest: a continuous loop at n
 * instants t_k = k t_end / (n - 1), exact over each step (the matrix
 * exponential of the closed loop); a sampled one at its samples t_k = k T
 * up to t_end (at most n).  *n_out values into t and y (callers' arrays
 * of n); fewer when y overflows (an unstable closed loop).  A continuous
 * loop with a transport lag is refused (a delay equation). */
fs_status fs_loop_closed_loop_step(const fs_loop *l, double t_end, size_t n,
				   double *t /* OUT */, double *y /* OUT */,
				   size_t *n_out /* OUT */, fs_error *err);

void fs_loop_free(fs_loop **l);

#endif
