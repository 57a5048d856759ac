/*
 * computer.h - the computer side of the stand: what the real-time computer
 * of live mode (and an offline run with run.computer: sampled) runs every
 * sample period h.  Inputs: the measured strut force F and motor
 * acceleration xdd_m at t_k; output: the actuator command held over
 * [t_k, t_{k+1}].  Two computers (live.computer, docs/live.md "The
 * computer"):
 *
 *  held   the vehicle analog (stabilizer, reference) stepped exactly with
 *         F and Fi = f M_est xdd_m held over the period; the command is
 *         the analog's x0 at t_k.  The command's own effect on F inside
 *         the period (dF = -K_om du at t_k) is missed: a lag in the force
 *         path that takes damping from the 49 Hz mode of Figure 7-15.
 *
 *  model  the analog together with a model of the motor on the strut
 *         (K_om, the burning-mass estimate M_est(t), the thrust estimate
 *         T = F + M_est xdd_m with its slope), integrated exactly over the
 *         period with the command held (expm.h); re-anchored each sample
 *         (x_m = F / K_om + actuator position); predicted through the
 *         commands already in the transport delay; the command is the one
 *         whose hold makes the period's mean actuator position equal the
 *         analog's mean x0 over that period.  With a second-order
 *         actuator (the preset's actuator:) the model carries it too
 *         (x_a, v_a, re-anchored on the measured position,
 *         fs_computer_step_lvdt) and the command is the servo's inverse
 *         on the analog's x0: the period's mean of
 *         x0 + (2 zeta / wn) x0' + x0'' / wn^2 (docs/live.md, "The servo in
 *         the computer").  K_om is live.kom when set (flightstand
 *         identify), else the strut's.
 *
 * After create, reset, set-up and step allocate nothing, make no system
 * call and take no lock; step costs O(n^2) (model: O((1 + d) n^2), d the
 * delay in samples).
 */
#ifndef FS_COMPUTER_H
#define FS_COMPUTER_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

/* Longest transport delay the model computer predicts through, samples
 * (live.delay_samples' range). */
#define FS_COMPUTER_MAX_DELAY 64

/* ---- the computer side (live mode) -------------------------------------
 *
 * Sample k (time t_k = k h) of the real-time loop, both computers:
 *   1. M_est_k = (1 + sensors.mass_error) (M_m0 - I_k / (I_sp g))     (eq. 7.14)
 *      with I_k the trapezoid integral of T_ind up to t_k (solved with
 *      this sample's T_ind, which itself uses M_est_k: a closed form);
 *      with motor.burn_rate or motor.propellant the burnt mass is the
 *      propellant mass times I_k over the curve's total impulse;
 *   2. Fi = f M_est xdd_m,  T_ind = F + Fi (eq. B.26),
 *      xdd_r = e (F + Fi) / M_v (eqs. 6.9, B.2);
 * held:
 *   3. x0_cmd = the analog's x0 at t_k, to hold until t_{k+1}: the
 *      standard zero-order-hold loop that the sampled-data analysis of
 *      analysis/standloop.c (`margins --preset P --ts T --zoh`) describes;
 *   4. the analog advances over [t_k, t_{k+1}] with F and Fi held (ZOH):
 *      x_c <- Phi x_c + Gam [F, Fi]  (exact for held inputs).
 * model (docs/live.md, "The model computer"):
 *   3. re-anchor: x_m = F / K_om + x_a(t_k), x_a the command that acted
 *      over the period that ends now;
 *   4. the thrust over the coming periods T(s) = T_k + (T_k - T_{k-1}) s / h,
 *      T_k = F + M_est xdd_m;
 *   5. predict y = [x_c, x_m, v_m] through the d committed commands;
 *   6. x0_cmd = u solving  mean_{period d} x0 = u  (linear in u);
 *   7. y advances one period with the command acting now.
 */

typedef struct fs_computer fs_computer;

typedef struct {
	double x0_cmd;    /* command to hold until the next sample, length  */
	double x0;        /* the analog's x0 at t_k (held: the same value)  */
	double T_ind;     /* indicated thrust F + f M_est xdd_m, force      */
	double xdd_r;     /* reference acceleration e (F + Fi) / M_v        */
	double mass_est;  /* M_est used at this sample, mass                */
	double impulse;   /* I_k, the integral of T_ind to t_k, force*s     */
} fs_computer_out;

