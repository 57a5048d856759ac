/*
 * cmd_run.c - `flightstand run` and `flightstand check`: load a preset,
 * apply --set overrides, simulate, print the summary, write CSV (every
 * channel) and JSON (the summary), and for check evaluate the checks.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "preset.h"
#include "model.h"
#include "run.h"

typedef struct {
	bool check;
	const char *preset, *csv, *json;
	const cli_common *co;
	const char *split; /* check: why the vehicle is not whole, or NULL */
	const char *vary;  /* run --vary PATH=V1,V2,...: the figure's family */
} run_args;

static int parse(int argc, char **argv, const cli_common *co, run_args *a)
{
	memset(a, 0, sizeof *a);
	a->check = strcmp(argv[0], "check") == 0;
	a->co = co;
	a->csv = co->csv;
	a->json = co->json;
	const cli_cmd *c = cli_command_find(argv[0]);
	cli_list ops;
	int rc = cli_parse(c, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[1]);
		return cli_usage_error(c, msg);
	}
	a->preset = ops.n ? ops.v[0] : NULL;
	if (a->vary && !co->plot)
		return cli_usage_error(c, "--vary draws a family of firings: it needs --plot FILE");
	if (!a->preset) {
		fprintf(stderr, "flightstand %s: missing PRESET file\n", argv[0]);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}

static void write_csv(FILE *fp, const fs_run *run)
{
	const fs_system *sys = fs_run_system(run);
	const fs_trace *tr = fs_run_trace(run);
	for (int j = 0; j < tr->n_ch; j++)
		fprintf(fp, "%s%s", j ? "," : "", fs_system_channel_name(sys, j));
	fputc('\n', fp);
	for (size_t i = 0; i < tr->n_samples; i++) {
		const double *row = tr->data + i * (size_t)tr->n_ch;
		for (int j = 0; j < tr->n_ch; j++)
			fprintf(fp, "%s%.9g", j ? "," : "", row[j]);
		fputc('\n', fp);
	}
}

static const char *unit_of(const fs_config *c, char kind)
{
	return fs_units_name(c->model.units, kind == 'L' ? "length" : "force");
}

static void print_summary(const fs_config *c, const fs_summary *s)
{
	const char *L = unit_of(c, 'L'), *F = unit_of(c, 'F');
	printf("%s (%s mode)\n", c->name[0] ? c->name : c->path,
	       fs_mode_name(c->run.mode));
	printf("  x0 peak to peak   %10.5f %s\n", s->x0_pp, L);
	printf("  max |x0|          %10.5f %s\n", s->x0_max_abs, L);
	printf("  x0 final          %10.5f %s\n", s->x0_final, L);
	printf("  x0 drift          %10.5f %s (low-frequency excursion)\n",
	       s->drift_amplitude, L);
	if (c->run.record_filter_hz > 0)
		printf("  x0 as recorded    %10.5f %s peak to peak (%g Hz first-order "
		       "recorder)\n", s->x0_pp_rec, L, c->run.record_filter_hz);
	printf("  x0 settles after  %10.3f s (within 5 %% of peak to peak)\n",
	       s->settle_time);
	printf("  x_m peak to peak  %10.5f %s\n", s->xm_pp, L);
	printf("  F max             %10.1f %s\n", s->F_max, F);
	printf("  T_ind error max   %10.2f %s (%.2f %% of peak thrust)\n",
	       s->T_ind_err_max, F, 100 * s->T_ind_err_rel);
	printf("  thrust impulse    %10.5g %s over the run\n", s->impulse,
	       fs_units_name(c->model.units, "force*s"));
	if (s->integrator == FS_INTEGRATOR_CVODE)
		printf("  %.3f s simulated, %zu samples, %ld steps, %.1f ms (cvode)\n",
		       s->duration, s->samples, s->stats.steps, s->wall_ms);
	else
		printf("  %.3f s simulated, %zu samples, %ld steps, %.1f ms (discrete: "
		       "%d mass nodes, %d breakpoints off the grid)\n", s->duration,
		       s->samples, s->stats.steps, s->wall_ms, s->mass_nodes, s->off_grid);
}

