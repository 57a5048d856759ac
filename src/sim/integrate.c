/*
 * integrate.c - the CVODE wrapper of integrate.h (SUNDIALS 6.4 API).
 */
#include "sim/integrate.h"
#include "sim/fastops.h"

#include <time.h>
#include <cvode/cvode.h>
#include <math.h>
#include <stdbool.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

struct fs_integ {
	int n;
	fs_rhs_fn rhs;
	fs_jac_fn jac;
	fs_segment_fn seg;
	void *ud;
	fs_integ_opts opts;
	SUNContext ctx;
	void *cv;
	N_Vector y;
	N_Vector out;      /* wraps the caller's array for CVodeGetDky      */
	SUNMatrix A;
	SUNLinearSolver LS;
	double *jbuf;      /* row-major Jacobian from the user            */
	double *bp;
	size_t n_bp, next_bp;
	double t;          /* time of the last solution (or stop)         */
	bool started;
	bool at_breakpoint; /* the last step ended on a breakpoint        */
	long restarts;
	long steps_run;    /* internal steps since fs_integ_init          */
	long evals;        /* right-hand sides since fs_integ_init        */
	long advances;     /* fs_integ_advance calls since fs_integ_init  */
	enum { STOP_NONE, STOP_OVERFLOW, STOP_WALL } stop; /* why rhs failed */
	double stop_t;
	double wall_start; /* CLOCK_MONOTONIC s at fs_integ_init          */
	long steps_before; /* CVODE counters reset on ReInit; keep totals */
	long rhs_before, jac_before, lsetup_before, etf_before;
};

static double wall_now(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The whole-run caps: steps and wall clock (checked every 64 steps). */
static fs_status over_budget(fs_integ *in, double tout, fs_error *err)
{
	if (++in->steps_run > in->opts.max_steps)
		return fs_error_set(err, FS_ERR_SOLVER,
			"CVODE took more than run.max_steps = %ld steps in all "
			"before t = %.6g s (at t = %.6g s); loosen run.rtol, or "
			"raise run.max_steps", in->opts.max_steps, tout, in->t);
	if (in->opts.max_wall_s > 0 && (in->steps_run & 63) == 0) {
		double used = wall_now() - in->wall_start;
		if (used > in->opts.max_wall_s)
			return fs_error_set(err, FS_ERR_SOLVER,
				"the run used %.3g s of wall clock, over its budget "
				"run.max_wall = %g s, at t = %.6g s; raise run.max_wall "
				"or shorten the run", used, in->opts.max_wall_s, in->t);
	}
	return FS_OK;
}

/* CVODE's right-hand side.  An inf or NaN derivative stops the run (CVODE
 * 6.4 never leaves a step whose error estimate is NaN), and so does the
 * wall-clock budget, checked here too because one CVode step can take
 * any number of evaluations. */
static int cv_rhs(sunrealtype t, N_Vector y, N_Vector ydot, void *ud)
{
	fs_integ *in = ud;
	int rc = in->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), in->ud);
	if (rc)
		return rc;
	const double *d = N_VGetArrayPointer(ydot);
	for (int i = 0; i < in->n; i++)
		if (!isfinite(d[i])) {
			in->stop = STOP_OVERFLOW;
			in->stop_t = t;
			return -1;
		}
	if (in->opts.max_wall_s > 0 && (++in->evals & 255) == 0 &&
	    wall_now() - in->wall_start > in->opts.max_wall_s) {
		in->stop = STOP_WALL;
		in->stop_t = t;
		return -1;
	}
	return 0;
}

static int cv_jac(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix J,
		  void *ud, N_Vector t1, N_Vector t2, N_Vector t3)
{
	(void)y, (void)fy, (void)t1, (void)t2, (void)t3;
	fs_integ *in = ud;
	int rc = in->jac(t, in->jbuf, in->ud);
	if (rc)
		return rc;
	int n = in->n;
	for (int j = 0; j < n; j++) {
		sunrealtype *col = SUNDenseMatrix_Column(J, j);
		for (int i = 0; i < n; i++)
			col[i] = in->jbuf[i * n + j];
	}
	return 0;
}

