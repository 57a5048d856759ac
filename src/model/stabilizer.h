/*
 * stabilizer.h - the stabilizer-damper of Chapter VI (eqs. 6.50–6.73,
 * Figure 6-7) and the simple S_k/S_c stabilizer of Figure 6-5 (eq. 6.12).
 *
 * Design (S_k = 1.5, zeta = 1): with a^2 = K/M_s, b^2 = 1.5 K/M_vm and the
 * operating frequency Omega = a/sqrt(3) (eq. 6.67), the oscillatory roots of
 * the quartic 6.54 are forced to −u ± i a/sqrt(3); the remainder conditions
 * give the quintic 6.62, 9u^5 − 36u^4 + 48u^3 − 30u^2 + 14u − 2 = 0 (a = 1),
 * whose admissible root makes b^2 (eq. 6.61) positive.  Everything here is
 * derived by solving that quintic with GSL; nothing is copied.
 *
 * General design (any S_k > 1, zeta > 0): beta* maximises the dissipation
 * Im of eq. 6.42 (GSL Brent minimiser; 1/sqrt(3) for zeta = 1, eq. 6.50);
 * b^2 = S_k K/M_vm, C = 2 zeta M_s a, and the Figure 6-7 quartic (6.54
 * generalised)  (r^2 + 2 zeta a r + a^2)(r^2 + b^2) − a^2 b^2/S_k = 0  is
 * forced to have the roots −u ± i beta* a.  The quartic is linear in b^2,
 * so r = −u + i beta* a gives b^2 = −Q r^2/(Q − 1/S_k), Q = r^2 + 2 zeta a r
 * + a^2, and b^2 real is a quintic in u (6.62 for S_k = 1.5, zeta = 1).
 * Omega = beta* a generalises eq. 6.67.
 *
 * Energy-dissipation schemes (Figures 6-6 to 6-8, Tables C-1 to C-4): the
 * force per unit sinusoidal X_vm, Keff/K + i omega Ceff/K, against beta =
 * omega/omega_n with S_k and zeta as parameters (eqs. 6.37, 6.42, 6.48,
 * 6.49).
 */
#ifndef FS_STABILIZER_H
#define FS_STABILIZER_H

#include <stdbool.h>

#include "base/status.h"

typedef enum { FS_STAB_DAMPER, FS_STAB_SIMPLE } fs_stab_kind;

/* What a preset says about the stabilizer. */
typedef struct {
	fs_stab_kind kind;
	bool enabled;
	int attach;      /* vehicle mass index (x_in)                          */
	double omega;    /* damper: operating frequency Omega, rad/s           */
	double sk;       /* spring stability coefficient S_k                   */
	double zeta;     /* damper: damping ratio of M_s (1 in Kroeger)        */
	double mvm;      /* damper: M_vm for the design; 0 = vehicle + motor   */
	double sc;       /* simple: damping stability coefficient S_c          */
	double k_ref;    /* simple: K of eq. 6.12; 0 = the links touching the
			    mass, the motor's flight link included            */
	double c_ref;    /* simple: C of eq. 6.12; 0 = as k_ref               */
} fs_stab_spec;

/* The dimensionless design (units of a = sqrt(K/M_s)). */
typedef struct {
	double u_over_a;       /* 0.21074 (eq. 6.63)                          */
	double b2_over_a2;     /* 0.36625 (eq. 6.64)                          */
	double roots_re[4];    /* roots of 6.54 in units of a, ascending re   */
	double roots_im[4];
	double beta_star;      /* Omega/a: max dissipation of 6.42 (6.50)     */
	double sk, zeta;       /* the design's S_k and zeta                    */
} fs_stab_unit;

/* A damper designed for Omega and M_vm. */
typedef struct {
	fs_stab_unit unit;
	double omega;     /* rad/s                                            */
	double mvm;       /* mass                                             */
	double sk, zeta;
	double a;         /* Omega / beta* (sqrt(3) Omega, eq. 6.67), rad/s   */
	double k;         /* K = 0.73250 Omega^2 M_vm (eq. 6.70)              */
	double ms;        /* M_s = 0.24417 M_vm                               */
	double c;         /* dashpot C = 2 zeta M_s a  (C/M_s = 2 sqrt3 Omega)*/
	double fout_coef; /* S_k K = 1.09874 Omega^2 M_vm (eq. 6.69); F_out =
			     fout_coef x_in − k x_s                           */
} fs_stab_design;

/* Solves the quintic 6.62 and the quartic 6.54 (S_k = 1.5, zeta = 1;
 * beta_star = 1/sqrt(3), eq. 6.50).  Kept as the closed special case and
 * the cross-check of fs_stabilizer_unit_general.
 * Returns FS_ERR_SOLVER if GSL cannot find the admissible root. */
fs_status fs_stabilizer_unit(fs_stab_unit *out /* OUT */, fs_error *err);

/* The general dimensionless design for S_k > 1, zeta > 0 (finite): beta*
 * from fs_stabilizer_beta_star, then the admissible (u, b^2) that puts the
 * roots −u ± i beta* of the quartic (a = 1): u > 0, b^2 > 0 and the other
 * root pair stable; of several, one whose other pair is real (eq. 6.66: a
 * single oscillation) is preferred, then the fastest-decaying.  For S_k =
 * 1.5, zeta = 1 it agrees with fs_stabilizer_unit.  FS_ERR_INPUT for bad
 * sk/zeta (message names the field), FS_ERR_SOLVER if no admissible
 * solution exists; *out is unchanged on failure. */
