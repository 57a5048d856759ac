/*
 * sweep.c - threaded parameter grids (sweep.h).
 */
#include "engines/sweep.h"

#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "model/field.h"
#include "analysis/modes.h"
#include "sim/run.h"

#define FS_SWEEP_MAX_POINTS 10000000

struct fs_sweep {
	fs_config base;
	int n_axes, n_metrics;
	fs_sweep_axis axes[FS_SWEEP_MAX_AXES];
	fs_field_target targets[FS_SWEEP_MAX_AXES]; /* each axis's fields   */
	char metrics[FS_SWEEP_MAX_METRICS][FS_NAME_MAX];
	size_t n_points;
	double *values;  /* n_points x n_metrics                         */
	bool *done;
	char **errors;   /* per point, NULL unless it failed             */
	/* work distribution */
	pthread_mutex_t lock;
	size_t next, n_done;
	size_t lo, hi;   /* the points fs_sweep_run runs (fs_sweep_set_range) */
	volatile const int *cancel;
	fs_sweep_progress_fn progress;
	void *ud;
};

static fs_status parse_range(const char *v, fs_sweep_axis *a, fs_error *err)
{
	char *e1, *e2, *e3;
	double lo = strtod(v, &e1);
	if (*e1 != ':')
		return FS_ERR_RANGE;
	double hi = strtod(e1 + 1, &e2);
	long n = *e2 == ':' ? strtol(e2 + 1, &e3, 10) : 0;
	if (e2 == e1 + 1 || *e2 != ':' || *e3 || n < 1 || n > 100000 ||
	    !isfinite(lo) || !isfinite(hi))
		return fs_error_set(err, FS_ERR_INPUT,
			"--param %s=%s: expected START:STOP:N with 1 <= N <= 100000",
			a->path, v);
	a->n = (size_t)n;
	a->values = malloc(sizeof(double) * a->n);
	if (!a->values)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	for (size_t i = 0; i < a->n; i++)
		a->values[i] = n == 1 ? lo : lo + (hi - lo) * (double)i / (double)(n - 1);
	return FS_OK;
}

static fs_status parse_list(const char *v, fs_sweep_axis *a, fs_error *err)
{
	size_t cap = 1;
	for (const char *p = v; *p; p++)
		cap += *p == ',';
	a->values = malloc(sizeof(double) * cap);
	if (!a->values)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	a->n = 0;
	const char *p = v;
	for (;;) {
		char *end;
		errno = 0;
		double x = strtod(p, &end);
		if (end == p || (*end && *end != ',') || !isfinite(x) || errno)
			return fs_error_set(err, FS_ERR_INPUT,
				"--param %s=%s: expected START:STOP:N or a list "
				"v1,v2,... of numbers", a->path, v);
		a->values[a->n++] = x;
		if (!*end)
			return FS_OK;
		p = end + 1;
	}
}

fs_status fs_sweep_axis_parse(const char *text, fs_sweep_axis *a, fs_error *err)
{
	memset(a, 0, sizeof *a);
	/* the last '=' ends the path: "thrust.rise=thrust.fall=A:B:N" moves
	   both fields together (fs_field_assign) */
	const char *eq = strrchr(text, '=');
	if (!eq || eq == text || (size_t)(eq - text) >= sizeof a->path)
		return fs_error_set(err, FS_ERR_INPUT,
			"--param '%s': expected PATH=START:STOP:N or PATH=v1,v2,...",
			text);
	memcpy(a->path, text, (size_t)(eq - text));
	fs_status s = parse_range(eq + 1, a, err);
	if (s == FS_ERR_RANGE)
		s = parse_list(eq + 1, a, err);
	if (s)
		fs_sweep_axis_clear(a);
	return s;
}

void fs_sweep_axis_clear(fs_sweep_axis *a)
{
	free(a->values);
	a->values = NULL;
	a->n = 0;
}

bool fs_sweep_metric_known(const char *name)
{
	return fs_metric_find(name) != NULL;
}

/* Checks that the path is a field --param accepts with its first value,
 * on a scratch copy (the message names --param). */
