/*
 * discrete.h - exact fixed-rate discretisation of the stand, flight and
 * analog equations (system.h), for offline runs and for the live computer.
 *
 * Two steppers share the discretisation (expm.h, Van Loan's block
 * exponential with a polynomial hold of the input):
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
 *  fs_computer  the computer side of the stand alone (DESIGN §6.3): the
 *               vehicle analog with stabilizer and reference, inputs the
 *               measured strut force F and motor acceleration xdd_m,
 *               output the x0 command, zero-order hold of the inputs,
 *               stepped one sample at a time with no allocation, no system
 *               call and no lock after create.
 */
#ifndef FS_DISCRETE_H
#define FS_DISCRETE_H

#include <stdbool.h>
#include <stddef.h>

#include "config.h"
#include "status.h"
#include "system.h"

/* ---- the computer side (live mode) -------------------------------------
 *
 * Sample k (time t_k = k h) of the real-time loop:
 *   1. M_est_k = (1 + sensors.mass_error) (M_m0 - I_k / (I_sp g))     (eq. 7.14)
 *      with I_k the trapezoid integral of T_ind up to t_k (solved with
 *      this sample's T_ind, which itself uses M_est_k: a closed form);
 *      with motor.burn_rate or motor.propellant the burnt mass is the
 *      propellant mass times I_k over the curve's total impulse;
 *   2. Fi = f M_est xdd_m,  T_ind = F + Fi (eq. B.26),
 *      xdd_r = e (F + Fi) / M_v (eqs. 6.9, B.2);
 *   3. x0_cmd = the analog's x0 at t_k, to hold until t_{k+1}: the
 *      standard zero-order-hold loop that the sampled-data analysis of
 *      analysis/standloop.c (`margins --preset P --ts T --zoh`) describes;
 *   4. the analog advances over [t_k, t_{k+1}] with F and Fi held (ZOH):
 *      x_c <- Phi x_c + Gam [F, Fi]  (exact for held inputs).
 * Holding the predicted x0(t_{k+1}) instead (it too depends on inputs up
 * to t_k only) was tried and rejected: its phase lead destabilises the
 * Figure 7-15 stand at 10 kHz (x0 grows past 16 in within 3 s), while this
 * loop is stable, as the margins analysis says (delay margin 1.07 samples).
 */

typedef struct fs_computer fs_computer;

typedef struct {
	double x0_cmd;    /* command to hold until the next sample, length:
			     the analog's x0 at t_k (step 3)                */
	double x0;        /* the analog's x0 at t_k (the same value today;
			     a command filter or latency compensation would
			     make them differ)                              */
	double T_ind;     /* indicated thrust F + f M_est xdd_m, force      */
	double xdd_r;     /* reference acceleration e (F + Fi) / M_v        */
	double mass_est;  /* M_est used at this sample, mass                */
	double impulse;   /* I_k, the integral of T_ind to t_k, force*s     */
} fs_computer_out;

/* Builds the computer side of cfg's stand (cfg checked by
 * fs_config_validate; run.mode is ignored: it is always the stand's
 * analog) at sample period h_s > 0.  Allocates everything it will ever
 * use; the state starts at rest (fs_computer_reset).  On failure *out is
 * NULL and err says why. */
fs_status fs_computer_create(const fs_config *cfg, double h_s,
			     fs_computer **out /* OUT */, fs_error *err);

/* Back to rest: analog states zero, impulse zero, sample counter 0.
 * Real-time safe. */
void fs_computer_reset(fs_computer *c);

/* One sample: F_meas (force, positive in compression) and xdd_m_meas
 * (acceleration, positive in the thrust direction) measured at t_k; fills
 * out and advances to t_{k+1}.  Real-time safe: no allocation, no system
 * call, no lock, bounded time (O(n^2), n = fs_computer_dim).  Returns
 * FS_ERR_INPUT and changes nothing (out untouched) when an input is not
 * finite; FS_OK otherwise.  Not thread-safe on one object: one thread
 * steps it. */
fs_status fs_computer_step(fs_computer *c, double F_meas, double xdd_m_meas,
			   fs_computer_out *out /* OUT */);

int fs_computer_dim(const fs_computer *c);      /* analog states n    */
double fs_computer_period(const fs_computer *c); /* h, s               */
long fs_computer_samples(const fs_computer *c); /* steps since reset  */
/* The analog state at the current time, n values (read-only view). */
const double *fs_computer_state(const fs_computer *c);
/* Bytes the object holds (struct and its one block); constant after
 * create: the no-allocation design checked by the tests. */
size_t fs_computer_footprint(const fs_computer *c);

void fs_computer_free(fs_computer **c);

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

void fs_dstep_get_stats(const fs_dstep *d, fs_dstep_stats *st /* OUT */);

void fs_dstep_free(fs_dstep **d);

#endif
