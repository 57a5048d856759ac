/*
 * margins.h - every gain and phase crossing of an open loop (loop.h), the
 * gain, phase and delay margins at them, closed-loop stability, and the
 * Nichols locus (SADSAP, seed 001 §3.2: "Nichols plots, digital print of
 * the frequency response"; Kroeger Chapter VIII).
 *
 * As MATLAB's allmargin: the response is sampled on a logarithmic grid,
 * refined wherever the phase of L (or of 1 + L) moves more than a set step
 * between neighbours, and every sign change of log|L| (gain crossover) and
 * every passage of the unwrapped phase through -180 deg mod 360 (phase
 * crossover) is bracketed and refined with Brent's method on the exact
 * response.  Sampled loops are scanned up to the Nyquist frequency pi/T,
 * which is itself a phase crossover when L(-1) < 0; continuous ones up to
 * 100 times the largest pole or zero magnitude.  A transport lag D adds
 * grid points every max_step_deg / D rad/s, so that no 360 deg turn of the
 * lag hides between neighbours.  At w = 0, |L(0)| = 1 (within dc_tol) is a
 * gain crossover and L(0) < 0 a phase crossover.  Where |L| sinks into its
 * own rounding noise (fs_loop_response_noise; a sampled loop of high
 * relative degree near pi/T) its phase means nothing and no phase
 * crossover is reported there (the note says from where).
 *
 * Known limits: a crossing that touches |L| = 1 or -180 deg without passing
 * through it is not reported; an open-loop pole on the imaginary axis away
 * from s = 0 makes the Nyquist count unreliable (the note says so; it only
 * decides stability for a continuous loop with a lag).
 */
#ifndef FS_MARGINS_H
#define FS_MARGINS_H

#include <stdbool.h>
#include <stddef.h>

#include "analysis/loop.h"
#include "base/status.h"

/* Grid and refinement settings. */
typedef struct {
	int n_points;        /* base grid points (2000)                         */
	double w_min_rad_s;  /* grid bounds, rad/s; 0 = automatic: 1e-3 x the  */
	double w_max_rad_s;  /* smallest nonzero pole/zero magnitude ... pi/T  */
			     /* or 100 x the largest magnitude                  */
	double max_step_deg; /* phase step that forces a refinement (30)       */
	int max_refine;      /* extra points the refinement may add (200000)   */
	double xtol_rel;     /* Brent tolerance on w, relative (1e-12)         */
	double dc_tol;       /* |L(0)| = 1 within this is a DC crossing (1e-12) */
	double max_memory_mb; /* frequency grid memory allowed, MB (512); a  */
			     /* larger grid (a long lag) is FS_ERR_RANGE     */
} fs_margins_opts;

/* A phase crossover (phase = -180 deg mod 360) and the gain margin there. */
typedef struct {
	double w_rad_s;
	double ratio;        /* 1/|L|: the factor that puts L on -1            */
	double db;           /* 20 log10(ratio)                                */
} fs_margins_gm;

/* A gain crossover (|L| = 1) and the phase and delay margins there. */
typedef struct {
	double w_rad_s;
	double deg;          /* 180 + phase of L, wrapped to (-180, 180]       */
	double delay_s;      /* (deg mod 360, in rad) / w: +inf at w = 0       */
} fs_margins_pm;

typedef struct {
	size_t n_gm, n_pm;
	fs_margins_gm *gm;   /* every phase crossover, ascending w             */
	fs_margins_pm *pm;   /* every gain crossover, ascending w              */
	double gm_ratio, gm_db, gm_w_rad_s; /* the smallest |gm_db|; +inf, NaN
					       when there is none             */
	double pm_deg, pm_w_rad_s;          /* the smallest |pm_deg|; NaN      */
	double delay_margin_s;              /* min over gain crossovers; +inf */
	double delay_margin_samples;        /* delay_margin_s / T (sampled)   */
	bool closed_loop_stable;
	bool stability_from_poles;  /* else from the Nyquist count            */
	int closed_loop_unstable_poles; /* from the poles, or Nyquist Z       */
	int nyquist_unstable;   /* Nyquist Z = P - W (continuous loops), or -1 */
	bool open_loop_unstable;
	int open_loop_unstable_poles;   /* P: Re s > 0 or |z| > 1             */
	double w_lo_rad_s, w_hi_rad_s;  /* range scanned                      */
	size_t n_evaluated;             /* responses computed                 */
	char note[320];                 /* "" or a one-paragraph caveat       */
} fs_margins;