static fs_status check_path(const fs_config *base, const fs_sweep_axis *a,
			    fs_error *err)
{
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	*c = *base;
	char buf[FS_SWEEP_PATH_MAX + 40];
	snprintf(buf, sizeof buf, "%s=%.17g", a->path, a->values[0]);
	fs_status s = fs_field_assign(c, buf, "--param", err);
	free(c);
	return s;
}

static fs_status init_axes(fs_sweep *sw, const fs_sweep_axis *axes, int n,
			   fs_error *err)
{
	if (n < 1 || n > FS_SWEEP_MAX_AXES)
		return fs_error_set(err, FS_ERR_INPUT,
			"sweep: give 1 to %d --param axes", FS_SWEEP_MAX_AXES);
	sw->n_points = 1;
	for (int i = 0; i < n; i++) {
		fs_status s = check_path(&sw->base, &axes[i], err);
		if (!s)
			s = fs_field_target_resolve(&sw->base, axes[i].path,
						    &sw->targets[i], err);
		if (s)
			return s;
		sw->axes[i] = axes[i];
		sw->axes[i].values = malloc(sizeof(double) * axes[i].n);
		if (!sw->axes[i].values)
			return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		memcpy(sw->axes[i].values, axes[i].values, sizeof(double) * axes[i].n);
		sw->n_axes = i + 1;
		sw->n_points *= axes[i].n;
		if (sw->n_points > FS_SWEEP_MAX_POINTS)
			return fs_error_set(err, FS_ERR_INPUT,
				"sweep: more than %d points", FS_SWEEP_MAX_POINTS);
	}
	return FS_OK;
}

static fs_status init_metrics(fs_sweep *sw, const char *const *m, int n,
			      fs_error *err)
{
	if (n < 1 || n > FS_SWEEP_MAX_METRICS)
		return fs_error_set(err, FS_ERR_INPUT,
			"sweep: give 1 to %d metrics", FS_SWEEP_MAX_METRICS);
	for (int i = 0; i < n; i++) {
		if (!fs_sweep_metric_known(m[i]))
			return fs_error_set(err, FS_ERR_INPUT,
				"--metric %s: unknown metric (one of: %s)", m[i],
				fs_metric_names());
		snprintf(sw->metrics[i], FS_NAME_MAX, "%s", m[i]);
	}
	sw->n_metrics = n;
	return FS_OK;
}

fs_status fs_sweep_create(const fs_config *base, const fs_sweep_axis *axes,
			  int n_axes, const char *const *metrics, int n_metrics,
			  fs_sweep **out, fs_error *err)
{
	*out = NULL;
	fs_sweep *sw = calloc(1, sizeof *sw);
	if (!sw)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	sw->base = *base;
	pthread_mutex_init(&sw->lock, NULL);
	fs_status s = init_axes(sw, axes, n_axes, err);
	if (!s)
		s = init_metrics(sw, metrics, n_metrics, err);
	if (!s) {
		sw->values = malloc(sizeof(double) * sw->n_points * (size_t)sw->n_metrics);
		sw->done = calloc(sw->n_points, sizeof(bool));
		sw->errors = calloc(sw->n_points, sizeof(char *));
		if (!sw->values || !sw->done || !sw->errors)
			s = fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		for (size_t i = 0; !s && i < sw->n_points * (size_t)sw->n_metrics; i++)
			sw->values[i] = NAN;
		sw->hi = sw->n_points;
	}
	if (s) {
		fs_sweep_free(&sw);
		return s;
	}
	*out = sw;
	return FS_OK;
}

void fs_sweep_free(fs_sweep **p)
{
	if (!p || !*p)
		return;
	fs_sweep *sw = *p;
	for (int i = 0; i < sw->n_axes; i++)
		fs_sweep_axis_clear(&sw->axes[i]);
	for (size_t i = 0; sw->errors && i < sw->n_points; i++)
		free(sw->errors[i]);
	free(sw->errors);
	free(sw->values);
	free(sw->done);
	pthread_mutex_destroy(&sw->lock);
	free(sw);
	*p = NULL;
}

double fs_sweep_param(const fs_sweep *sw, size_t i, int a)
{
	size_t stride = 1;
	for (int k = sw->n_axes - 1; k > a; k--)
		stride *= sw->axes[k].n;
	return sw->axes[a].values[(i / stride) % sw->axes[a].n];
}