/* Builds cfg's computer (cfg->live.computer; cfg checked by
 * fs_config_validate; run.mode is ignored: it is always the stand's
 * analog) at sample period h_s > 0, transport delay 0.  Allocates
 * everything it will ever use (the model computer: its matrices at mass
 * nodes uniform in 1/M_est, refined until linear interpolation between
 * them is within FS_DSTEP_MASS_TOL / (burn steps) of the exact ones); the
 * state starts at rest (fs_computer_reset).  On failure *out is NULL and
 * err says why. */
fs_status fs_computer_create(const fs_config *cfg, double h_s,
			     fs_computer **out /* OUT */, fs_error *err);

/* The transport delay of the command, in samples (0..FS_COMPUTER_MAX_DELAY):
 * the command written at t_k acts over [t_{k+d}, t_{k+d+1}].  The model
 * computer predicts through it; the held one ignores it.  Resets the
 * computer.  FS_ERR_INPUT when out of range (nothing changes). */
fs_status fs_computer_set_delay(fs_computer *c, long samples);

/* Back to rest: states zero, impulse zero, sample counter 0, the delay
 * line at 0.  Real-time safe. */
void fs_computer_reset(fs_computer *c);

/* One sample: F_meas (force, positive in compression) and xdd_m_meas
 * (acceleration, positive in the thrust direction) measured at t_k; fills
 * out and advances to t_{k+1}.  Real-time safe: no allocation, no system
 * call, no lock, bounded time.  Returns FS_ERR_INPUT and changes nothing
 * (out untouched) when an input is not finite; FS_OK otherwise.  Not
 * thread-safe on one object: one thread steps it. */
fs_status fs_computer_step(fs_computer *c, double F_meas, double xdd_m_meas,
			   fs_computer_out *out /* OUT */);

/* The same with the actuator's measured position x_a (an LVDT, length,
 * the command's frame) at t_k: the model computer with a second-order
 * actuator re-anchors its servo on it (NaN: not measured, the model's
 * own); the ideal actuator and the held computer do not use it. */
fs_status fs_computer_step_lvdt(fs_computer *c, double F_meas, double xdd_m_meas,
				double x_a_meas, fs_computer_out *out /* OUT */);

fs_live_computer fs_computer_which(const fs_computer *c);
int fs_computer_dim(const fs_computer *c);      /* analog states n    */
double fs_computer_period(const fs_computer *c); /* h, s               */
long fs_computer_samples(const fs_computer *c); /* steps since reset  */
long fs_computer_delay(const fs_computer *c);   /* d, samples         */
int fs_computer_mass_nodes(const fs_computer *c); /* model: nodes; held 1 */
/* The analog state at the current time, n values (read-only view). */
const double *fs_computer_state(const fs_computer *c);
/* Bytes the object holds (struct and its one block); constant after
 * create: the no-allocation design checked by the tests. */
size_t fs_computer_footprint(const fs_computer *c);

void fs_computer_free(fs_computer **c);

/* ---- the sampled loop (analysis, not for the loop thread) -------------
 *
 * The exact discrete closed loop of this computer (its kind and delay)
 * with cfg's rig: the motor on the strut at mass m_plant (K_om of cfg),
 * the actuator ideal or cfg's second-order servo, the delay line, the
 * sensors' scale errors, no thrust (the loop's own dynamics):
 *   z_{k+1} = A z_k,  z = [rig | computer | delay line],
 * dim = fs_computer_loop_dim(c, cfg, -1) values; A (dim x dim, row-major, caller's)
 * is built column by column from the computer's own step, so that it is
 * the loop the computer runs.  The computer's estimate is taken as
 * (1 + sensors.mass_error) m_plant.  Resets the computer (it uses its
 * scratch).  Allocates. */
int fs_computer_loop_dim(const fs_computer *c, const fs_config *cfg,
			 long rig_delay /* < 0: the computer's */);
fs_status fs_computer_loop(fs_computer *c, const fs_config *cfg, double m_plant,
			   double *A /* OUT */, fs_error *err);
/* The same loop with the rig moving by gain x the command (the loop
 * broken at the command and scaled: the gain margins) and a transport
 * delay of rig_delay samples (< 0: the computer's own; another: a delay
 * the computer does not know of); dim = fs_computer_loop_dim(c, cfg,
 * rig_delay). */
fs_status fs_computer_loop_gain(fs_computer *c, const fs_config *cfg, double m_plant,
				double gain, long rig_delay, double *A /* OUT */,
				fs_error *err);
/* The motor's mass at ignition and after the curve's whole impulse (the
 * burn's range of masses). */
void fs_computer_burn_masses(const fs_computer *c, double *m_full /* OUT */,
			     double *m_burnt /* OUT */);

#endif
