/*
 * run.h - one simulated firing: builds the system of a mode, integrates it
 * from rest with the exact discrete stepper (discrete.h) or CVODE
 * (run.integrator), samples every output channel at run.output_rate into a
 * trace, and reduces the trace to the run summary and the checks.
 *
 * Step-level: fs_run_step advances one output sample, so a front end can
 * show progress and cancel; fs_run_all loops with a cancel flag.
 */
#ifndef FS_RUN_H
#define FS_RUN_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "sim/integrate.h"
#include "model/metric.h"
#include "sim/system.h"

typedef struct {
	int n_ch;
	size_t n_samples, capacity;
	double *data; /* row-major: sample i, channel j at data[i * n_ch + j] */
} fs_trace;

typedef struct {
	double x0_pp;          /* peak-to-peak actuator position, length    */
	double x0_max_abs;     /* largest |x0|                              */
	double x0_final;       /* x0 at the end                             */
	double F_max;          /* largest strut force                       */
	double T_ind_err_max;  /* max |T_ind − T|                           */
	double T_ind_err_rel;  /* T_ind_err_max / peak T                    */
	double xm_pp;          /* peak-to-peak motor position               */
	double x0_final_abs;   /* |x0_final|: the actuator ends where it began */
	double drift_amplitude;/* largest excursion of the low-passed x0 about
				  its late mean: the low-frequency stabilizer-
				  mode drift (Figure 7-14)                    */
	double drift_signed;   /* that excursion with its sign (Figure B-7)    */
	double x0_pp_rec;      /* x0 peak to peak as a first-order recorder of
				  run.record_filter Hz draws it (x0_pp when
				  there is no filter)                         */
	double settle_time;    /* s after which |x0 − x0_final| stays within
				  FS_SETTLE_FRACTION of x0_pp               */
	double impulse;        /* ∫T dt over the run, force*s               */
	double duration;       /* s simulated                               */
	size_t samples;
	double wall_ms;        /* wall time of the integration (discrete: with
				  its discretisation)                        */
	fs_integ_stats stats;  /* CVODE's counters; discrete: steps only    */
	fs_integrator integrator;
	int mass_nodes;        /* discrete: masses discretised at           */
	int off_grid;          /* discrete: breakpoints inside a sample     */
	long expms;            /* discrete: matrix exponentials             */
	double mass_err;       /* discrete: largest checked per-step
				  transition error of the mass update       */
	double mass_step_tol;  /* discrete: its bound, mass_tol / N_burn   */
	/* divergence: the run left its bounds (|x0| beyond live.stroke, the
	   actuator's travel, or not finite) and x0's envelope grew over each
	   of the last FS_RUN_GROWTH_LAST of FS_RUN_GROWTH_WINDOWS windows,
	   exponentially (its log growth over the last two windows at least
	   FS_RUN_GROWTH_EXP of that over two windows four before; the drift
	   of the neutral mode, polynomial in t, slows as 1/t and is not
	   reported): the other figures then mean nothing */
	bool unstable;
	double growth_per_s;   /* the envelope's growth rate, ln(e2/e1)/dt, 1/s */
	double left_bounds_t;  /* s: first |x0| beyond bound (NaN: never)      */
	double bound;          /* that bound, length (live.stroke)             */
} fs_summary;

/* The divergence test's windows (equal parts of the run) and how many of
 * the last must each have a larger |x0| envelope than the one before. */
#define FS_RUN_GROWTH_WINDOWS 16
#define FS_RUN_GROWTH_LAST 3
#define FS_RUN_GROWTH_EXP 0.9

/* Window of the moving average that separates the stabilizer-mode drift
 * (a few Hz) from the vehicle modes (tens of Hz and up), s. */
#define FS_DRIFT_WINDOW_S 0.02
#define FS_SETTLE_FRACTION 0.05

typedef struct fs_run fs_run;

fs_status fs_run_create(const fs_config *cfg, fs_mode mode,
			fs_run **out /* OUT */, fs_error *err);
void fs_run_free(fs_run **run);

