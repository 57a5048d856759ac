/*
 * modes.h - eigenvalues of a mode's system (stand, flight, analog) frozen at
 * a time t: natural frequency, damping ratio and kind of every mode.  The
 * matrix is the exact Jacobian of system.h, so the modes are those of the
 * equations the simulation integrates.
 *
 * Kroeger's claim (Chapter VI, eqs. 6.50-6.66) is that a well-designed
 * stabilizer adds its own roots (-0.24177 a, -1.33675 a, -u ± i a/sqrt 3)
 * and leaves the vehicle's modes where they were: fs_modes_shift matches
 * the modes of two systems and reports the shift of each.
 */
#ifndef FS_MODES_H
#define FS_MODES_H

#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

typedef enum {
	FS_MODE_KIND_RIGID,       /* |lambda| ~ 0: neutral (drift) mode       */
	FS_MODE_KIND_REAL,        /* real, decaying or growing                */
	FS_MODE_KIND_OSCILLATORY  /* complex pair; listed once, im > 0        */
} fs_mode_kind;

typedef struct {
	double re, im;      /* eigenvalue, 1/s (im >= 0)                      */
	double freq_hz;     /* natural frequency |lambda| / 2 pi              */
	double zeta;        /* damping ratio -re / |lambda| (1 for real < 0);
			       NaN for a rigid mode, which has none          */
	fs_mode_kind kind;
	int multiplicity;   /* 2 for a listed complex pair                    */
} fs_mode_info;

typedef struct {
	size_t n;           /* modes listed                                   */
	fs_mode_info *mode; /* ascending natural frequency                    */
} fs_mode_list;

/* Modes of cfg's system in `mode` at time t_s (the motor mass of then).
 * Eigenvalues with |lambda| below rigid_rel times the largest |lambda| are
 * rigid (1e-6 suits double precision).  The list is
 * allocated; release it with fs_modes_clear. */
fs_status fs_modes_compute(const fs_config *cfg, fs_mode mode, double t_s,
			   double rigid_rel, fs_mode_list *out /* OUT */,
			   fs_error *err);

/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void fs_modes_clear(fs_mode_list *list);

const char *fs_mode_kind_name(fs_mode_kind k);

/* For each oscillatory mode of `ref` that has a counterpart in `other` (the
 * two are each other's nearest oscillatory mode in the complex plane):
 * shift_hz[i] = f_other − f_ref and shift_zeta[i] = zeta_other − zeta_ref;
 * NAN for a mode without counterpart (a stabilizer's own mode, say).
 * Arrays have ref->n entries. */
void fs_modes_shift(const fs_mode_list *ref, const fs_mode_list *other,
		    double *shift_hz /* OUT */, double *shift_zeta /* OUT */);

/* The characteristic polynomial det(sI − A) of the same frozen system,
 * coefficients highest power first into coef[0..n] (n = the modal
 * dimension, at most max_degree).  Formed from the eigenvalues, with those
 * below rigid_rel times the largest set to exactly zero, so that a neutral
 * (rigid) mode gives exactly zero low-order coefficients for Routh. */
fs_status fs_modes_charpoly(const fs_config *cfg, fs_mode mode, double t_s,
			    double rigid_rel, int max_degree,
			    double *coef /* OUT */, int *degree /* OUT */,
			    fs_error *err);

/* Undamped mode shapes of the free-free vehicle with the motor on its
 * flight link (FS_ASM_FLIGHT, motor mass M_m0): K phi = omega^2 M phi by
 * GSL's generalised symmetric eigensolver.  n = fs_model_dim(m,
 * FS_ASM_FLIGHT) (vehicle masses, then the motor); omega[k] ascending
 * (rad/s, the first the rigid mode, clamped at 0), shape k in
 * phi[k * n .. k * n + n - 1], normalised to phi^T M phi = 1 with its
 * largest entry positive.  The modal coordinate of positions x is
 * eta_k = phi_k^T M x; the elastic modes (k >= 1) are M-orthogonal to a
 * rigid translation.  omega and phi are the caller's (n and n * n). */
fs_status fs_modes_shapes(const fs_model *m, double *omega /* OUT */,
			  double *phi /* OUT */, fs_error *err);

#endif
