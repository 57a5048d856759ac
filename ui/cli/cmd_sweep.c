/*
 * cmd_sweep.c - `flightstand sweep`: a grid of runs over preset fields by
 * dotted path, on all cores, with progress on a terminal and Ctrl-C that
 * stops cleanly and keeps the finished points.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "json.h"
#include "sweep.h"

/* A sweep estimated to take longer is refused unless --max-time allows it. */
#define SWEEP_MAX_TIME_S 3600.0

typedef struct {
	const char *preset, *csv, *json, *metric_list;
	const char *params[FS_SWEEP_MAX_AXES];
	int n_params, threads;
	double max_time; /* --max-time: the estimate allowed, s (0: default) */
} sweep_args;

static int usage_error(const char *what)
{
	fprintf(stderr, "flightstand sweep: %s (usage: flightstand sweep PRESET "
		"[--param PATH=START:STOP:N|PATH=v1,v2,...]... [--metric M[,M...]] "
		"[--set PATH=VALUE]... [--threads N] [--max-time S] [--csv FILE] [--json FILE])\n",
		what);
	return CLI_BAD_INPUT;
}

static int parse(int argc, char **argv, const cli_common *co, sweep_args *a)
{
	memset(a, 0, sizeof *a);
	a->csv = co->csv;
	a->json = co->json;
	a->threads = co->threads;
	for (int i = 1; i < argc; i++) {
		const char *o = argv[i];
		bool val = i + 1 < argc;
		if (!strcmp(o, "--param") && val) {
			if (a->n_params >= FS_SWEEP_MAX_AXES)
				return usage_error("too many --param axes");
			a->params[a->n_params++] = argv[++i];
		} else if (!strcmp(o, "--max-time") && val) {
			char *end;
			a->max_time = strtod(argv[++i], &end);
			if (*end || !(a->max_time > 0) || !isfinite(a->max_time))
				return usage_error("--max-time: expected seconds > 0");
		} else if (!strcmp(o, "--metric") && val)
			a->metric_list = argv[++i];
		else if (o[0] != '-' && !a->preset)
			a->preset = o;
		else {
			char msg[256];
			snprintf(msg, sizeof msg, "unexpected argument '%s'", o);
			return usage_error(msg);
		}
	}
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

static void progress(size_t done, size_t total, void *ud)
{
	(void)ud;
	fprintf(stderr, "\rsweep: %zu/%zu points", done, total);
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

static int outputs(const sweep_args *a, const fs_sweep *sw)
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
	return CLI_OK;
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
	int np = a->n_params ? a->n_params : cfg->sweep.n_params;
	for (; !s && na < np; na++) {
		const char *t = a->n_params ? a->params[na] : cfg->sweep.params[na];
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
		fs_sweep_axis_free(&axes[i]);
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
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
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
		volatile int *interrupted = cli_sigint_arm();
		s = fs_sweep_run(sw, a.threads, interrupted,
				 isatty(STDERR_FILENO) ? progress : NULL, NULL, &err);
		cli_sigint_disarm();
		if (s == FS_ERR_CANCELLED)
			fprintf(stderr, "\nflightstand sweep: %s; writing what finished\n",
				err.msg);
		if (!s || s == FS_ERR_CANCELLED)
			rc = outputs(&a, sw);
		if (s == FS_ERR_CANCELLED && !rc)
			rc = 130;
	}
	if (s && s != FS_ERR_CANCELLED)
		rc = cli_fail(s, err.msg);
	fs_sweep_free(&sw);
	free(cfg);
	return rc;
}

static const cli_opt sweep_options[] = {
	{ "--param", "PATH=START:STOP:N|PATH=v1,v2,...", "an axis of the grid "
	  "over a preset field (repeatable; default: the preset's sweep:)" },
	{ "--metric", "M[,M...]", "the run metrics to tabulate (default: the "
	  "preset's sweep.metrics)" },
	{ "--max-time", "S", "refuse a sweep estimated to take longer (default "
	  "3600 s; one timed probe run, times the points, over the threads)" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_sweep = {
	"sweep", cmd_sweep,
	"PRESET [--param PATH=START:STOP:N|PATH=v1,v2,...]... [--metric M,...] "
	"[--set PATH=VALUE]... [--mode M] [--threads N] [--max-time S] [--csv FILE] [--json FILE]",
	"a grid of runs on all cores (Ctrl-C keeps what finished)",
	sweep_options, CLI_O_SET | CLI_O_MODE | CLI_O_INTEGRATOR | CLI_O_THREADS | CLI_O_CSV | CLI_O_JSON
};
