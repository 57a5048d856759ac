/*
 * sampledloop.h - the stand's loop as the live computer closes it, exactly
 * in discrete time (computer.h, fs_computer_loop): the rig (motor on the
 * strut, the actuator, the transport delay) with the chosen computer
 * (held or model), at the burn's motor masses.  Its spectral radius
 * decides stability (below 1: every disturbance decays); the critical
 * sample period is where it reaches 1, found by bisection.  This is the
 * arming check of live mode (docs/live.md, "Arming from the sampled
 * loop"), in place of the continuous analog with an assumed extra lag.
 */
#ifndef FS_SAMPLEDLOOP_H
#define FS_SAMPLEDLOOP_H

#include <stdbool.h>

#include "model/config.h"
#include "base/status.h"

/* Motor masses (uniform in 1/M from ignition to burnout) at which the loop
 * is evaluated; the worst is reported. */
#define FS_SAMPLEDLOOP_MASSES 9

typedef struct {
	double h;            /* sample period, s                            */
	long delay;          /* transport delay, samples                    */
	fs_live_computer computer;
	int dim;             /* states of the discrete loop                 */
	double rho;          /* spectral radius, the largest over the masses */
	double mass;         /* the motor mass where it is largest          */
	double growth_per_s; /* ln(rho) / h: > 0 grows, 1/s                 */
	double pole_re, pole_im; /* the dominant pole as ln(lambda) / h,
				    rad/s (the s-plane equivalent)            */
	bool stable;         /* rho < 1                                     */
} fs_sampledloop;

/* The loop of cfg (live.computer) at period h_s with delay samples. */
fs_status fs_sampledloop_eval(const fs_config *cfg, double h_s, long delay,
			      fs_sampledloop *out /* OUT */, fs_error *err);

/* The loop's margins, from its eigenvalues: the factors on the command as
 * the rig receives it at which it loses stability (above and below 1;
 * FS_SAMPLEDLOOP_GAIN_MAX or its inverse when it does not within them:
 * the loop broken at the command and scaled), and the extra whole samples
 * of transport delay, unknown to the computer, that make it unstable (-1:
 * none within FS_SAMPLEDLOOP_DELAY_MAX).  For a loop stable at gain 1. */
#define FS_SAMPLEDLOOP_GAIN_MAX 100.0
#define FS_SAMPLEDLOOP_GAIN_STEPS 40
#define FS_SAMPLEDLOOP_DELAY_MAX 16
typedef struct {
	double gain_up, gain_down; /* ratios: gain margins 20 log10 of them */
	long delay_margin;         /* samples                               */
} fs_sampledloop_margin;

fs_status fs_sampledloop_margins(const fs_config *cfg, double h_s, long delay,
				 fs_sampledloop_margin *m /* OUT */, fs_error *err);

/* The longest period in [lo_s, hi_s] at which the loop is stable, by
 * bisection on rho = 1 to rel_tol.  FS_ERR_RANGE (no message) when the
 * loop is unstable already at lo_s (*tc = lo_s) or stable at hi_s
 * (*tc = hi_s). */
fs_status fs_sampledloop_critical(const fs_config *cfg, long delay, double lo_s,
				  double hi_s, double rel_tol, double *tc /* OUT */,
				  fs_error *err);

/* A loop stable at a period can be unstable at shorter ones: past such a
 * band its stability is an accident of where the stand's modes fall
 * between the samples (aliasing).  The periods below h_s down to
 * h_s / FS_SAMPLEDLOOP_BAND_SPAN, and no further than
 * FS_SAMPLEDLOOP_BAND_RESOLVED times pi / w (w the largest |pole| of the
 * continuous stand loop, open or closed: below that every mode is
 * sampled at twenty times its frequency or more, and none aliases), are
 * tried on the grid 10^(i / STEPS) s
 * (FS_SAMPLEDLOOP_BAND_STEPS a decade, the same grid at every h_s, so a
 * band narrower than a step, 10 %, may pass), upwards from the foot:
 * *tu is the shortest unstable one (0: none below h_s), *tc the critical
 * period under it (the longest period below which every one is stable,
 * by bisection; 0 when the grid's foot is unstable too). */
#define FS_SAMPLEDLOOP_BAND_SPAN 1000.0
#define FS_SAMPLEDLOOP_BAND_RESOLVED 0.1
#define FS_SAMPLEDLOOP_BAND_STEPS 24
fs_status fs_sampledloop_band(const fs_config *cfg, double h_s, long delay,
			      double *tu /* OUT */, double *tc /* OUT */,
			      fs_error *err);

/* The arming verdict of live mode: the loop of cfg at h_s with delay
 * samples (out), stable there and at every shorter period down to
 * h_s / FS_SAMPLEDLOOP_BAND_SPAN (fs_sampledloop_band), and when it is
 * not a refusal in why (n bytes) that
 * names the cause and the remedy that would work: the continuous stand
 * loop itself unstable (no rate helps: the actuator, the stabilizer), the
 * model computer (stable at this rate), or a rate above the critical one.
 * preset names the preset in the commands it quotes.  *ok is the verdict. */
fs_status fs_sampledloop_arming(const fs_config *cfg, const char *preset, double h_s,
				long delay, fs_sampledloop *out /* OUT */,
				bool *ok /* OUT */, char *why /* OUT */, size_t n,
				fs_error *err);

#endif
