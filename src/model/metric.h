/*
 * metric.h - the run metrics: the one list of names that checks, sweeps,
 * tuning, the CLI and the TUI read, each with its unit class and what it
 * is.  A preset names metrics (checks, sweep.metrics, uncertainty.metrics)
 * and is checked against this list as it is read; the run reads a
 * summary's value by it (fs_summary_metric, run.h).
 */
#ifndef FS_METRIC_H
#define FS_METRIC_H

#include <stdbool.h>
#include <stddef.h>

/* X(member of fs_summary (run.h), unit class, what it is): every metric
 * but "stable" reads the summary. */
#define FS_SUMMARY_METRICS(X)                                                \
	X(x0_pp, "length", "actuator position x0, peak to peak")              \
	X(x0_pp_rec, "length", "x0 p-p as the run.record_filter recorder draws it") \
	X(x0_max_abs, "length", "largest |x0|")                                 \
	X(x0_final, "length", "x0 at the end")                                  \
	X(x0_final_abs, "length", "|x0| at the end")                            \
	X(drift_amplitude, "length", "low-frequency excursion of x0")          \
	X(drift_signed, "length", "that excursion with its sign")               \
	X(settle_time, "s", "time after which x0 stays within 5 % of its p-p")  \
	X(F_max, "force", "largest strut force F")                              \
	X(T_ind_err_max, "force", "largest |T_ind - T|")                        \
	X(T_ind_err_rel, "", "T_ind_err_max / peak thrust")                     \
	X(impulse, "force*s", "impulse of the thrust over the run")             \
	X(xm_pp, "length", "motor position, peak to peak")                      \
	X(duration, "s", "time simulated")                                      \
	X(samples, "", "output samples")                                        \
	X(wall_ms, "ms", "wall time of the integration")

typedef struct {
	const char *name;
	const char *unit;      /* unit class for fs_units_name, "s", "ms", "" */
	const char *what;      /* one line                                 */
	bool from_summary;     /* false: computed by the sweep ("stable")  */
} fs_metric_info;

/* Every metric, *n of them. */
const fs_metric_info *fs_metrics(size_t *n /* OUT */);
/* The metric named name, or NULL. */
const fs_metric_info *fs_metric_find(const char *name);

/* Space-separated names of the summary metrics (checks, tuning), and of
 * every metric (sweeps), for messages and completion. */
const char *fs_summary_metric_names(void);
const char *fs_metric_names(void);

/* The sweep's stability metric (modes of the stand, no run). */
#define FS_METRIC_STABLE "stable"

#endif