static fs_status setup(fs_integ *in, fs_error *err)
{
	int n = in->n;
	if (SUNContext_Create(NULL, &in->ctx))
		return fs_error_set(err, FS_ERR_SOLVER, "CVODE: no SUNContext");
	in->y = N_VNew_Serial(n, in->ctx);
	in->A = SUNDenseMatrix(n, n, in->ctx);
	in->LS = fs_fastops_dense_solver(n, in->ctx);
	in->cv = CVodeCreate(CV_BDF, in->ctx);
	in->jbuf = malloc(sizeof(double) * (size_t)n * (size_t)n);
	in->out = in->jbuf ? N_VMake_Serial(n, in->jbuf, in->ctx) : NULL;
	if (!in->y || !in->A || !in->LS || !in->cv || !in->jbuf || !in->out)
		return fs_error_set(err, FS_ERR_NOMEM, "CVODE: out of memory");
	N_VConst(0.0, in->y);
	/* fused combinations, then plain loops for them and the other hot
	   kernels; CVODE's vectors are cloned from this one (fastops.h) */
	N_VEnableFusedOps_Serial(in->y, SUNTRUE);
	fs_fastops_vector(in->y);
	N_VEnableFusedOps_Serial(in->out, SUNTRUE);
	fs_fastops_vector(in->out);
	int rc = CVodeInit(in->cv, cv_rhs, 0.0, in->y);
	rc = rc ? rc : CVodeSetUserData(in->cv, in);
	rc = rc ? rc : CVodeSStolerances(in->cv, in->opts.rtol, in->opts.atol);
	rc = rc ? rc : CVodeSetLinearSolver(in->cv, in->LS, in->A);
	rc = rc ? rc : CVodeSetMaxNumSteps(in->cv, in->opts.max_steps);
	if (!rc && in->jac)
		rc = CVodeSetJacFn(in->cv, cv_jac);
	if (!rc && in->opts.max_step > 0)
		rc = CVodeSetMaxStep(in->cv, in->opts.max_step);
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER,
			"CVODE set-up failed (flag %d)", rc);
	return FS_OK;
}

/* Silences CVODE's own printing: the core never prints. */
static void quiet(int code, const char *module, const char *fn, char *msg,
		  void *ud)
{
	(void)code, (void)module, (void)fn, (void)msg, (void)ud;
}

fs_status fs_integ_create(int n, fs_rhs_fn rhs, fs_jac_fn jac,
			  fs_segment_fn seg, void *ud,
			  const fs_integ_opts *opts, fs_integ **out,
			  fs_error *err)
{
	*out = NULL;
	if (n < 1 || !rhs || !opts)
		return fs_error_set(err, FS_ERR_INPUT, "integrator: bad arguments");
	fs_integ *in = calloc(1, sizeof *in);
	if (!in)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	in->n = n;
	in->rhs = rhs;
	in->jac = jac;
	in->seg = seg;
	in->ud = ud;
	in->opts = *opts;
	fs_status s = setup(in, err);
	if (s) {
		fs_integ_free(&in);
		return s;
	}
	CVodeSetErrHandlerFn(in->cv, quiet, NULL);
	*out = in;
	return FS_OK;
}

static void bank_stats(fs_integ *in)
{
	long v;
	CVodeGetNumSteps(in->cv, &v), in->steps_before += v;
	CVodeGetNumRhsEvals(in->cv, &v), in->rhs_before += v;
	CVodeGetNumJacEvals(in->cv, &v), in->jac_before += v;
	CVodeGetNumLinSolvSetups(in->cv, &v), in->lsetup_before += v;
	CVodeGetNumErrTestFails(in->cv, &v), in->etf_before += v;
}

/* A stop time that is never reached (s). */
#define FS_INTEG_FAR_TIME 1e300

/* Times closer than this are the same instant (breakpoints and output
 * times computed by different sums differ in the last bits). */
static double time_eps(double t)
{
	return 1e-12 * fmax(1.0, fabs(t));
}

static double segment_end(const fs_integ *in)
{
	return in->next_bp < in->n_bp ? in->bp[in->next_bp] : INFINITY;
}

/* Restarts CVODE at time t with the current y and enters the next segment. */
static fs_status restart(fs_integ *in, double t, fs_error *err)
{
	if (in->started)
		bank_stats(in);
	while (in->next_bp < in->n_bp && in->bp[in->next_bp] <= t + time_eps(t))
		in->next_bp++;
	if (in->seg)
		in->seg(t, segment_end(in), in->ud);
	int rc = CVodeReInit(in->cv, t, in->y);
	/* SUNDIALS 6.4 keeps a reached stop time after ReInit (CVodeClearStopTime
	   arrives in 6.5), so past the last breakpoint one far away replaces it */
	double end = segment_end(in);
	if (!rc)
		rc = CVodeSetStopTime(in->cv, isfinite(end) ? end : FS_INTEG_FAR_TIME);
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER,
			"CVODE restart at t = %g s failed (flag %d)", t, rc);
	in->t = t;
	in->started = true;
	return FS_OK;
}

fs_status fs_integ_init(fs_integ *in, double t0, const double *y0,
			const double *bp, size_t n_bp, fs_error *err)
{
	free(in->bp);
	in->bp = NULL;
	in->n_bp = in->next_bp = 0;
	if (n_bp) {
		in->bp = malloc(sizeof(double) * n_bp);
		if (!in->bp)
			return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		memcpy(in->bp, bp, sizeof(double) * n_bp);
		in->n_bp = n_bp;
	}
	memcpy(N_VGetArrayPointer(in->y), y0, sizeof(double) * (size_t)in->n);
	in->at_breakpoint = false;
	in->steps_run = in->evals = in->advances = 0;
	in->stop = STOP_NONE;
	in->wall_start = wall_now();
	return restart(in, t0, err);
}