fs_status fs_stabilizer_unit_general(double sk, double zeta,
				     fs_stab_unit *out /* OUT */, fs_error *err);

/* Designs the damper for omega (rad/s) and mvm, any S_k > 1, zeta > 0, by
 * fs_stabilizer_unit_general: a = omega/beta*, b^2 = b2_over_a2 a^2,
 * K = b^2 mvm/S_k, M_s = K/a^2, C = 2 zeta M_s a, fout_coef = S_k K.
 * FS_ERR_INPUT naming the field (stabilizer.omega, .mvm, .sk, .zeta) for bad
 * inputs; FS_ERR_SOLVER if no admissible design exists. */
fs_status fs_stabilizer_design(double omega, double mvm, double sk,
			       double zeta, fs_stab_design *out /* OUT */,
			       fs_error *err);

/* --- Energy-dissipation schemes (eqs. 6.37, 6.42, 6.48, 6.49) --------- */

typedef enum {
	FS_STAB_EQ_6_37, /* Figure 6-6: M_s on (S_k−1)K to ground + dashpot,
			    K to x_vm; beta = omega/omega_ns (Table C-1)      */
	FS_STAB_EQ_6_42, /* Figure 6-7: M_s on K to x_vm, dashpot to ground,
			    (S_k−1)K from x_vm to ground (Table C-2)          */
	FS_STAB_EQ_6_48, /* Figure 6-8: Figure 6-7 with M_s = 0; zeta = zeta*,
			    beta = omega/omega_n* (Table C-3)                 */
	FS_STAB_EQ_6_49, /* Figure 6-6 with M_s = 0 (Table C-4)               */
	FS_STAB_N_SCHEMES
} fs_stab_scheme;

/* "6.37", "6.42", "6.48", "6.49" (an "eq." prefix is accepted) into *out.
 * FS_ERR_INPUT with a message listing the valid names otherwise. */
fs_status fs_stab_scheme_parse(const char *name, fs_stab_scheme *out /* OUT */,
			       fs_error *err);

/* "6.37" etc.; "?" for an invalid value. */
const char *fs_stab_scheme_name(fs_stab_scheme scheme);

/* Keff/K (*re) and omega Ceff/K (*im) of a scheme at beta >= 0 for S_k and
 * zeta (zeta >= 0; S_k any finite value, the tables use 1 to 3).  With
 * D = 1 − beta^2 + 2i zeta beta:
 *   6.37: (S_k − beta^2 − 1 + 2i zeta beta) / (S_k − beta^2 + 2i zeta beta)
 *   6.42: S_k − 1/D
 *   6.48: S_k − 1/(1 + 2i zeta beta)
 *   6.49: (S_k − 1 + 2i zeta beta) / (S_k + 2i zeta beta)
 * (evaluated as c − 1/den, eqs. 6.34, 6.40, 6.47, which keeps the small
 * imaginary part accurate up to the tables' beta = 6000).
 * FS_ERR_INPUT for an invalid scheme, non-finite or negative inputs, and
 * FS_ERR_RANGE at a pole (6.37 at zeta beta = 0 and beta^2 = S_k, 6.49 at
 * S_k = 0 and zeta beta = 0); *re, *im unchanged on failure. */
fs_status fs_stabilizer_scheme(fs_stab_scheme scheme, double sk, double zeta,
			       double beta, double *re /* OUT */,
			       double *im /* OUT */, fs_error *err);

/* The frequency ratio beta* of maximum dissipation of eq. 6.42 (the maximum
 * of its imaginary part; it does not depend on S_k) for zeta > 0: a grid
 * scan brackets the single maximum, gsl_min_fminimizer_brent locates it,
 * and a Brent root of d(Im)/d(beta) polishes it to machine precision.
 * FS_ERR_INPUT for bad sk/zeta, FS_ERR_SOLVER if GSL fails. */
fs_status fs_stabilizer_beta_star(double sk, double zeta,
				  double *beta_star /* OUT */, fs_error *err);

/* The four roots (units of a, ascending real part) of the Figure 6-7
 * quartic (r^2 + 2 zeta r + 1)(r^2 + B) − B/S_k = 0, B = b2_over_a2. */
fs_status fs_stabilizer_quartic_roots(double sk, double zeta,
				      double b2_over_a2,
				      double re[4] /* OUT */,
				      double im[4] /* OUT */, fs_error *err);

/* Decay rate of the stabilizer for b2_over_a2 (Figure 6-18): min over the
 * quartic's roots of −Re r, in units of a (> 0 when stable).
 * FS_ERR_INPUT for bad parameters (sk, zeta > 0, b2_over_a2 > 0). */
fs_status fs_stabilizer_decay_rate(double sk, double zeta, double b2_over_a2,
				   double *rate /* OUT */, fs_error *err);

/* The b^2/a^2 in [b2_lo, b2_hi] with the fastest decay (Figure 6-18's sweep
 * of the coefficient of a^2 in eq. 6.64): n_grid >= 3 evenly spaced values,
 * then a GSL Brent refinement between the best one's neighbours.
 * FS_ERR_INPUT for bad arguments, FS_ERR_SOLVER if GSL fails. */
fs_status fs_stabilizer_fastest_decay(double sk, double zeta, double b2_lo,
				      double b2_hi, int n_grid,
				      double *b2_best /* OUT */,
				      double *rate_best /* OUT */,
				      fs_error *err);

/* Defaults: damper, enabled, attach unset (-1), Omega 20 rad/s, S_k 1.5,
 * zeta 1, S_c 1. */
void fs_stab_spec_default(fs_stab_spec *s);

#endif
