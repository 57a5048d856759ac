/*
 * cmd_sweep.c - `flightstand sweep`: a grid of runs over preset fields by
 * dotted path, on all cores, with progress on a terminal and Ctrl-C that
 * stops cleanly and keeps the finished points.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "sim/run.h"
#include "base/units.h"
#include "cli/cli_mpi.h"
#include "cli/json.h"
#include "engines/sweep.h"

/* A sweep estimated to take longer is refused unless --max-time allows it. */
#define SWEEP_MAX_TIME_S 3600.0

typedef struct {
	const char *preset, *csv, *json, *metric_list;
	cli_list params; /* --param, repeatable */
	int threads;
	double max_time; /* --max-time: the estimate allowed, s (0: default) */
} sweep_args;

extern const cli_cmd cli_cmd_sweep;

static int usage_error(const char *what)
{
	return cli_usage_error(&cli_cmd_sweep, what);
}

static const cli_opt sweep_options[] = {
	CLI_LIST("--param", sweep_args, params, "PATH=START:STOP:N|PATH=v1,v2,...",
		 "an axis of the grid over a preset field (repeatable; default: the "
		 "preset's sweep:)"),
	CLI_STRING("--metric", sweep_args, metric_list, "M[,M...]", "the run metrics "
		   "to tabulate (default: the preset's sweep.metrics)"),
	CLI_NUMBER("--max-time", sweep_args, max_time, "S", 0, HUGE_VAL, CLI_F_LO_OPEN,
		   "expected seconds > 0", "refuse a sweep estimated to take longer "
		   "(default 3600 s; one timed probe run, times the points, over the "
		   "threads)"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, sweep_args *a)
{
	memset(a, 0, sizeof *a);
	a->csv = co->csv;
	a->json = co->json;
	a->threads = co->threads;
	cli_list ops;
	int rc = cli_parse(&cli_cmd_sweep, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (a->params.n > FS_SWEEP_MAX_AXES)
		return usage_error("too many --param axes");
	if (ops.n > 1) {
		char msg[256];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[1]);
		return usage_error(msg);
	}
	a->preset = ops.n ? ops.v[0] : NULL;
	return a->preset ? CLI_OK : usage_error("missing PRESET file");
}

/* Splits "a,b,c" into names (pointers into buf). */
static int split_metrics(const char *list, char *buf, size_t cap,
			 const char **names)
{
	snprintf(buf, cap, "%s", list);
	int n = 0;
	for (char *tok = strtok(buf, ","); tok && n < FS_SWEEP_MAX_METRICS;
	     tok = strtok(NULL, ","))
		names[n++] = tok;
	return n;
}

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

/* "sweep: 120/861 points, 45.2 points/s, 16 s left" on a terminal; ud is
 * the start time (double *). */
static void progress(size_t done, size_t total, void *ud)
{
	double dt = now_s() - *(const double *)ud;
	double rate = dt > 0 ? (double)done / dt : 0;
	fprintf(stderr, "\rsweep: %zu/%zu points", done, total);
	if (rate > 0)
		fprintf(stderr, ", %.1f points/s, %.0f s left  ", rate,
			(double)(total - done) / rate);
	if (done == total)
		fputc('\n', stderr);
}

static void write_csv(FILE *fp, const fs_sweep *sw)
{
	int na = fs_sweep_n_axes(sw), nm = fs_sweep_n_metrics(sw);
	for (int a = 0; a < na; a++)
		fprintf(fp, "%s%s", a ? "," : "", fs_sweep_axis_path(sw, a));
	for (int m = 0; m < nm; m++)
		fprintf(fp, ",%s", fs_sweep_metric_name(sw, m));
	fputc('\n', fp);
	for (size_t i = 0; i < fs_sweep_n_points(sw); i++) {
		if (!fs_sweep_point_done(sw, i))
			continue;
		for (int a = 0; a < na; a++)
			fprintf(fp, "%s%.10g", a ? "," : "", fs_sweep_param(sw, i, a));
		for (int m = 0; m < nm; m++)
			fprintf(fp, ",%.10g", fs_sweep_metric(sw, i, m));
		fputc('\n', fp);
	}
}

static void write_json(FILE *fp, const fs_sweep *sw, const char *preset)
{
	int na = fs_sweep_n_axes(sw), nm = fs_sweep_n_metrics(sw);
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", preset);
	json_arr_open(&w, "points");
	for (size_t i = 0; i < fs_sweep_n_points(sw); i++) {
		json_obj_open(&w, NULL);
		json_obj_open(&w, "params");
		for (int a = 0; a < na; a++)
			json_num(&w, fs_sweep_axis_path(sw, a), fs_sweep_param(sw, i, a));
		json_obj_close(&w);
		json_obj_open(&w, "metrics");
		for (int m = 0; m < nm; m++)
			json_num(&w, fs_sweep_metric_name(sw, m), fs_sweep_metric(sw, i, m));
		json_obj_close(&w);
		if (fs_sweep_point_error(sw, i))
			json_str(&w, "error", fs_sweep_point_error(sw, i));
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

static void print_table(const fs_sweep *sw)
{
	int na = fs_sweep_n_axes(sw), nm = fs_sweep_n_metrics(sw);
	for (int a = 0; a < na; a++)
		printf("%16s", fs_sweep_axis_path(sw, a));
	for (int m = 0; m < nm; m++)
		printf("%16s", fs_sweep_metric_name(sw, m));
	putchar('\n');
	for (size_t i = 0; i < fs_sweep_n_points(sw); i++) {
		for (int a = 0; a < na; a++)
			printf("%16.6g", fs_sweep_param(sw, i, a));
		for (int m = 0; m < nm; m++)
			printf("%16.6g", fs_sweep_metric(sw, i, m));
		if (fs_sweep_point_error(sw, i))
			printf("  %s", fs_sweep_point_error(sw, i));
		putchar('\n');
	}
}

/* One panel a metric (up to PLOT_MAX_PANELS) against the first axis; with
 * a second axis, one line per value of it (the first PLOT_MAX_SERIES) at
 * the first value of any further axis.  Points not run are left out. */
typedef struct {
	double *x, *y;
	size_t n;
} plot_buf;

static void sort_by_x(plot_buf *b)
{
	for (size_t i = 1; i < b->n; i++)
		for (size_t j = i; j > 0 && b->x[j - 1] > b->x[j]; j--) {
			double t = b->x[j]; b->x[j] = b->x[j - 1]; b->x[j - 1] = t;
			t = b->y[j]; b->y[j] = b->y[j - 1]; b->y[j - 1] = t;
		}
}

/* The distinct values of axis a (at most max) into v; their count. */
static int axis_values(const fs_sweep *sw, int a, double *v, int max)
{
	int n = 0;
	for (size_t i = 0; i < fs_sweep_n_points(sw) && a < fs_sweep_n_axes(sw); i++) {
		double p = fs_sweep_param(sw, i, a);
		int k = 0;
		while (k < n && v[k] != p)
			k++;
		if (k == n && n < max)
			v[n++] = p;
	}
	return n;
}

static bool on_line(const fs_sweep *sw, size_t i, double a1)
{
	int na = fs_sweep_n_axes(sw);
	if (na > 1 && fs_sweep_param(sw, i, 1) != a1)
		return false;
	for (int a = 2; a < na; a++)
		if (fs_sweep_param(sw, i, a) != fs_sweep_param(sw, 0, a))
			return false;
	return fs_sweep_point_done(sw, i) && !fs_sweep_point_error(sw, i);
}

static int plot(const cli_common *co, const fs_sweep *sw, const char *preset,
		fs_units units)
{
	if (!co->plot)
		return CLI_OK;
	size_t np = fs_sweep_n_points(sw);
	int nm = fs_sweep_n_metrics(sw) < PLOT_MAX_PANELS ? fs_sweep_n_metrics(sw)
							   : PLOT_MAX_PANELS;
	double a1[PLOT_MAX_SERIES] = { 0 };
	int nl = fs_sweep_n_axes(sw) > 1 ? axis_values(sw, 1, a1, PLOT_MAX_SERIES) : 1;
	double *mem = malloc(sizeof(double) * 2 * np * (size_t)(nm * nl) + 1);
	if (!mem)
		return cli_fail(FS_ERR_NOMEM, "sweep: out of memory");
	char title[FS_PATH_MAX + 16], labels[PLOT_MAX_SERIES][96];
	char ylabels[PLOT_MAX_PANELS][96];
	snprintf(title, sizeof title, "sweep of %s", preset);
	plot_figure fig = { .title = title, .n = nm };
	for (int l = 0; l < nl && fs_sweep_n_axes(sw) > 1; l++)
		snprintf(labels[l], sizeof labels[l], "%s = %g", fs_sweep_axis_path(sw, 1), a1[l]);
	for (int m = 0; m < nm; m++) {
		plot_panel *p = &fig.p[m];
		p->xlabel = fs_sweep_axis_path(sw, 0);
		/* the metric with its unit in the preset's units */
		const char *mn = fs_sweep_metric_name(sw, m);
		const fs_metric_info *mi = fs_metric_find(mn);
		const char *unit = mi && mi->unit && mi->unit[0]
				   ? fs_units_name(units, mi->unit) : "";
		if (unit && unit[0])
			snprintf(ylabels[m], sizeof ylabels[m], "%s [%s]", mn, unit);
		else
			snprintf(ylabels[m], sizeof ylabels[m], "%s [1]", mn);
		p->ylabel = ylabels[m];
		for (int l = 0; l < nl; l++) {
			plot_buf b = { mem + 2 * np * (size_t)(m * nl + l), NULL, 0 };
			b.y = b.x + np;
			for (size_t i = 0; i < np; i++)
				if (on_line(sw, i, a1[l])) {
					b.x[b.n] = fs_sweep_param(sw, i, 0);
					b.y[b.n++] = fs_sweep_metric(sw, i, m);
				}
			sort_by_x(&b);
			plot_add(p, fs_sweep_n_axes(sw) > 1 ? labels[l] : mn, b.x, b.y,
				 b.n, 1, b.n < 12 ? PLOT_POINTS : PLOT_LINE);
		}
	}
	int rc = cli_plot(co, &fig);
	free(mem);
	return rc;
}

static int outputs(const sweep_args *a, const fs_sweep *sw, const cli_common *co,
		   fs_units units)
{
	bool to_stdout = (a->csv && !strcmp(a->csv, "-")) || (a->json && !strcmp(a->json, "-"));
	if (!to_stdout)
		print_table(sw);
	FILE *fp;
	if (a->csv) {
		if (!(fp = cli_open_out(a->csv)))
			return CLI_FAILURE;
		write_csv(fp, sw);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (a->json) {
		if (!(fp = cli_open_out(a->json)))
			return CLI_FAILURE;
		write_json(fp, sw, a->preset);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return plot(co, sw, a->preset, units);
}

/* Axes and metrics from the command line, else from the preset's sweep:. */
static fs_status make_sweep(const sweep_args *a, const fs_config *cfg,
			    fs_sweep **sw, fs_error *err)
{
	fs_sweep_axis axes[FS_SWEEP_MAX_AXES];
	const char *metrics[FS_SWEEP_MAX_METRICS];
	char buf[1024];
	int na = 0, nm = 0;
	fs_status s = FS_OK;
	int np = a->params.n ? a->params.n : cfg->sweep.n_params;
	for (; !s && na < np; na++) {
		const char *t = a->params.n ? a->params.v[na] : cfg->sweep.params[na];
		if ((s = fs_sweep_axis_parse(t, &axes[na], err)))
			break;
	}
	if (a->metric_list)
		nm = split_metrics(a->metric_list, buf, sizeof buf, metrics);
	else
		for (; nm < cfg->sweep.n_metrics; nm++)
			metrics[nm] = cfg->sweep.metrics[nm];
	if (!s && !na)
		s = fs_error_set(err, FS_ERR_INPUT, "sweep: give --param PATH=START:STOP:N "
				 "(or a sweep: section in the preset)");
	if (!s && !nm)
		s = fs_error_set(err, FS_ERR_INPUT, "sweep: give --metric M[,M...] (or "
				 "sweep.metrics in the preset)");
	if (!s)
		s = fs_sweep_create(cfg, axes, na, metrics, nm, sw, err);
	for (int i = 0; i < na; i++)
		fs_sweep_axis_clear(&axes[i]);
	return s;
}

static cli_mpi_row get_row(void *ud, size_t i, double *v)
{
	const fs_sweep *sw = ud;
	for (int m = 0; m < fs_sweep_n_metrics(sw); m++)
		v[m] = fs_sweep_metric(sw, i, m);
	return (cli_mpi_row){fs_sweep_point_done(sw, i), fs_sweep_point_error(sw, i)};
}

static int put_row(void *ud, size_t i, const double *v, const char *error)
{
	fs_error err;
	return fs_sweep_put(ud, i, v, error, &err) ? -1 : 0;
}

/* This rank's block of the grid (all of it without MPI); rank 0 gathers
 * the others' (cli_mpi.h).  Under MPI the default is one thread a rank. */
static fs_status run_sweep(const sweep_args *a, const cli_mpi *mp, fs_sweep *sw,
			   fs_error *err)
{
	size_t lo, hi;
	cli_mpi_block(mp, fs_sweep_n_points(sw), &lo, &hi);
	fs_status s = fs_sweep_set_range(sw, lo, hi, err);
	int threads = a->threads ? a->threads : mp->active ? 1 : 0;
	volatile int *interrupted = cli_sigint_arm();
	double t0 = now_s(); /* progress: points/s and the time left */
	if (!s)
		s = fs_sweep_run(sw, threads, interrupted,
				 mp->rank == 0 && isatty(STDERR_FILENO) ? progress : NULL,
				 &t0, err);
	cli_sigint_disarm();
	if (cli_mpi_gather(mp, fs_sweep_n_points(sw), fs_sweep_n_metrics(sw),
			   get_row, put_row, sw) && !s)
		s = fs_error_set(err, FS_ERR_IO, "MPI: the results could not be gathered");
	return s;
}

/* Refuses (exit 2, with the figures) a sweep whose estimate is past the
 * memory limit (run.max_memory or half the RAM) or --max-time. */
static fs_status check_estimate(const sweep_args *a, const fs_config *cfg,
				fs_sweep *sw, fs_error *err)
{
	double bytes, secs, limit = fs_config_memory_limit(cfg);
	double max_s = a->max_time > 0 ? a->max_time : SWEEP_MAX_TIME_S;
	fs_status s = fs_sweep_estimate(sw, a->threads, &bytes, &secs, err);
	if (!s && bytes > limit)
		s = fs_error_set(err, FS_ERR_INPUT, "sweep: %zu points need about "
				 "%.3g MB, over the limit of %.3g MB; use fewer points, "
				 "or raise it with --set run.max_memory=MB",
				 fs_sweep_n_points(sw), bytes / 1e6, limit / 1e6);
	if (!s && secs > max_s)
		s = fs_error_set(err, FS_ERR_INPUT, "sweep: %zu points take about "
				 "%.3g s (one probe run, times the points, over the "
				 "threads), over the limit of %g s; use fewer points, or "
				 "raise it with --max-time SECONDS",
				 fs_sweep_n_points(sw), secs, max_s);
	return s;
}

static int cmd_sweep(int argc, char **argv, const cli_common *co)
{
	sweep_args a;
	cli_mpi mp;
	int rc = cli_mpi_init(&mp, &argc, &argv);
	if (rc)
		return rc;
	rc = parse(argc, argv, co, &a);
	if (rc) {
		cli_mpi_finalize(&mp);
		return rc;
	}
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_sweep *sw = NULL;
	fs_status s = cfg ? cli_load_preset(a.preset, co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = make_sweep(&a, cfg, &sw, &err);
	if (!s)
		s = check_estimate(&a, cfg, sw, &err);
	if (!s) {
		s = run_sweep(&a, &mp, sw, &err);
		if (s == FS_ERR_CANCELLED && mp.rank == 0)
			fprintf(stderr, "\nflightstand sweep: %s; writing what finished\n",
				err.msg);
		if ((!s || s == FS_ERR_CANCELLED) && mp.rank == 0)
			rc = outputs(&a, sw, co, cfg->model.units);
		if (s == FS_ERR_CANCELLED && !rc)
			rc = CLI_INTERRUPTED;
	}
	if (s && s != FS_ERR_CANCELLED)
		rc = mp.rank == 0 ? cli_fail(s, err.msg) : CLI_FAILURE;
	cli_mpi_bcast_int(&mp, &rc);
	fs_sweep_free(&sw);
	free(cfg);
	cli_mpi_finalize(&mp);
	return rc;
}

const cli_cmd cli_cmd_sweep = {
	"sweep", cmd_sweep, "PRESET",
	"a grid of runs on all cores (Ctrl-C keeps what finished)",
	sweep_options, CLI_O_SET | CLI_O_MODE | CLI_O_MOTOR | CLI_O_INTEGRATOR | CLI_O_THREADS | CLI_O_CSV |
	CLI_O_JSON | CLI_O_PLOT, CLI_C_USAGE_IN_ERRORS
};
