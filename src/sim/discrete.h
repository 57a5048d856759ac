/*
 * discrete.h - exact fixed-rate discretisation of the stand, flight and
 * analog equations (system.h), for offline runs and for the live computer.
 *
 * The stepper of the whole system (expm.h, Van Loan's block exponential
 * with a polynomial hold of the input):
 *
 *  fs_dstep     the whole system of a mode, one output sample per step:
 *               y_{k+1} = Phi(M_m) y_k + sum_j Gam_j(M_m) c_j, with the
 *               thrust taken as the polynomial it is between breakpoints
 *               (shapes and linear tables: degree 1, Steffen tables:
 *               degree 3), so the step is exact for it.  A breakpoint
 *               inside a sample adds the response to the jump of the
 *               polynomial from the breakpoint to the sample's end (one
 *               exponential per such breakpoint, made when the stepper is
 *               built), so it is exact off the grid too.
 *
 *               When that would take more than FS_DSTEP_NODE_BUDGET mass
 *               nodes (long samples: Phi then varies fast with the mass)
 *               each output sample is made of 2, 4, ... internal steps.
 *
 *               The burning mass: Phi and Gam are built at a few motor
 *               masses and interpolated linearly in w = 1/M_m at each
 *               step's midpoint mass (the thrust enters as separate b0,
 *               b1 w, b2 g columns with exact weights, so Gam depends on
 *               the mass only through A).  The node values come from a
 *               Chebyshev interpolant in w of a few exact discretisations
 *               (itself checked against exact ones), and the node spacing
 *               is set so that at the middle of every node interval, where
 *               linear interpolation errs most, the interpolated Phi and
 *               Gam agree with the exact ones within
 *                   tol_step = mass_tol / N_burn
 *               relative (infinity norm), N_burn the steps during which
 *               the mass changes.  The error of each step's transition is
 *               then at most tol_step (checked, not assumed), and the
 *               trajectory error from the mass update at most
 *                   K * N_burn * tol_step * max |y| = K * mass_tol * max |y|,
 *               K = sup_k ||Phi^k|| (about 1 for these damped systems);
 *               freezing the mass over one step at its midpoint adds
 *               O(h^3 dw/dt) per step.  No exponential is computed per
 *               step.  Sensor noise (a sum of
 *               sinusoids, system.h) enters with a first-order hold: error
 *               at most h^2/8 max|n''| per unit of its input column.
 *
 *  (the computer side of live mode, fs_computer, is in computer.h; a
 *  stand run with its computer sampled steps fs_dstep with the held
 *  computer folded into the state, or a model computer called each
 *  sample: fs_dstep_opts.computer.)
 */
#ifndef FS_DISCRETE_H
#define FS_DISCRETE_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "base/status.h"
#include "sim/system.h"
#include "sim/computer.h"

/* ---- the whole system (offline runs) ------------------------------------ */

/* Default bound on the trajectory error from the burning-mass update,
 * relative to max |y| (run.mass_tol); see the file comment. */
#define FS_DSTEP_MASS_TOL 1e-5
/* Largest number of mass nodes the refinement may make. */
#define FS_DSTEP_MAX_NODES 4096

typedef struct {
	double mass_tol;        /* see the file comment; 0 = the default     */
	/* stand only: the computer sampled at h as fs_computer runs it (ZOH
	   of F and Fi measured at t_k, the analog's x0 of t_k held as the
	   command until t_{k+1}) instead of the continuous analog.  The
	   outputs at t_k are the instruments' view before the new command:
	   x0 is then the actuator's position (the command of t_{k-1}) */
	bool sampled_computer;
	/* with sampled_computer: NULL steps the held computer folded into
	   the state (the analog fed by F and Fi held); else this computer
	   (not owned; reset with the stepper) is called at every t_k with
	   the instruments' F and xdd_m and its command is held to t_{k+1},
	   the analog's states showing its own.  The computer's transport
	   delay (fs_computer_set_delay, d samples) is the stand's too: the
	   command of t_k acts over [t_{k+d}, t_{k+d+1}], the commands before
	   t_0 at rest (0) */
	fs_computer *computer;
	/* with sampled_computer and no computer: the command is the caller's,
	   one per sample (fs_dstep_advance_held); the analog's states stay as
	   they are.  This is the sim rig's stand (live/rig_sim.c): the same
	   matrices and the same step as an offline run's, so that live on
	   the sim rig and offline agree to rounding */
	bool command_input;
} fs_dstep_opts;

typedef struct {
	int mass_nodes;          /* discretisations at distinct masses       */
	double mass_err;         /* largest checked per-step transition error */
	double step_tol;         /* its bound, mass_tol / N_burn              */
	int off_grid;            /* breakpoints or knots inside a sample     */
	long expms;              /* matrix exponentials computed in all      */
	long steps;              /* internal steps                           */
	int sub;                 /* internal steps per output sample          */
} fs_dstep_stats;

typedef struct fs_dstep fs_dstep;

/* Discretises sys (which must outlive the stepper) at period h_s over
 * [0, duration_s]: the mass nodes and the off-grid breakpoint corrections
 * are all made here.  On failure *out is NULL. */
fs_status fs_dstep_create(const fs_system *sys, double h_s, double duration_s,
			  const fs_dstep_opts *opts, fs_dstep **out /* OUT */,
			  fs_error *err);

/* Restarts at t = 0 from y0 (fs_system_dim values). */
void fs_dstep_reset(fs_dstep *d, const double *y0);

/* Advances one sample, t_k -> t_{k+1} = (k + 1) h, and writes y(t_{k+1}). */
fs_status fs_dstep_advance(fs_dstep *d, double *y /* OUT */, fs_error *err);

/* With opts.command_input: one sample with the actuator command u held
 * over it, t_k -> t_{k+1}, y(t_{k+1}) into y (the instruments' view: an
 * ideal actuator's x0 is u). */
void fs_dstep_advance_held(fs_dstep *d, double u, double *y /* OUT */);

/* With opts.command_input: one period of the stand before ignition, the
 * command u held, no thrust, the motor full (its mass at t = 0: one more
 * exact discretisation, made at create); the stepper's time does not
 * move (fs_dstep_reset starts the firing from the state then). */
void fs_dstep_advance_rest(fs_dstep *d, double u, double *y /* OUT */);

void fs_dstep_get_stats(const fs_dstep *d, fs_dstep_stats *st /* OUT */);

void fs_dstep_free(fs_dstep **d);

#endif