/* 1 when every non-rigid mode of the stand decays and none is rigid. */
static fs_status stable_metric(const fs_config *c, double *v, fs_error *err)
{
	fs_mode_list l;
	fs_status s = fs_modes_compute(c, c->run.mode, 0, 1e-6, &l, err);
	if (s)
		return s;
	*v = 1;
	for (size_t i = 0; i < l.n; i++)
		if (l.mode[i].kind == FS_MODE_KIND_RIGID || l.mode[i].re >= 0)
			*v = 0;
	fs_modes_clear(&l);
	return FS_OK;
}

static bool wants_run(const fs_sweep *sw)
{
	for (int m = 0; m < sw->n_metrics; m++)
		if (strcmp(sw->metrics[m], FS_METRIC_STABLE))
			return true;
	return false;
}

/* One point on its own configuration copy c (scratch owned by the worker). */
static fs_status run_point(fs_sweep *sw, size_t i, fs_config *c, double *out,
			   fs_error *err)
{
	*c = sw->base;
	fs_status s = FS_OK;
	for (int a = 0; !s && a < sw->n_axes; a++)
		s = fs_field_target_set(c, &sw->targets[a], fs_sweep_param(sw, i, a),
					err);
	if (!s)
		s = fs_config_finish(c, err);
	fs_summary sum;
	fs_run *r = NULL;
	if (!s && wants_run(sw)) {
		s = fs_run_create_keep(c, c->run.mode, FS_RUN_KEEP_SUMMARY, &r, err);
		if (!s)
			s = fs_run_all(r, sw->cancel, err);
		if (!s)
			fs_run_summary(r, &sum);
		fs_run_free(&r);
	}
	for (int m = 0; !s && m < sw->n_metrics; m++) {
		if (!strcmp(sw->metrics[m], FS_METRIC_STABLE))
			s = stable_metric(c, &out[m], err);
		else
			fs_summary_metric(&sum, sw->metrics[m], &out[m]);
	}
	return s;
}

static void *worker(void *arg)
{
	fs_sweep *sw = arg;
	fs_config *c = malloc(sizeof *c);
	double out[FS_SWEEP_MAX_METRICS];
	for (;;) {
		pthread_mutex_lock(&sw->lock);
		size_t i = sw->next < sw->hi && !(sw->cancel && *sw->cancel)
			   ? sw->next++ : sw->hi;
		pthread_mutex_unlock(&sw->lock);
		if (i >= sw->hi)
			break;
		if (!c) { /* no scratch configuration: fail the point, say why */
			pthread_mutex_lock(&sw->lock);
			sw->errors[i] = strdup("out of memory");
			sw->n_done++;
			pthread_mutex_unlock(&sw->lock);
			continue;
		}
		fs_error err;
		fs_error_clear(&err);
		fs_status s = run_point(sw, i, c, out, &err);
		pthread_mutex_lock(&sw->lock);
		if (!s) {
			memcpy(sw->values + i * (size_t)sw->n_metrics, out,
			       sizeof(double) * (size_t)sw->n_metrics);
			sw->done[i] = true;
		} else if (s != FS_ERR_CANCELLED) {
			sw->errors[i] = strdup(err.msg);
		}
		sw->n_done++;
		if (sw->progress)
			sw->progress(sw->n_done, sw->hi - sw->lo, sw->ud);
		pthread_mutex_unlock(&sw->lock);
	}
	free(c);
	return NULL;
}

static int thread_count(const fs_sweep *sw, int n_threads)
{
	if (n_threads <= 0) {
		long cores = sysconf(_SC_NPROCESSORS_ONLN);
		n_threads = cores > 0 ? (int)cores : 1;
	}
	if ((size_t)n_threads > sw->hi - sw->lo)
		n_threads = sw->hi > sw->lo ? (int)(sw->hi - sw->lo) : 1;
	if (n_threads > 256)
		n_threads = 256;
	return n_threads;
}

static double wall_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