/* A check's note, word-wrapped under its result (8 spaces in, 72 wide). */
static void print_note(const char *note)
{
	const int indent = 8, width = 72;
	int col = 0;
	for (note += strspn(note, " "); *note; note += strspn(note, " ")) {
		int w = (int)strcspn(note, " ");
		if (col && col + 1 + w > width) {
			putchar('\n');
			col = 0;
		}
		if (col)
			printf(" %.*s", w, note), col += 1 + w;
		else
			printf("%*s%.*s", indent, "", w, note), col = indent + w;
		note += w;
	}
	if (col)
		putchar('\n');
}

/* A check every model gets: the vehicle in one piece and free, unless the
 * preset says otherwise (intended: {split: true, grounded: true}).  The
 * reason into why when it fails. */
static bool connectivity_ok(const fs_config *c, char *why, size_t n)
{
	fs_connectivity k;
	fs_model_connectivity(&c->model, &k);
	char text[512];
	fs_model_connectivity_text(&c->model, &k, text, sizeof text);
	bool split = k.n_pieces > 1 && !c->intended.split;
	bool grounded = k.n_ground > 0 && !c->intended.grounded;
	snprintf(why, n, "the vehicle is in %s%s%s", text,
		 split ? " (a deleted mass or link split it; write intended: {split: "
			 "true} in the preset if it is meant)" : "",
		 grounded ? " (a link to ground on a free vehicle; write intended: "
			    "{grounded: true} if it is meant)" : "");
	return !split && !grounded;
}

static void print_checks(const fs_config *c, const fs_check_result *r,
			 const char *split)
{
	if (split)
		printf("  FAIL  connectivity: %s\n", split);
	for (int i = 0; i < r->n; i++) {
		const fs_check *k = &c->checks[i];
		char bounds[96] = "";
		if (k->has_min && k->has_max)
			snprintf(bounds, sizeof bounds, "in [%g, %g]", k->min, k->max);
		else if (k->has_min)
			snprintf(bounds, sizeof bounds, ">= %g", k->min);
		else
			snprintf(bounds, sizeof bounds, "<= %g", k->max);
		printf("  %s  %-14s = %-12.6g (want %s)\n", r->passed[i] ? "PASS" : "FAIL",
		       k->metric, r->value[i], bounds);
		if (k->note[0])
			print_note(k->note);
	}
	int n = r->n + (split != NULL);
	printf("%s: %d check%s, %s\n", c->path, n, n == 1 ? "" : "s",
	       r->all_passed && !split ? "all passed" : "FAILED");
}

static void write_json(FILE *fp, const fs_config *c, const fs_summary *s,
		       const fs_check_result *r, const char *split)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", c->path);
	json_str(&w, "mode", fs_mode_name(c->run.mode));
	size_t nm;
	const fs_metric_info *mt = fs_metrics(&nm);
	for (size_t i = 0; i < nm; i++) {
		double v;
		/* the recorder's x0 only when there is a recorder */
		if (!strcmp(mt[i].name, "x0_pp_rec") && !(c->run.record_filter_hz > 0))
			continue;
		if (mt[i].from_summary && fs_summary_metric(s, mt[i].name, &v))
			json_num(&w, mt[i].name, v);
	}
	if (c->run.record_filter_hz > 0)
		json_num(&w, "record_filter", c->run.record_filter_hz);
	json_int(&w, "steps", s->stats.steps);
	json_int(&w, "rhs_evals", s->stats.rhs_evals);
	json_str(&w, "integrator", fs_integrator_name(s->integrator));
	if (s->integrator == FS_INTEGRATOR_DISCRETE) {
		json_int(&w, "mass_nodes", s->mass_nodes);
		json_int(&w, "off_grid_breakpoints", s->off_grid);
		json_int(&w, "matrix_exponentials", s->expms);
		json_num(&w, "mass_transition_err", s->mass_err);
	}
	json_obj_open(&w, "units");
	json_str(&w, "length", unit_of(c, 'L'));
	json_str(&w, "force", unit_of(c, 'F'));
	json_str(&w, "impulse", fs_units_name(c->model.units, "force*s"));
	json_str(&w, "system", fs_units_system_name(c->model.units));
	json_obj_close(&w);
	if (r) {
		json_arr_open(&w, "checks");
		for (int i = 0; i < r->n; i++) {
			json_obj_open(&w, NULL);
			json_str(&w, "metric", c->checks[i].metric);
			json_num(&w, "value", r->value[i]);
			if (c->checks[i].has_min) json_num(&w, "min", c->checks[i].min);
			if (c->checks[i].has_max) json_num(&w, "max", c->checks[i].max);
			if (c->checks[i].note[0]) json_str(&w, "note", c->checks[i].note);
			json_bool(&w, "passed", r->passed[i]);
			json_obj_close(&w);
		}
		json_arr_close(&w);
		json_obj_open(&w, "connectivity");
		json_bool(&w, "passed", !split);
		json_str(&w, "problem", split ? split : "");
		json_obj_close(&w);
		json_bool(&w, "passed", r->all_passed && !split);
	}
	json_obj_close(&w);
	json_end(&w);
}

