/*
 * identify.h - know the rig before firing (docs/live.md, "Identifying the
 * rig"): a small chirp of the actuator command about the hold position,
 * with the motor not ignited and every interlock live (the sensors' checks
 * on every sample, the stroke and rate limits on every command, the rig's
 * own faults), and from the record:
 *
 *   K_om   the strut stiffness, from the force step dF = K (dx_m - dx_a)
 *          sample by sample: least squares on the second differences
 *          of F and the LVDT's x_a, the motor's from its measured x_m''
 *          by Numerov's rule (the motor is free on the strut at hold; no
 *          offset survives the differences);
 *   servo  omega_n, zeta and the transport delay d (whole samples) of
 *          x_a'' = omega_n^2 (u_{k-d} - x_a) - 2 zeta omega_n x_a', fitted
 *          to the actuator-position channel (the LVDT) by NLopt (BOBYQA on
 *          the squared error of the exactly discretised model, for each d;
 *          the d of the least error).
 *
 * Each estimate has a 95 % confidence half-width from the fit's residuals
 * (the Gauss-Newton covariance sigma^2 (J'J)^-1).  Runs on the calling
 * thread; allocates.  Not for the loop thread.
 */
#ifndef FS_IDENTIFY_H
#define FS_IDENTIFY_H

#include <stdbool.h>

#include "model/config.h"
#include "live/interlock.h"
#include "base/status.h"

#define FS_IDENTIFY_MAX_DELAY 16 /* the delays tried: 0 .. this, samples */

typedef struct {
	const char *rig;          /* the backend's spec: "sim", "udp:HOST:PORT" */
	const fs_config *rig_cfg; /* the sim rig's own true values; NULL: cfg  */
	double rate_hz;           /* 0: live.rate                              */
	double duration_s;        /* the chirp, s (0: 1 s)                     */
} fs_identify_opts;

typedef struct {
	double rate_hz;
	long samples;             /* of the chirp                              */
	double amplitude;         /* the chirp's, length                       */
	double f_lo_hz, f_hi_hz;  /* its sweep                                 */
	double kom, kom_ci;       /* K_om and its 95 % half-width              */
	bool have_servo;          /* the rig has an LVDT: the servo was fitted */
	double wn_hz, wn_ci_hz;   /* omega_n / 2 pi                            */
	double zeta, zeta_ci;
	long delay;               /* samples                                   */
	double delay_contrast;    /* the next-best delay's error / the best's  */
	double rms_xa, rms_F;     /* the fits' residuals, length and force     */
	fs_trip trip;             /* FS_TRIP_NONE, or the interlock that ended it */
	char fault[128];          /* the rig's fault text, when it reported one */
} fs_identify_result;

/* K_om from a record at hold (the method above): n samples of the tared
 * strut force F, the motor's acceleration a and the actuator's position
 * x_a at period h; least squares through the origin on
 *   F_{j+1} - 2 F_j + F_{j-1} = K (h^2/12 (a_{j+1} + 10 a_j + a_{j-1})
 *                                  - (x_a,{j+1} - 2 x_a,j + x_a,{j-1})),
 * into *K, its 95 % half-width *ci and the residual's rms *rms_F (any of
 * the three may be NULL but K).  No allocation, no system call: the live
 * loop's warm-up calibration (live.calibrate) calls it on its thread.
 * FS_ERR_SOLVER when the record does not determine K (no motion). */
fs_status fs_identify_kom(const double *F, const double *a, const double *x_a, long n,
			  double h, double *K /* OUT */, double *ci /* OUT */,
			  double *rms_F /* OUT */);

/* The sim rig's own true values: cfg with the n "PATH=VALUE" overrides
 * (fs_preset_set, messages naming --rig-set) applied and derived again,
 * into *out.  FS_ERR_INPUT naming the override when one is bad. */
fs_status fs_rig_config(const fs_config *cfg, const char *const *sets, int n,
			fs_config *out /* OUT */, fs_error *err);

/* Runs the chirp on the rig o->rig and estimates.  FS_OK with r filled
 * (r->trip set and no estimates when an interlock tripped or the rig
 * faulted: FS_ERR_RANGE then); FS_ERR_INPUT for a bad spec or a rig that
 * cannot be opened; FS_ERR_SOLVER when a fit fails. */
fs_status fs_identify_run(const fs_config *cfg, const fs_identify_opts *o,
			  fs_identify_result *r /* OUT */, fs_error *err);

#endif
