/*
 * tsti.h - Thrust Spectral Transient Intensity (Kroeger 1964, Chapter X and
 * Appendix C) and the thrust-measurement error budget of eq. 8.5.
 *
 * For a stand of natural frequency w_n and damping ratio zeta, the TSTI of a
 * thrust curve T(t) is the largest |y| over the whole curve and the free
 * response after it, where (eq. 10.5)
 *
 *     y'' + 2 zeta w_n y' + w_n^2 y = w_n^2 T(t) / T_rated,   y(-inf) = 0,
 *
 * i.e. the ratio of peak dynamic to static deflection.  It is solved exactly
 * piece by piece (Appendix C, eqs. C.1-C.7 generalised to zeta >= 0): on
 * each piece T is linear (shapes, linear tables) or a cubic (Steffen
 * tables), y is the polynomial particular solution plus the homogeneous
 * solution (undamped, underdamped, critically damped, overdamped), and
 * (y, y') is carried across the piece boundaries; jumps of T (a step, the
 * ends of a pulse, a table that starts or ends above zero) are boundaries.
 * Within a piece the extrema are the zeros of y', bracketed by a scan of
 * `scan_per_period` points per natural period and refined with Brent's
 * method; after the curve the free response's extrema are analytic.
 *
 * The band: as w_n falls from a rigid stand (TSTI -> 1) the TSTI of a
 * thrust front climbs to 2 (a step).  fs_tsti_crossing finds, scanning a
 * frequency grid from its top down, the first upward passage through a
 * level; the band is [crossing of 1.9, crossing of 1.1] (FS_TSTI_BAND_*).
 * Kroeger's estimate (eq. 10.13, read with w_n in cycles per second, see
 * fs_tsti_eq_10_13) is [1/(10 tau), 1/tau] Hz, tau = T_max / (dT/dt)_max.
 */
#ifndef FS_TSTI_H
#define FS_TSTI_H

#include <stddef.h>

#include "base/status.h"
#include "model/thrust.h"

#define FS_TSTI_BAND_LO_LEVEL 1.9 /* TSTI at the band's low-frequency edge  */
#define FS_TSTI_BAND_HI_LEVEL 1.1 /* TSTI at the band's high-frequency edge */

/* Numerical settings (fs_tsti_options_default). */
typedef struct {
	double scan_per_period; /* y' sign scan: points per 2 pi / w_n (24);   */
				/* at least 8 per piece in any case            */
	double xtol_rel;        /* Brent tolerance on the time, relative to    */
				/* the piece length (1e-14)                    */
	int max_iter;           /* Brent iterations per zero (100)             */
	double prune_rel;       /* a piece whose upper bound on |y| is within  */
				/* this of the best peak so far is skipped     */
				/* (1e-12): the TSTI is exact to this, relative */
} fs_tsti_options;

typedef struct fs_tsti fs_tsti;

void fs_tsti_options_default(fs_tsti_options *opt /* OUT */);

/* Splits th into its exact pieces (copied: th may be freed afterwards).
 * zeta defaults to 0 and T_rated to the curve's peak.  FS_ERR_INPUT when th
 * is NULL or its peak is not finite; FS_ERR_NOMEM. */
fs_status fs_tsti_create(const fs_thrust *th, fs_tsti **out /* OUT */,
			 fs_error *err);

/* Damping ratio zeta >= 0 (finite). */
fs_status fs_tsti_set_zeta(fs_tsti *ts, double zeta, fs_error *err);

/* Rated thrust (force units of the curve, > 0); 0 = the curve's peak. */
fs_status fs_tsti_set_rated(fs_tsti *ts, double t_rated, fs_error *err);

fs_status fs_tsti_set_options(fs_tsti *ts, const fs_tsti_options *opt,
			      fs_error *err);

/* TSTI at natural frequency wn_rad_s (> 0, finite) and the time of that
 * peak (s; +INFINITY when the supremum is only approached, as for a step on
 * a stand with zeta >= 1).  FS_ERR_INPUT for a bad frequency or when the
 * rated thrust is 0 (a curve of zero peak). */
fs_status fs_tsti_eval(fs_tsti *ts, double wn_rad_s, double *tsti /* OUT */,
		       double *t_peak_s /* OUT, may be NULL */, fs_error *err);

