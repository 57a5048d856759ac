/*
 * integrate.h - SUNDIALS CVODE (BDF, dense direct linear solver, user
 * Jacobian) behind a small step-level interface, with exact stops at the
 * breakpoints of the forcing (thrust steps and corners): the integrator stops
 * on each breakpoint (CVodeSetStopTime) and restarts there (CVodeReInit),
 * so a discontinuity is never smeared over a step.
 *
 * Callbacks have CVODE's shape: return 0 on success, > 0 recoverable,
 * < 0 fatal.  The Jacobian is row-major n x n.
 */
#ifndef FS_INTEGRATE_H
#define FS_INTEGRATE_H

#include <stddef.h>

#include "base/status.h"

typedef int (*fs_rhs_fn)(double t, const double *y, double *ydot, void *ud);
typedef int (*fs_jac_fn)(double t, double *J, void *ud);
/* Called when the integrator enters the segment (t_lo, t_hi] between two
 * breakpoints (t_hi = +INFINITY after the last), before any evaluation in
 * it, so that forcing can be evaluated as the segment's one-sided limit. */
typedef void (*fs_segment_fn)(double t_lo, double t_hi, void *ud);

typedef struct {
	double rtol;       /* relative tolerance                          */
	double atol;       /* absolute tolerance, every component         */
	double max_step;   /* 0 = no limit                                */
	long max_steps;    /* internal steps allowed over the whole run   */
	double max_wall_s; /* wall-clock budget of the whole run, 0 = none */
} fs_integ_opts;

typedef struct {
	long steps, rhs_evals, jac_evals, lin_setups, err_test_fails;
	long restarts;     /* breakpoints crossed                         */
} fs_integ_stats;

typedef struct fs_integ fs_integ;

/* Creates an integrator for n states.  jac may be NULL (CVODE's difference
 * quotient is used then).  seg may be NULL. */
fs_status fs_integ_create(int n, fs_rhs_fn rhs, fs_jac_fn jac,
			  fs_segment_fn seg, void *ud,
			  const fs_integ_opts *opts, fs_integ **out /* OUT */,
			  fs_error *err);

/* Starts at (t0, y0) with the given ascending breakpoints (copied; those
 * <= t0 are ignored). */
fs_status fs_integ_init(fs_integ *in, double t0, const double *y0,
			const double *bp, size_t n_bp, fs_error *err);

/* Advances to tout (> current time) and writes y(tout).  On a solver failure
 * returns FS_ERR_SOLVER with CVODE's flag and the time in err.  The step
 * cap (opts.max_steps) and the wall-clock budget (opts.max_wall_s) count
 * from fs_integ_init over every call: past either, FS_ERR_SOLVER naming
 * the cap, the figure reached and the time. */
fs_status fs_integ_advance(fs_integ *in, double tout, double *y /* OUT */,
			   fs_error *err);

void fs_integ_get_stats(const fs_integ *in, fs_integ_stats *st /* OUT */);

void fs_integ_free(fs_integ **in);

#endif