/* Figure 7-15's strips: x0, then F and T_ind, each over the thrust T. */
static int plot(const cli_common *co, const fs_config *c, const fs_run *run)
{
	const fs_system *sys = fs_run_system(run);
	const fs_trace *tr = fs_run_trace(run);
	static const char *const strips[] = { "x0", "F", "T_ind" };
	char title[FS_PATH_MAX + 32], ylab[3][48], xlab[16] = "t [s]";
	snprintf(title, sizeof title, "%s (%s mode)", c->name[0] ? c->name : c->path,
		 fs_mode_name(c->run.mode));
	plot_figure fig = { .title = title };
	int jt = fs_system_channel_index(sys, "t"), jT = fs_system_channel_index(sys, "T");
	for (int k = 0; k < 3; k++) {
		int j = fs_system_channel_index(sys, strips[k]);
		if (j < 0 || jt < 0)
			continue;
		plot_panel *p = &fig.p[fig.n++];
		snprintf(ylab[k], sizeof ylab[k], "%s [%s]", strips[k],
			 fs_system_channel_unit(sys, j));
		p->xlabel = xlab;
		p->ylabel = ylab[k];
		plot_add(p, strips[k], tr->data + jt, tr->data + j, tr->n_samples,
			 (size_t)tr->n_ch, PLOT_LINE);
		if (k > 0 && jT >= 0)
			plot_add(p, "T (applied)", tr->data + jt, tr->data + jT,
				 tr->n_samples, (size_t)tr->n_ch, PLOT_DASHED);
	}
	return cli_plot(co, &fig);
}

/* run --plot F --vary PATH=V1,V2,...: a firing at each value, overlaid
 * on the strips of plot() (Figure 7-14's family of e values). */
static int plot_family(const cli_common *co, const fs_config *base, const char *vary)
{
	const char *eq = strchr(vary, '=');
	if (!eq || eq == vary || !eq[1])
		return cli_fail(FS_ERR_INPUT, "run: --vary: expected PATH=V1,V2,..., e.g. "
				"reference.e=0.99,0.998,1.0");
	fs_run *runs[PLOT_MAX_SERIES] = {0};
	char lab[PLOT_MAX_SERIES][96];
	int n = 0, rc = CLI_OK;
	fs_config *cfg = malloc(sizeof *cfg);
	if (!cfg)
		return cli_fail(FS_ERR_NOMEM, "run: out of memory");
	for (const char *v = eq + 1; *v && !rc; n++) {
		size_t len = strcspn(v, ",");
		if (n == PLOT_MAX_SERIES) {
			rc = cli_fail(FS_ERR_INPUT, "run: --vary: at most 8 values");
			break;
		}
		snprintf(lab[n], sizeof lab[n], "%.*s=%.*s", (int)(eq - vary), vary, (int)len, v);
		fs_error err;
		fs_error_clear(&err);
		*cfg = *base;
		fs_status st = fs_preset_set_opt(cfg, lab[n], "--vary", &err);
		if (!st)
			st = fs_preset_finish(cfg, &err);
		if (!st)
			st = fs_run_create_keep(cfg, cfg->run.mode, FS_RUN_KEEP_TRACE, &runs[n], &err);
		if (!st)
			st = fs_run_all(runs[n], NULL, &err);
		if (st)
			rc = cli_fail(st, err.msg);
		v += len + (v[len] == ',');
	}
	free(cfg);
	char title[FS_PATH_MAX + 64], ylab[3][48];
	snprintf(title, sizeof title, "%s (%s mode), %.*s family",
		 base->name[0] ? base->name : base->path, fs_mode_name(base->run.mode),
		 (int)(eq - vary), vary);
	plot_figure fig = { .title = title };
	static const char *const strips[] = { "x0", "F", "T_ind" };
	for (int k = 0; k < 3 && !rc && n; k++) {
		const fs_system *sys = fs_run_system(runs[0]);
		int j = fs_system_channel_index(sys, strips[k]), jt = fs_system_channel_index(sys, "t");
		if (j < 0 || jt < 0)
			continue;
		plot_panel *p = &fig.p[fig.n++];
		snprintf(ylab[k], sizeof ylab[k], "%s [%s]", strips[k], fs_system_channel_unit(sys, j));
		p->xlabel = "t [s]";
		p->ylabel = ylab[k];
		for (int i = 0; i < n; i++) {
			const fs_trace *tr = fs_run_trace(runs[i]);
			plot_add(p, lab[i], tr->data + jt, tr->data + j, tr->n_samples,
				 (size_t)tr->n_ch, PLOT_LINE);
		}
	}
	if (!rc)
		rc = cli_plot(co, &fig);
	for (int i = 0; i < PLOT_MAX_SERIES; i++)
		fs_run_free(&runs[i]);
	return rc;
}

