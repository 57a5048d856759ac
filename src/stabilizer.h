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
 */
#ifndef FS_STABILIZER_H
#define FS_STABILIZER_H

#include <stdbool.h>

#include "status.h"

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
} fs_stab_unit;

/* A damper designed for Omega and M_vm. */
typedef struct {
	fs_stab_unit unit;
	double omega;     /* rad/s                                            */
	double mvm;       /* mass                                             */
	double sk, zeta;
	double a;         /* sqrt(3) Omega, rad/s                             */
	double k;         /* K = 0.73250 Omega^2 M_vm (eq. 6.70)              */
	double ms;        /* M_s = 0.24417 M_vm                               */
	double c;         /* dashpot C = 2 zeta M_s a  (C/M_s = 2 sqrt3 Omega)*/
	double fout_coef; /* S_k K = 1.09874 Omega^2 M_vm (eq. 6.69)          */
} fs_stab_design;

/* Solves the quintic 6.62 and the quartic 6.54 (S_k = 1.5, zeta = 1).
 * Returns FS_ERR_SOLVER if GSL cannot find the admissible root. */
fs_status fs_stabilizer_unit(fs_stab_unit *out /* OUT */, fs_error *err);

/* Designs the damper for omega (rad/s) and mvm.  Only S_k = 1.5, zeta = 1
 * (Kroeger's choice, eq. 6.42) is designed here; other values give
 * FS_ERR_INPUT naming the field. */
fs_status fs_stabilizer_design(double omega, double mvm, double sk,
			       double zeta, fs_stab_design *out /* OUT */,
			       fs_error *err);

/* Defaults: damper, enabled, attach unset (-1), Omega 20 rad/s, S_k 1.5,
 * zeta 1, S_c 1. */
void fs_stab_spec_default(fs_stab_spec *s);

#endif