/* Fills o with the defaults above. */
void fs_margins_opts_default(fs_margins_opts *o /* OUT */);

/* All crossings and margins of l (unity negative feedback) into m; o NULL
 * = defaults.  m's arrays are allocated: release with fs_margins_clear.
 * On failure m holds no allocation and err says why. */
fs_status fs_margins_compute(const fs_loop *l, const fs_margins_opts *o,
			     fs_margins *m /* OUT */, fs_error *err);

/* Frees m's arrays and zeroes it (m may be NULL). */
void fs_margins_clear(fs_margins *m);

/* Nichols locus on n >= 2 logarithmically spaced frequencies w_lo ... w_hi
 * (0 < w_lo < w_hi, rad/s; a sampled loop's w_hi is clipped to pi/T):
 * w (rad/s), gain_db = 20 log10|L| and the phase in degrees, unwrapped to
 * a continuous curve (internally refined so that no wrap is missed) and
 * starting on the branch nearest -90 deg per integrator.  The caller owns
 * the three arrays of n values. */
fs_status fs_margins_nichols(const fs_loop *l, double w_lo, double w_hi,
			     int n, double *w /* OUT */,
			     double *gain_db /* OUT */,
			     double *phase_deg /* OUT */, fs_error *err);

/* As fs_margins_nichols with options (max_memory_mb, max_step_deg,
 * max_refine are used; NULL = defaults). */
fs_status fs_margins_nichols_opts(const fs_loop *l, const fs_margins_opts *o,
				  double w_lo, double w_hi, int n,
				  double *w /* OUT */, double *gain_db /* OUT */,
				  double *phase_deg /* OUT */, fs_error *err);

/* The Nichols locus for a figure (fs_margins_response_adaptive with
 * max_db, max_deg and max_n alone): the n base points of
 * fs_margins_nichols_opts, then geometric bisection wherever the curve
 * turns fast, until no step is over max_db in gain or max_deg in phase
 * (a lightly damped mode's loop is drawn smooth, not as a polygon), with
 * at most max_n points in all (the steps may then be longer).  *w, *gain_db
 * and *phase_deg are one allocation the caller frees with free(*w);
 * *n_out points, w increasing. */
fs_status fs_margins_nichols_adaptive(const fs_loop *l, const fs_margins_opts *o,
				      double w_lo, double w_hi, int n,
				      double max_db, double max_deg, size_t max_n,
				      double **w /* OUT */, double **gain_db /* OUT */,
				      double **phase_deg /* OUT */,
				      size_t *n_out /* OUT */, fs_error *err);

/* How finely fs_margins_response_adaptive samples: no step over max_db
 * in gain nor max_deg in phase; with max_chord > 0 also none longer than
 * max_chord in the complex plane (|L(jw_k+1) - L(jw_k)|) where either end
 * has |L| <= chord_radius (0: everywhere), so that a Nyquist plot of that
 * view is smooth; at most max_n points in all (the steps may then be
 * longer). */
typedef struct {
	double max_db, max_deg;
	double max_chord, chord_radius;
	size_t max_n;
} fs_margins_refine;

/* The frequency response for a figure (Bode, Nichols, Nyquist): the n
 * base points of fs_margins_nichols_opts, then geometric bisection of
 * every step that r does not allow; outputs as
 * fs_margins_nichols_adaptive (w rad/s increasing, gain dB, the phase in
 * degrees unwrapped along the curve).  re, im of L are 10^(g/20) e^{j
 * phase}. */
fs_status fs_margins_response_adaptive(const fs_loop *l, const fs_margins_opts *o,
				       double w_lo, double w_hi, int n,
				       const fs_margins_refine *r,
				       double **w /* OUT */, double **gain_db /* OUT */,
				       double **phase_deg /* OUT */,
				       size_t *n_out /* OUT */, fs_error *err);

#endif