fs_status fs_sweep_estimate(fs_sweep *sw, int n_threads, double *bytes,
			    double *seconds, fs_error *err)
{
	int th = thread_count(sw, n_threads);
	const fs_run_spec *r = &sw->base.run;
	double samples = floor(r->duration_s * r->output_rate_hz) + 1;
	double channels = sw->base.model.n_masses + 9; /* t, T, F, T_ind, x0, ... */
	double per_run = wants_run(sw) ? samples * channels * sizeof(double) : 0;
	*bytes = (double)sw->n_points * ((double)sw->n_metrics * sizeof(double) +
					 sizeof(bool) + sizeof(char *)) +
		 th * (per_run + sizeof(fs_config));
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	double out[FS_SWEEP_MAX_METRICS], t0 = wall_s();
	fs_error perr;
	fs_status s = run_point(sw, 0, c, out, &perr);
	double t1 = wall_s() - t0;
	free(c);
	if (s)
		t1 = wants_run(sw) ? samples * 1e-6 : 0;
	*seconds = t1 * (double)sw->n_points / th;
	return FS_OK;
}

fs_status fs_sweep_run(fs_sweep *sw, int n_threads, volatile const int *cancel,
		       fs_sweep_progress_fn progress, void *ud, fs_error *err)
{
	n_threads = thread_count(sw, n_threads);
	/* GSL's default handler aborts; the core checks every GSL status, and
	   the handler is one global that threads must not toggle under each
	   other, so it is switched off for good here */
	fs_gsl_errors_off();
	sw->cancel = cancel;
	sw->progress = progress;
	sw->ud = ud;
	sw->next = sw->lo;
	sw->n_done = 0;
	pthread_t th[256];
	int started = 0;
	for (int t = 0; t < n_threads && sw->hi > sw->lo; t++, started++)
		if (pthread_create(&th[t], NULL, worker, sw))
			break;
	if (!started && sw->hi > sw->lo)
		worker(sw); /* no threads to be had: run here */
	for (int t = 0; t < started; t++)
		pthread_join(th[t], NULL);
	if (cancel && *cancel) {
		size_t finished = 0;
		for (size_t i = 0; i < sw->n_points; i++)
			finished += sw->done[i];
		return fs_error_set(err, FS_ERR_CANCELLED,
			"sweep cancelled: %zu of %zu points finished", finished,
			sw->n_points);
	}
	return FS_OK;
}

size_t fs_sweep_n_points(const fs_sweep *sw) { return sw->n_points; }
int fs_sweep_n_axes(const fs_sweep *sw) { return sw->n_axes; }
int fs_sweep_n_metrics(const fs_sweep *sw) { return sw->n_metrics; }
const char *fs_sweep_axis_path(const fs_sweep *sw, int a) { return sw->axes[a].path; }
const char *fs_sweep_metric_name(const fs_sweep *sw, int m) { return sw->metrics[m]; }

double fs_sweep_metric(const fs_sweep *sw, size_t i, int m)
{
	return sw->values[i * (size_t)sw->n_metrics + (size_t)m];
}

bool fs_sweep_point_done(const fs_sweep *sw, size_t i) { return sw->done[i]; }

const char *fs_sweep_point_error(const fs_sweep *sw, size_t i)
{
	return sw->errors[i];
}

fs_status fs_sweep_set_range(fs_sweep *sw, size_t lo, size_t hi, fs_error *err)
{
	if (lo > hi || hi > sw->n_points)
		return fs_error_set(err, FS_ERR_RANGE, "sweep: range %zu..%zu outside "
				    "0..%zu", lo, hi, sw->n_points);
	sw->lo = lo;
	sw->hi = hi;
	return FS_OK;
}

fs_status fs_sweep_put(fs_sweep *sw, size_t i, const double *values,
		       const char *error, fs_error *err)
{
	if (i >= sw->n_points)
		return fs_error_set(err, FS_ERR_RANGE, "sweep: point %zu of %zu", i,
				    sw->n_points);
	free(sw->errors[i]);
	sw->errors[i] = NULL;
	sw->done[i] = false;
	if (error)
		return (sw->errors[i] = strdup(error)) ? FS_OK
		       : fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	memcpy(sw->values + i * (size_t)sw->n_metrics, values,
	       sizeof(double) * (size_t)sw->n_metrics);
	sw->done[i] = true;
	return FS_OK;
}