/* The curve's peak thrust, max dT/dt (force/s, +INFINITY with an upward
 * jump) and the rated thrust in use. */
double fs_tsti_peak(const fs_tsti *ts);
double fs_tsti_max_slope(const fs_tsti *ts);
double fs_tsti_rated(const fs_tsti *ts);

void fs_tsti_free(fs_tsti **ts);

/* One call: TSTI of th at the n frequencies wn_rad_s into tsti_out and the
 * peak times into t_peak_out (may be NULL); t_rated 0 = the peak. */
fs_status fs_tsti_compute(const fs_thrust *th, double zeta, double t_rated,
			  const double *wn_rad_s, size_t n,
			  double *tsti_out /* OUT: n */,
			  double *t_peak_out /* OUT: n, may be NULL */,
			  fs_error *err);

/* Result of fs_tsti_crossing. */
typedef enum {
	FS_TSTI_CROSS_FOUND, /* *wn_out is the crossing                        */
	FS_TSTI_CROSS_BELOW, /* TSTI <= level on the whole grid: *wn_out = NAN */
	FS_TSTI_CROSS_ABOVE  /* TSTI > level already at the grid's top         */
} fs_tsti_cross;

/* Scanning the grid wn_rad_s[0..n-1] (strictly ascending, with tsti[] from
 * fs_tsti_eval on ts) from the top down, the first grid interval where the
 * TSTI climbs above level (> level); the crossing inside it is bisected on
 * the exact TSTI to a relative width of 1e-10 (the TSTI is not monotone between grid
 * points: any passage inside that interval may be returned).  On ABOVE,
 * *wn_out is the top of the grid.  FS_ERR_INPUT for a bad grid. */
fs_status fs_tsti_crossing(fs_tsti *ts, const double *wn_rad_s,
			   const double *tsti, size_t n, double level,
			   fs_tsti_cross *result /* OUT */,
			   double *wn_out /* OUT */, fs_error *err);

/* Kroeger's estimate of the band, eq. 10.13: tau = T_max / (dT/dt)_max and
 * lower and upper frequencies 1/(10 tau) and 1/tau, in Hz (the seed writes
 * w_n but means cycles per second: with eq. 10.7 these put the TSTI of a
 * ramp at 1.984 and exactly 1.000).  A jump gives tau = 0 and infinite
 * limits. */
typedef struct {
	double tau_s;
	double dtdt_max;  /* force/s                                          */
	double lo_hz, hi_hz;
} fs_tsti_eq_10_13;

void fs_tsti_kroeger_band(const fs_tsti *ts, fs_tsti_eq_10_13 *out /* OUT */);

/* Error budget (eq. 8.5): eps_max = eps_f + (TSTI - 1)(eps_a + mu eps_m),
 * eps_f the force transducer error, eps_a the acceleration error, eps_m the
 * propellant mass error, mu the propellant to moving mass ratio (eq. 8.4);
 * all >= 0 and finite, as fractions. */
typedef struct {
	double eps_f, eps_a, eps_m, mu;
} fs_tsti_budget;

/* FS_ERR_INPUT naming the field when a term is negative or not finite. */
fs_status fs_tsti_budget_check(const fs_tsti_budget *b, fs_error *err);

double fs_tsti_eps_max(const fs_tsti_budget *b, double tsti);

/* The TSTI that keeps eps_max <= target: 1 + (target - eps_f) /
 * (eps_a + mu eps_m) (+INFINITY when eps_a + mu eps_m = 0 and target >=
 * eps_f; below 1 when target < eps_f: no stand meets it). */
double fs_tsti_allowed(const fs_tsti_budget *b, double target);

/* The lowest natural frequency from which on, up to the grid's top,
 * eps_max <= target: fs_tsti_crossing at the level fs_tsti_allowed (the
 * crossing is bisected; side lobes between grid points are not seen).
 * *wn_out is NAN when even the grid's top fails (*result ABOVE) and the
 * grid's bottom when every point passes (*result BELOW). */
fs_status fs_tsti_min_wn(fs_tsti *ts, const double *wn_rad_s,
			 const double *tsti, size_t n,
			 const fs_tsti_budget *b, double target,
			 fs_tsti_cross *result /* OUT */,
			 double *wn_out /* OUT */, fs_error *err);

#endif
