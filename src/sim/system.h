/*
 * system.h - the equations of one mode (stand, flight, analog) as a linear
 * time-varying system
 *
 *     y' = (A0 + w A1 + g A2 + h A3) y + T(t) (b0 + w b1 + g b2 + h b3),
 *     w = 1 / M_m(t),   g = 1 / (M_v + M_m(t)),   h = 1 / (M_v + M^_m(t)),
 *
 * assembled once from the model, the reference (e, f) and the stabilizer.
 * The motor mass M_m(t) follows the impulse of the thrust curve (eq. 7.14),
 * so the only time dependence is through T(t) and M_m(t).  The right-hand
 * side and the exact Jacobian have CVODE's callback shape, so the same
 * system serves CVODE (offline), the fixed-step live stepper and the
 * analyses (A at a frozen time).
 *
 * Stand (docs/design.md §4.2, Table 7-1), state [x_m, v_m, q_1..q_n, p_1..p_n, x0,
 * (x_s, v_s)]:
 *   M_m x_m'' = T − F,                 F = K_om (x_m − x0)
 *   K_aO (x0 − q_a) + C_aO (x0' − q_a') = F                (point O)
 *   M_i q_i'' + (C q' + K q)_i = −M_i x_r'' + [i = a] F − [i = s] F_out
 *   x_r'' = e (F + f M_m x_m'') / M_v = e ((1 − f) F + f T) / M_v  (6.9, B.2)
 * Compensated (reference.compensation dalembert, docs/fidelity.md): with
 * h = 1 / (M_v + M^_m(t)), M^_m = f (1 + mass_error) M_m, T_ind = F_meas + Fi
 * and L = M^_m x_r'':
 *   x_r'' = e h T_ind,  attach load F_meas − L,
 *   K_aO (x0 − q_a) + C_aO (x0' − q_a') = F_meas − (1 + K_aO/K_om) L
 * (a fourth term h(t) (A3 y + b3 T) in the system below).
 * Analog (eq. B.1), state [x_m, v_m, q, p, (x_s, v_s)]: motor in the analog
 * on its flight link, reference x_g'' = e T / (M_v + M_m).
 * Flight (§4.9), state [x_m, v_m, q, p, x_g, v_g]: free flight, no
 * stabilizer, integrated relative to the rigid-body path x_g'' = T/(M_v+M_m)
 * (x_g and v_g are the last two states, decoupled from the rest); the
 * vibratory channels are q − q_cm and the _abs channels q + x_g.
 */
#ifndef FS_SYSTEM_H
#define FS_SYSTEM_H

#include <stddef.h>

#include "model/config.h"
#include "base/status.h"
#include "model/thrust.h"

typedef struct fs_system fs_system;

/* Builds the system of cfg in mode.  cfg must have passed fs_model_finish
 * and fs_config_validate.  The thrust curve is built from cfg->thrust. */
fs_status fs_system_create(const fs_config *cfg, fs_mode mode,
			   fs_system **out /* OUT */, fs_error *err);

void fs_system_free(fs_system **sys);

int fs_system_dim(const fs_system *sys);
/* The leading states that carry the dynamics (all but flight's x_g, v_g):
 * the modes are the eigenvalues of that leading block of the Jacobian. */
int fs_system_modal_dim(const fs_system *sys);
fs_mode fs_system_mode(const fs_system *sys);
const fs_thrust *fs_system_thrust(const fs_system *sys);

/* Motor mass at t. */
double fs_system_motor_mass(const fs_system *sys, double t);

/* CVODE-shaped right-hand side; user_data is the fs_system.  Returns 0. */
int fs_system_rhs(double t, const double *y, double *ydot, void *user_data);

/* Segment callback for fs_integ (integrate.h): between breakpoints t_lo and
 * t_hi the thrust is evaluated as that segment's one-sided limit. */
void fs_system_segment(double t_lo, double t_hi, void *user_data);

/* The exact Jacobian A(t), row-major n x n.  Returns 0. */
int fs_system_jacobian(double t, double *J /* OUT */, void *user_data);

/* Initial state (all zero: the stand at rest before ignition). */
void fs_system_initial_state(const fs_system *sys, double *y0 /* OUT */);

/* Output channels: t, T, F, T_ind, x0, x_m, xdd_m, x_<mass>..., x_s,
 * xdd_r, x0_act with a second-order actuator, F_rb (the motor's rigid-body
 * load M^_m x_r'' the compensated analog applies) with
 * reference.compensation dalembert, and in flight mode also x_m_abs,
 * x_<mass>_abs. */
int fs_system_n_channels(const fs_system *sys);
const char *fs_system_channel_name(const fs_system *sys, int i);
const char *fs_system_channel_unit(const fs_system *sys, int i);
/* Index of a channel by name, or -1. */
int fs_system_channel_index(const fs_system *sys, const char *name);

