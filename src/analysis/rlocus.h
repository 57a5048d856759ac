/*
 * rlocus.h - root locus of a loop (loop.h): the closed-loop poles of
 * K L / (1 + K L) for gains K on a grid, in the s plane for a continuous
 * loop or the z plane for a sampled one, and the gains where a branch
 * crosses into instability (Re s = 0, or |z| = 1), refined by bisection
 * (SADSAP, seed 001 §3.2: gain root locus).
 */
#ifndef FS_RLOCUS_H
#define FS_RLOCUS_H

#include <stdbool.h>
#include <stddef.h>

#include "analysis/loop.h"
#include "base/status.h"

typedef struct {
	double gain;
	double freq;       /* rad/s of the crossing pole (|Im s|, or arg z / T) */
	bool into_unstable;/* true: more unstable poles above this gain       */
} fs_rlocus_crossing;

typedef struct {
	size_t n_gains, n_poles; /* poles per gain                            */
	double *gains;           /* n_gains                                   */
	double *re, *im;         /* n_gains x n_poles, row per gain, sorted   */
	int *unstable;           /* unstable pole count per gain              */
	size_t n_cross;
	fs_rlocus_crossing *cross;
	bool sampled;
} fs_rlocus;

/* Root locus of l for n gains K log-spaced over [k_lo, k_hi] (0 < k_lo <
 * k_hi), each multiplying l's own gain, which is restored afterwards.
 * Crossings are refined to rel_tol in gain.  Release with fs_rlocus_clear. */
fs_status fs_rlocus_compute(fs_loop *l, double k_lo, double k_hi,
			    size_t n, double rel_tol, fs_rlocus *out /* OUT */,
			    fs_error *err);

/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void fs_rlocus_clear(fs_rlocus *r);

#endif