/* One internal step toward the segment's end; restarts on reaching it. */
static fs_status one_step(fs_integ *in, double tout, fs_error *err)
{
	double stop = segment_end(in);
	sunrealtype tret;
	/* in ONE_STEP mode tout only sets the direction and, after a restart,
	   the scale of CVODE's first-step estimate */
	int rc = CVode(in->cv, fmin(stop, tout), in->y, &tret, CV_ONE_STEP);
	if (rc < 0 && in->stop == STOP_OVERFLOW)
		return fs_error_set(err, FS_ERR_SOLVER, "the solution overflows "
				    "double precision near t = %.6g s (a derivative "
				    "is inf or NaN); the inputs are out of range for "
				    "this model (check thrust.peak, masses, stiffnesses)",
				    in->stop_t);
	if (rc < 0 && in->stop == STOP_WALL)
		return fs_error_set(err, FS_ERR_SOLVER, "the run went over its "
				    "wall-clock budget run.max_wall = %g s at t = %.6g s; "
				    "raise run.max_wall or shorten the run",
				    in->opts.max_wall_s, in->stop_t);
	if (rc < 0) {
		/* SUNDIALS 6 allocates the flag's name */
		char *name = CVodeGetReturnFlagName(rc);
		fs_status st = fs_error_set(err, FS_ERR_SOLVER,
			"CVODE failed near t = %.6g s (flag %d: %s); try a looser "
			"run.rtol or a larger run.max_steps", (double)tret, rc,
			name ? name : "?");
		free(name);
		return st;
	}
	in->t = tret;
	/* the restart waits until an output beyond the breakpoint is asked
	   for, so that outputs before it can still be interpolated */
	in->at_breakpoint = isfinite(stop) &&
			    (rc == CV_TSTOP_RETURN || tret >= stop - time_eps(stop));
	return FS_OK;
}

fs_status fs_integ_advance(fs_integ *in, double tout, double *y, fs_error *err)
{
	/* Step until the last step covers tout, then read the solution off
	   CVODE's interpolating polynomial (no restriction on the steps). */
	if (in->opts.max_wall_s > 0 && (++in->advances & 1023) == 0 &&
	    wall_now() - in->wall_start > in->opts.max_wall_s)
		return fs_error_set(err, FS_ERR_SOLVER, "the run went over its "
				    "wall-clock budget run.max_wall = %g s before t = "
				    "%.6g s; raise run.max_wall or shorten the run",
				    in->opts.max_wall_s, tout);
	while (in->t < tout - time_eps(tout)) {
		fs_status s = over_budget(in, tout, err);
		if (s)
			return s;
		if (in->at_breakpoint) {
			in->at_breakpoint = false;
			in->restarts++;
			s = restart(in, segment_end(in), err);
		}
		if (!s)
			s = one_step(in, tout, err);
		if (s)
			return s;
	}
	if (fabs(in->t - tout) <= time_eps(tout)) {
		memcpy(y, N_VGetArrayPointer(in->y), sizeof(double) * (size_t)in->n);
		return FS_OK;
	}
	N_VSetArrayPointer(y, in->out);
	int rc = CVodeGetDky(in->cv, tout, 0, in->out);
	if (rc)
		return fs_error_set(err, FS_ERR_SOLVER,
			"CVODE interpolation at t = %.6g s failed (flag %d)", tout, rc);
	return FS_OK;
}

void fs_integ_get_stats(const fs_integ *in, fs_integ_stats *st)
{
	long v;
	memset(st, 0, sizeof *st);
	CVodeGetNumSteps(in->cv, &v), st->steps = in->steps_before + v;
	CVodeGetNumRhsEvals(in->cv, &v), st->rhs_evals = in->rhs_before + v;
	CVodeGetNumJacEvals(in->cv, &v), st->jac_evals = in->jac_before + v;
	CVodeGetNumLinSolvSetups(in->cv, &v), st->lin_setups = in->lsetup_before + v;
	CVodeGetNumErrTestFails(in->cv, &v), st->err_test_fails = in->etf_before + v;
	st->restarts = in->restarts;
}

void fs_integ_free(fs_integ **pin)
{
	if (!pin || !*pin)
		return;
	fs_integ *in = *pin;
	if (in->cv)
		CVodeFree(&in->cv);
	if (in->LS)
		SUNLinSolFree(in->LS);
	if (in->A)
		SUNMatDestroy(in->A);
	if (in->y)
		N_VDestroy(in->y);
	if (in->out)
		N_VDestroy(in->out);
	if (in->ctx)
		SUNContext_Free(&in->ctx);
	free(in->jbuf);
	free(in->bp);
	free(in);
	*pin = NULL;
}
