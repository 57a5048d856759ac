/*
 * sweep.h - parameter grids over any numeric preset field by its dotted path
 * (Appendix B Figures B-3 to B-7, Figures 7-13 and 7-14 by potentiometer in
 * Kroeger's day).  One or two (or more) axes, each a START:STOP:N range or
 * a list; the points run on worker threads, each on its own copy of the
 * configuration, so the results do not depend on the thread count.  Step
 * level: a cancel flag stops the workers after their current run and keeps
 * every finished point.
 */
#ifndef FS_SWEEP_H
#define FS_SWEEP_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

#define FS_SWEEP_MAX_AXES 4
#define FS_SWEEP_MAX_METRICS 16
#define FS_SWEEP_PATH_MAX 128

typedef struct {
	char path[FS_SWEEP_PATH_MAX]; /* dotted path, as fs_preset_set takes */
	size_t n;
	double *values;               /* owned                               */
} fs_sweep_axis;

/* Parses "PATH=START:STOP:N" or "PATH=v1,v2,..." into axis (values
 * allocated; release with fs_sweep_axis_clear).  PATH may chain fields,
 * "P1=P2=START:STOP:N", to move them together (fs_preset_set). */
fs_status fs_sweep_axis_parse(const char *text, fs_sweep_axis *axis /* OUT */,
			      fs_error *err);
/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void fs_sweep_axis_clear(fs_sweep_axis *axis);

/* Metric names a sweep can report: every run summary metric, plus
 * "stable" (1 when every mode of the stand decays, from modes.h). */
bool fs_sweep_metric_known(const char *name);

typedef struct fs_sweep fs_sweep;

/* A sweep of base over the axes (copied) reporting the metrics.  Each
 * point's configuration is checked when it runs; a bad value fails that
 * point with its message (fs_sweep_point_error). */
fs_status fs_sweep_create(const fs_config *base, const fs_sweep_axis *axes,
			  int n_axes, const char *const *metrics, int n_metrics,
			  fs_sweep **out /* OUT */, fs_error *err);
void fs_sweep_free(fs_sweep **sw);

/* Called from worker threads (serialised) after each point. */
typedef void (*fs_sweep_progress_fn)(size_t done, size_t total, void *ud);

/* Runs every point on n_threads threads (0 = as many as cores).  Stops
 * early with FS_ERR_CANCELLED when *cancel becomes non-zero. */
fs_status fs_sweep_run(fs_sweep *sw, int n_threads, volatile const int *cancel,
		       fs_sweep_progress_fn progress, void *ud, fs_error *err);

/* Restricts fs_sweep_run to points lo .. hi-1 (default: all), for a run
 * split across processes (the MPI front end). */
fs_status fs_sweep_set_range(fs_sweep *sw, size_t lo, size_t hi, fs_error *err);
/* Stores point i's metrics computed elsewhere, or error (not NULL) for a
 * point that failed. */
fs_status fs_sweep_put(fs_sweep *sw, size_t i, const double *values,
		       const char *error, fs_error *err);
/* Estimates the sweep on n_threads (0 = cores) before it runs: *bytes for
 * the results plus one run's output per thread, *seconds of wall time
 * from one timed probe run of the first point (its result is discarded),
 * times the points, over the threads.  A probe that fails is not an
 * error (the point will fail the same way, with its message): the time is
 * then the output's lower bound. */
fs_status fs_sweep_estimate(fs_sweep *sw, int n_threads, double *bytes /* OUT */,
			    double *seconds /* OUT */, fs_error *err);

size_t fs_sweep_n_points(const fs_sweep *sw);
int fs_sweep_n_axes(const fs_sweep *sw);
int fs_sweep_n_metrics(const fs_sweep *sw);
const char *fs_sweep_axis_path(const fs_sweep *sw, int a);
const char *fs_sweep_metric_name(const fs_sweep *sw, int m);
/* Value of axis a at point i (grid order: the first axis varies slowest). */
double fs_sweep_param(const fs_sweep *sw, size_t i, int a);
/* Metric m at point i; NAN when the point did not run or failed. */
double fs_sweep_metric(const fs_sweep *sw, size_t i, int m);
bool fs_sweep_point_done(const fs_sweep *sw, size_t i);
/* The message of a failed point, or NULL. */
const char *fs_sweep_point_error(const fs_sweep *sw, size_t i);

#endif
