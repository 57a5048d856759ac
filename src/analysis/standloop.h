/*
 * standloop.h - the simulator's own servo loop (Chapter VIII, eqs. 8.1-8.2,
 * Figures 8-1 to 8-3) as an fs_loop: the stand broken at the actuator
 * command, L(s) = −C (sI − A)^-1 B from fs_system_open_loop, optionally
 * sampled as the live loop runs it (period T, zero-order hold, transport
 * lag), and the study of the sample period at which that loop loses
 * stability, found from the closed-loop poles and confirmed by a time
 * simulation of the sampled loop with CVODE.
 */
#ifndef FS_STANDLOOP_H
#define FS_STANDLOOP_H

#include <stdbool.h>

#include "model/config.h"
#include "analysis/loop.h"
#include "base/status.h"

/* The continuous stand loop of cfg frozen at time t_s. */
fs_status fs_standloop_create(const fs_config *cfg, double t_s,
			      fs_loop **out /* OUT */, fs_error *err);

/* The same loop sampled at ts_s with (zoh) a hold and a lag of delay_s. */
fs_status fs_standloop_create_sampled(const fs_config *cfg, double t_s,
				      double ts_s, fs_hold hold, double delay_s,
				      fs_loop **out /* OUT */, fs_error *err);

/* The longest sample period in [ts_lo, ts_hi] (s) at which the sampled
 * loop (delay = delay_frac * T) is still stable, by bisection on the
 * closed-loop poles to rel_tol.  FS_ERR_RANGE when the loop is unstable
 * already at ts_lo, or still stable at ts_hi (*ts_crit is then that end). */
fs_status fs_standloop_critical_period(const fs_config *cfg, fs_hold hold,
				       double delay_frac, double ts_lo,
				       double ts_hi, double rel_tol,
				       double *ts_crit /* OUT */, fs_error *err);

/* Time simulation of the sampled loop (CVODE between samples, the command
 * sampled every ts_s and applied delay_s later, held in between), started
 * from a unit disturbance of x0 with no thrust, for n_periods samples.
 * *growth is the ratio of the largest |x0| over the last quarter of the run
 * to that over the first quarter: above 1 the loop diverges. */
fs_status fs_standloop_simulate(const fs_config *cfg, double ts_s,
				double delay_s, int n_periods,
				double *growth /* OUT */, fs_error *err);

/* Kroeger's form of the loop (eqs. 8.1-8.2): at each w (rad/s) the vehicle
 * analog I(jw) = x0/F (the analog alone, driven by the measured F with its
 * inertial term), the servo G(jw) = x0'/x0, the motor on the strut
 * H(jw) = x_m/x0' = K/(K − M_m w^2), J = K I G/(K I G + 1) and |J H|, which
 * Kroeger asks to stay below unity.  Arrays of n entries. */
fs_status fs_standloop_kroeger(const fs_config *cfg, double t_s, const double *w,
			       size_t n, double *abs_i /* OUT */,
			       double *abs_g /* OUT */, double *abs_h /* OUT */,
			       double *abs_jh /* OUT */, fs_error *err);

#endif
