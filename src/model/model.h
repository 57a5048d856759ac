/*
 * model.h - the lumped vehicle model: masses, springs and dashpots, the motor
 * and the stand's strut, and the assembly of M, C, K by Kroeger's
 * bookkeeping rule (Appendix A): the diagonal is the sum of the coefficients
 * touching mass i, the off-diagonal (i, j) is −K_ij (−C_ij).
 *
 * The analog link O–attach (Chapter VII, eq. 7.7) is chosen so that in series
 * with the physical strut K_om it equals the vehicle's own motor link K_am:
 *     1/K_aO = 1/K_am − 1/K_om,     C_aO = C_am (K_aO / K_am)^2.
 * A model may state either link; the other is derived (fs_model_finish).
 */
#ifndef FS_MODEL_H
#define FS_MODEL_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"
#include "model/thrust.h"

#define FS_MAX_MASSES 64
#define FS_MAX_LINKS 128
#define FS_GROUND (-1)

#include "base/units.h" /* fs_units, FS_G_IN_PER_S2, FS_G_M_PER_S2 */

typedef struct {
	char name[FS_NAME_MAX];
	double m; /* mass: lbf*s^2/in or kg */
} fs_mass;

typedef struct {
	int a, b;  /* mass indices; b may be FS_GROUND                */
	double k;  /* spring rate: lbf/in or N/m                      */
	double c;  /* dashpot: lbf*s/in or N*s/m                      */
} fs_link;

typedef struct {
	fs_units units;
	double g; /* gravity for weights and I_sp, length/s^2 */

	int n_masses;
	fs_mass masses[FS_MAX_MASSES];
	int n_links;
	fs_link links[FS_MAX_LINKS];
	int attach; /* vehicle mass that carries the motor */

	/* motor: initial mass and depletion (kind, isp, burn_rate, m_prop) */
	fs_deplete motor;
	/* flight link motor–attach; 0 = derive from the analog link */
	double motor_link_k, motor_link_c;
	/* strut: transducer in series with actuator fluid, or strut_k given */
	double transducer_k, actuator_k;
	double strut_k; /* K_om; 0 = derive from transducer and actuator */
	/* analog link O–attach; 0 = derive from the flight link (eq. 7.7) */
	double analog_k, analog_c;

	/* Derived by fs_model_finish from the given values above (recomputed
	 * on every call, so a changed input is always followed): */
	double kom;      /* strut K_om                                   */
	double kam, cam; /* flight link motor–attach                     */
	double kao, cao; /* analog link O–attach (K_5O, C_5O of Table 7-1) */
} fs_model;

/* Empty model in lbf-in-s units. */
void fs_model_init(fs_model *m);

/* Index of the mass named name, or -1. */
int fs_model_find_mass(const fs_model *m, const char *name);

/* Derives K_om from the strut parts and the missing one of the flight and
 * analog links (eq. 7.7), then validates the whole model: positive finite
 * masses and stiffnesses, non-negative dashpots, links between existing
 * distinct masses, no analog link stiffer than possible (K_am < K_om).
 * On failure err names the field and what would be right. */
fs_status fs_model_finish(fs_model *m, fs_error *err);

/* How the vehicle's masses hang together through its links: pieces are
 * the connected groups (links to ground do not join), piece[i] the group
 * of mass i (0 = the group of mass 0), n_ground the links to ground.  A
 * vehicle in flight should be one piece with no ground link. */
typedef struct {
	int n_pieces;
	int piece[FS_MAX_MASSES];
	int n_ground;
} fs_connectivity;

void fs_model_connectivity(const fs_model *m, fs_connectivity *out /* OUT */);

/* One line for a person: "one piece, free", "2 pieces: M1 M2 | M3 M4",
 * "one piece, tied to ground by 1 link"; into buf (capacity n). */
void fs_model_connectivity_text(const fs_model *m, const fs_connectivity *c,
				char *buf, size_t n);

/* Sum of the vehicle masses M_v (motor excluded). */
double fs_model_vehicle_mass(const fs_model *m);

typedef enum {
	FS_ASM_VEHICLE, /* n x n: vehicle links only (free-free if no ground)  */
	FS_ASM_STAND,   /* n x n: plus the analog link to point O on attach's
			   diagonal (x0 treated as an input, Table 7-1)       */
	FS_ASM_FLIGHT   /* (n+1) x (n+1): vehicle plus motor (last index) on
			   its flight link, motor mass M_m0                   */
} fs_assembly;

/* Dimension of the assembled matrices for kind. */
int fs_model_dim(const fs_model *m, fs_assembly kind);

/* Assembles row-major M (diagonal), C and K of dimension fs_model_dim; any
 * of the OUT arrays may be NULL. */
void fs_model_assemble(const fs_model *m, fs_assembly kind,
		       double *M /* OUT */, double *C /* OUT */,
		       double *K /* OUT */);

#endif