/* What the trace keeps.  A caller that needs only the summary (check,
 * sweep, tune, mc, `run` without a trace output) asks for
 * FS_RUN_KEEP_SUMMARY: the trace then holds the latest sample only, and
 * the run keeps the x0 column and a running reduction (fs_reduce) of the
 * rest, so a 3 s firing at 10 kHz touches 240 kB instead of a few MB
 * (first-touch page faults, not arithmetic, were most of its cost).  The
 * summary is the same to the last bit.  FS_RUN_KEEP_LATEST keeps the
 * latest sample only, for a caller that reduces each sample as it comes
 * (fidelity.h); fs_run_summary then sees that one sample. */
typedef enum {
	FS_RUN_KEEP_TRACE,   /* every sample, every channel (the default)  */
	FS_RUN_KEEP_SUMMARY, /* what fs_run_summary needs                  */
	FS_RUN_KEEP_LATEST,  /* the latest sample                          */
} fs_run_keep;

/* fs_run_create with what the trace keeps; the memory limit
 * (run.max_memory) is checked against what that takes. */
fs_status fs_run_create_keep(const fs_config *cfg, fs_mode mode, fs_run_keep keep,
			     fs_run **out /* OUT */, fs_error *err);

/* Changes what the trace keeps, before the first fs_run_step (FS_ERR_INPUT
 * after); the memory limit is checked again. */
fs_status fs_run_set_keep(fs_run *run, fs_run_keep keep, fs_error *err);

/* Advances by one output sample (the first call records t = 0). */
fs_status fs_run_step(fs_run *run, fs_error *err);
bool fs_run_done(const fs_run *run);
/* Runs to the end; stops with FS_ERR_CANCELLED when *cancel becomes
 * non-zero (cancel may be NULL), keeping the samples so far. */
fs_status fs_run_all(fs_run *run, volatile const int *cancel, fs_error *err);

const fs_trace *fs_run_trace(const fs_run *run);
const fs_system *fs_run_system(const fs_run *run);
/* The state y at the last recorded sample (fs_system_dim entries; the
 * system's layout, see fs_system_state_index); owned by the run. */
const double *fs_run_state(const fs_run *run);
/* Summary of the samples so far. */
void fs_run_summary(const fs_run *run, fs_summary *out /* OUT */);

/* The running part of a summary: extremes, the T_ind error and the
 * trapezoid impulse over rows of channels ch[] = x0, x_m, F, T, T_ind
 * (t is channel 0).  fs_trace_summary and a FS_RUN_KEEP_SUMMARY run share
 * it. */
typedef struct {
	double x0_lo, x0_hi, xm_lo, xm_hi, F_hi, T_err;
	double impulse, t_last, T_last, x0_last;
	size_t n;
} fs_reduce;

void fs_reduce_init(fs_reduce *a /* OUT */);
void fs_reduce_row(fs_reduce *a, const double *row, const int ch[5]);

/* The same summary of any trace (the live loop's): ch[] gives the
 * channels x0, x_m, F, T, T_ind (in that order), t is channel 0, dt_s the
 * sample period and thrust_peak the peak for T_ind_err_rel.  wall_ms and
 * stats are left 0, x0_pp_rec is x0_pp (no recorder filter). */
void fs_trace_summary(const fs_trace *tr, const int ch[5], double dt_s,
		      double thrust_peak, fs_summary *out /* OUT */);

/* Value of a summary metric by name (metric.h's list, the rows with
 * from_summary); false when unknown or not a summary metric. */
bool fs_summary_metric(const fs_summary *s, const char *name,
		       double *value /* OUT */);

/* Check results: passed[i] for cfg->checks[i], values[i] the metric. */
typedef struct {
	int n;
	bool passed[FS_MAX_CHECKS];
	double value[FS_MAX_CHECKS];
	bool all_passed;
} fs_check_result;

/* Evaluates cfg's checks on summary s; FS_ERR_INPUT if a check names an
 * unknown metric. */
fs_status fs_checks_eval(const fs_config *cfg, const fs_summary *s,
			 fs_check_result *out /* OUT */, fs_error *err);

#endif