/* Evaluates every channel at (t, y) into out[n_channels]. */
void fs_system_outputs(const fs_system *sys, double t, const double *y,
		       double *out /* OUT */);

/* Index of a named state in y ("x_m", "v_m", "x0", "x_s", "v_s", "q_<mass>",
 * "p_<mass>"), or -1 when the mode has no such state. */
int fs_system_state_index(const fs_system *sys, const char *name);

/* The stand's loop broken at the actuator command (Chapter VIII, Figures
 * 8-1 to 8-3): x' = A x + B u, y = C x, with u the actuator command seen by
 * the servo (x0 actual for an ideal actuator) and y the command x0 the
 * analog computes.  Closing u = y gives back the stand's Jacobian, so the
 * loop gain for unity negative feedback is L(s) = −C (sI − A)^-1 B.  A is
 * n x n row-major (n = fs_system_dim), B and C have n entries; frozen at
 * time t (motor mass of then).  FS_ERR_INPUT outside stand mode. */
fs_status fs_system_open_loop(const fs_system *sys, double t, double *A /* OUT */,
			      double *B /* OUT */, double *C /* OUT */,
			      fs_error *err);

/* ---- discrete-time views (discrete.h) ------------------------------ */

/* The forcing as inputs: y' = A(M_m) y + B(M_m) u(t), u = [T] or, with
 * sensor imperfections, [T, 1, M_m, n_F, M_m n_a] (FS_SYSTEM_MAX_INPUTS). */
#define FS_SYSTEM_MAX_INPUTS 5
int fs_system_n_inputs(const fs_system *sys);

/* A (n x n) and B (n x n_inputs), row-major, at motor mass mm: the
 * Jacobian and the input matrix with the mass frozen. */
void fs_system_coeffs(const fs_system *sys, double mm, double *A /* OUT */,
		      double *B /* OUT */);

/* The thrust's input vector split by mass weight: column 0 of B is
 * b0 + b1 / M_m + b2 / (M_v + M_m) + b3 h (n values each). */
void fs_system_thrust_vectors(const fs_system *sys, double *b0 /* OUT */,
			      double *b1 /* OUT */, double *b2 /* OUT */,
			      double *b3 /* OUT */);
/* h = 1 / (M_v + M^_m) at motor mass mm: the weight of the compensation's
 * terms (b3, A3; docs/fidelity.md), M^_m = f (1 + mass_error) M_m. */
double fs_system_comp_weight(const fs_system *sys, double mm);
double fs_system_vehicle_mass(const fs_system *sys); /* M_v */

/* u(t) (n_inputs), the thrust right-continuous at a jump. */
void fs_system_inputs(const fs_system *sys, double t, double *u /* OUT */);

/* The vehicle analog of the stand alone, as the computer runs it (docs/design.md
 * §6.3): x_c' = A x_c + B [F_meas, Fi], with Fi = f M_est xdd_m_meas the
 * inertial-force estimate; states are the stand's q, p, x0 and (x_s, v_s),
 * state[i] their index in the stand state.  Every analog row sees the
 * forces only through B (eqs. 6.9, B.2 in the p rows, the point-O
 * equation in the x0 row). */
#define FS_ANALOG_MAX (2 * FS_MAX_MASSES + 3)
typedef struct {
	int n;
	int state[FS_ANALOG_MAX];
	int ix0;          /* x0 among the analog states                      */
	double *A;        /* caller's array of fs_system_dim^2: n x n        */
	double *B;        /* caller's array of 2 fs_system_dim: n x 2,
			     columns F_meas, Fi                              */
	double *Bh;       /* NULL, or the caller's array like B: the part of
			     the input weighted by h = 1 / (M_v + M^_m) (the
			     compensation's; B + h Bh is the input matrix).
			     NULL refuses a compensated stand              */
	double e, f, mv;  /* reference parameters, vehicle mass M_v          */
} fs_analog;

/* What the analog is fed at (t, y): F_meas = sf F + bias + n_F(t) and
 * Fi = f M_est a_meas (system.c, measured_forces), F from y's actual x0. */
void fs_system_measured(const fs_system *sys, double t, const double *y,
			double *F_meas /* OUT */, double *Fi /* OUT */);

/* The same instruments as a live computer reads them: F_meas as above and
 * xdd_m_meas = (1 + accel_scale) (T - F) / M_m + accel_bias + n_a(t). */
void fs_system_measured_xdd(const fs_system *sys, double t, const double *y,
			    double *F_meas /* OUT */, double *xdd_m /* OUT */);

/* Fills an (A and B set by the caller) from a stand-mode system;
 * FS_ERR_INPUT in other modes. */
fs_status fs_system_analog(const fs_system *sys, fs_analog *an /* OUT */,
			   fs_error *err);

#endif
