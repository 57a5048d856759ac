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
 *               The burning mass: Phi and Gam are built at a few motor
 *               masses and interpolated linearly in w = 1/M_m at each
 *               sample's midpoint mass.  The node spacing is halved until,
 *               at the middle of every node interval, the interpolated
 *               Phi and Gam agree with a fresh discretisation there within
 *               mass_tol relative (infinity norm).  So every sample's
 *               transition is within mass_tol of the exact frozen-mass one
 *               (bound checked, not assumed), and the trajectory error
 *               from the mass update is at most
 *                   K * N_burn * mass_tol * max |y|
 *               over N_burn samples of burning, K = sup_k ||Phi^k|| (about
 *               1 for these damped systems); freezing the mass over one
 *               sample at its midpoint adds O(h^3 dw/dt) per sample.  No
 *               exponential is computed per step.  Sensor noise (a sum of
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
 *   3. the analog advances over [t_k, t_{k+1}] with F and Fi held (ZOH):
 *      x_c <- Phi x_c + Gam [F, Fi]  (exact for held inputs);
 *   4. x0_cmd = the analog's x0 at t_{k+1}: it depends on inputs up to t_k
 *      only, and holding it over [t_k, t_{k+1}] cancels the half-sample
 *      lag of the input hold to first order.
 */

typedef struct fs_computer fs_computer;

typedef struct {
	double x0_cmd;    /* command to hold until the next sample: the
			     analog's x0 at t_{k+1}, length                 */
	double x0;        /* the analog's x0 at t_k (the sample's time)     */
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

#endif