static int outputs(const run_args *a, const fs_config *cfg, const fs_run *run,
		   const fs_summary *s, const fs_check_result *r)
{
	bool quiet = (a->csv && !strcmp(a->csv, "-")) || (a->json && !strcmp(a->json, "-"));
	if (!quiet) {
		print_summary(cfg, s);
		if (r)
			print_checks(cfg, r, a->split);
	}
	if (a->csv) {
		FILE *fp = cli_open_out(a->csv);
		if (!fp)
			return CLI_FAILURE;
		write_csv(fp, run);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, cfg, s, r, a->split);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	int rc = a->vary ? plot_family(a->co, cfg, a->vary) : plot(a->co, cfg, run);
	if (rc)
		return rc;
	return r && (!r->all_passed || a->split) ? CLI_CHECK_FAIL : CLI_OK;
}

static int cmd_run(int argc, char **argv, const cli_common *co)
{
	run_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_error_clear(&err);
	fs_run *run = NULL;
	fs_status s = cfg ? cli_load_preset(a.preset, co, cfg, &err)
			 : FS_ERR_NOMEM;
	if (!s)
		/* the trace only for a file that shows it */
		s = fs_run_create_keep(cfg, cfg->run.mode, a.csv || co->plot ? FS_RUN_KEEP_TRACE
				       : FS_RUN_KEEP_SUMMARY, &run, &err);
	if (!s)
		s = fs_run_all(run, NULL, &err);
	if (s) {
		rc = cli_fail(s, cfg ? err.msg : "out of memory");
	} else {
		fs_summary sum;
		fs_check_result res;
		fs_run_summary(run, &sum);
		char why[1024];
		if (a.check && !connectivity_ok(cfg, why, sizeof why))
			a.split = why;
		if (a.check && (s = fs_checks_eval(cfg, &sum, &res, &err)))
			rc = cli_fail(s, err.msg);
		else
			rc = outputs(&a, cfg, run, &sum, a.check ? &res : NULL);
	}
	fs_run_free(&run);
	free(cfg);
	return rc;
}

static const cli_opt run_options[] = { CLI_END };
static const cli_opt run_plot_options[] = {
	CLI_STRING("--vary", run_args, vary, "PATH=V1,V2,...", "with --plot: a firing "
		   "at each value overlaid, e.g. reference.e=0.99,0.998,1.0"),
	CLI_END
};

const cli_cmd cli_cmd_run = {
	"run", cmd_run, "PRESET",
	"simulate a firing and print its summary",
	run_plot_options, CLI_O_SET | CLI_O_MODE | CLI_O_INTEGRATOR | CLI_O_CSV | CLI_O_JSON |
	CLI_O_PLOT, 0
};

const cli_cmd cli_cmd_check = {
	"check", cmd_run, "PRESET",
	"run and evaluate the preset's checks (exit 1 on failure)",
	run_options, CLI_O_SET | CLI_O_MODE | CLI_O_INTEGRATOR | CLI_O_CSV | CLI_O_JSON, 0
};
