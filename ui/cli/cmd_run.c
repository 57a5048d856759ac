/*
 * cmd_run.c - `flightstand run` and `flightstand check`: load a preset,
 * apply --set overrides, simulate, print the summary, write CSV (every
 * channel) and JSON (the summary), and for check evaluate the checks of
 * one or several presets in one process, each check a test case of the
 * JUnit and TAP reports (report.h).
 */
#include <stdbool.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "cli/report.h"
#include "model/preset.h"
#include "model/model.h"
#include "model/thrust.h"
#include "sim/run.h"
#include "sim/system.h"

typedef struct {
	bool check, strict, no_timing;
	const char *csv, *json, *junit, *tap;
	const cli_common *co;
	cli_list presets;
	const char *vary;  /* run --vary PATH=V1,V2,...: the figure's family */
} run_args;

static const cli_cmd *command_of(const run_args *a)
{
	return cli_command_find(a->check ? "check" : "run");
}

static int parse(int argc, char **argv, const cli_common *co, run_args *a)
{
	memset(a, 0, sizeof *a);
	a->check = strcmp(argv[0], "check") == 0;
	a->co = co;
	a->csv = co->csv;
	a->json = co->json;
	const cli_cmd *c = command_of(a);
	int rc = cli_parse(c, argc, argv, a, &a->presets);
	if (rc)
		return rc;
	if (a->presets.n > 1 && !a->check) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", a->presets.v[1]);
		return cli_usage_error(c, msg);
	}
	if (a->vary && !co->plot)
		return cli_usage_error(c, "--vary draws a family of firings: it needs --plot FILE");
	if (!a->presets.n) {
		fprintf(stderr, "flightstand %s: missing PRESET file\n", argv[0]);
		return CLI_BAD_INPUT;
	}
	if (a->presets.n > 1 && a->csv)
		return cli_usage_error(c, "--csv: writes the channels of one PRESET; "
				       "give one, or drop --csv");
	const char *outs[] = { a->csv, a->json, a->junit, a->tap };
	int on_stdout = 0;
	for (int i = 0; i < 4; i++)
		on_stdout += outs[i] && !strcmp(outs[i], "-");
	if (on_stdout > 1)
		return cli_usage_error(c, "only one of --csv, --json, --junit and --tap "
				       "can be '-' (standard output)");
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

/* The motor a firing used, when its thrust file holds several: which one
 * and how to pick another. */
static void print_motor(FILE *fp, const fs_config *c, const fs_run *run)
{
	const fs_thrust_source *src = run ? fs_thrust_source_of(
		fs_system_thrust(fs_run_system(run))) : NULL;
	if (src && src->n_motors > 1)
		fprintf(fp, "  thrust motor      %s, %d of the %d motors in %s "
			"(--motor NAME picks another)\n", src->eng.name,
			src->motor_index + 1, src->n_motors, c->thrust.file);
}

static void print_summary(FILE *fp, const fs_config *c, const fs_summary *s,
			  bool timing)
{
	const char *L = unit_of(c, 'L'), *F = unit_of(c, 'F');
	fprintf(fp, "%s (%s mode)\n", c->name[0] ? c->name : c->path,
		fs_mode_name(c->run.mode));
	if (s->unstable) { /* its figures mean nothing: none printed */
		fprintf(fp, "  UNSTABLE: x0 grows as e^(%.4g t) (1/s), doubling every "
			"%.3g s; |x0| left its bound of %g %s (live.stroke) at t = "
			"%.4f s\n", s->growth_per_s, log(2) / s->growth_per_s, s->bound,
			L, s->left_bounds_t);
		fprintf(fp, "  %.3f s simulated, %zu samples\n", s->duration, s->samples);
		return;
	}
	fprintf(fp, "  x0 peak to peak   %10.5f %s\n", s->x0_pp, L);
	fprintf(fp, "  max |x0|          %10.5f %s\n", s->x0_max_abs, L);
	fprintf(fp, "  x0 final          %10.5f %s\n", s->x0_final, L);
	fprintf(fp, "  x0 drift          %10.5f %s (low-frequency excursion)\n",
		s->drift_amplitude, L);
	if (c->run.record_filter_hz > 0)
		fprintf(fp, "  x0 as recorded    %10.5f %s peak to peak (%g Hz first-order "
			"recorder)\n", s->x0_pp_rec, L, c->run.record_filter_hz);
	fprintf(fp, "  x0 settles after  %10.3f s (within 5 %% of peak to peak)\n",
		s->settle_time);
	fprintf(fp, "  x_m peak to peak  %10.5f %s\n", s->xm_pp, L);
	fprintf(fp, "  F max             %10.1f %s\n", s->F_max, F);
	fprintf(fp, "  T_ind error max   %10.2f %s (%.2f %% of peak thrust)\n",
		s->T_ind_err_max, F, 100 * s->T_ind_err_rel);
	fprintf(fp, "  thrust impulse    %10.5g %s over the run\n", s->impulse,
		fs_units_name(c->model.units, "force*s"));
	char ms[32] = "";
	if (timing)
		snprintf(ms, sizeof ms, ", %.1f ms", s->wall_ms);
	if (s->integrator == FS_INTEGRATOR_CVODE)
		fprintf(fp, "  %.3f s simulated, %zu samples, %ld steps%s (cvode)\n",
			s->duration, s->samples, s->stats.steps, ms);
	else
		fprintf(fp, "  %.3f s simulated, %zu samples, %ld steps%s (discrete: "
			"%d mass nodes, %d breakpoints off the grid)\n", s->duration,
			s->samples, s->stats.steps, ms, s->mass_nodes, s->off_grid);
}

/* A check's note, word-wrapped under its result (8 spaces in, 72 wide). */
static void print_note(FILE *fp, const char *note)
{
	const int indent = 8, width = 72;
	int col = 0;
	for (note += strspn(note, " "); *note; note += strspn(note, " ")) {
		int w = (int)strcspn(note, " ");
		if (col && col + 1 + w > width) {
			fputc('\n', fp);
			col = 0;
		}
		if (col)
			fprintf(fp, " %.*s", w, note), col += 1 + w;
		else
			fprintf(fp, "%*s%.*s", indent, "", w, note), col = indent + w;
		note += w;
	}
	if (col)
		fputc('\n', fp);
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

/* ---- one preset's outcome, for the text, the reports and the exit ---- */

#define MAX_CASES (FS_MAX_CHECKS + 2)

typedef struct {
	report_suite suite;
	report_case cases[MAX_CASES];
	char name[MAX_CASES][FS_NAME_MAX + 64];
	char message[MAX_CASES][1024 + FS_CHECK_NOTE_MAX];
	char detail[MAX_CASES][FS_CHECK_NOTE_MAX];
	char metric[MAX_CASES][FS_NAME_MAX];
	char unit[MAX_CASES][32];
	char classname[FS_PATH_MAX + 32];
	char *text;     /* what was printed for it (system-out)          */
	size_t text_len;
	int rc;         /* CLI_OK, CLI_CHECK_FAIL or an error's code     */
} outcome;

/* "flightstand.check.STEM": the file's name without directory and
 * extension, its dots made '_' (a dot separates packages in JUnit). */
static void classname_of(const char *path, char *buf, size_t n)
{
	const char *base = strrchr(path, '/');
	base = base ? base + 1 : path;
	size_t len = strlen(base);
	const char *dot = strrchr(base, '.');
	if (dot && dot != base)
		len = (size_t)(dot - base);
	int k = snprintf(buf, n, "flightstand.check.");
	for (size_t i = 0; i < len && (size_t)k + 1 < n; i++)
		buf[k++] = base[i] == '.' ? '_' : base[i];
	buf[k] = '\0';
}

static report_case *add_case(outcome *o, const char *name)
{
	int i = o->suite.n++;
	report_case *c = &o->cases[i];
	memset(c, 0, sizeof *c);
	snprintf(o->name[i], sizeof o->name[i], "%s", name);
	c->name = o->name[i];
	c->classname = o->classname;
	c->time_s = o->suite.time_s >= 0 ? 0 : -1;
	c->message = o->message[i];
	o->message[i][0] = '\0';
	return c;
}

static const char *metric_unit(const fs_config *c, const char *metric)
{
	const fs_metric_info *mi = fs_metric_find(metric);
	if (!mi || !mi->unit[0])
		return "";
	if (!strcmp(mi->unit, "length") || !strcmp(mi->unit, "force") ||
	    !strcmp(mi->unit, "force*s"))
		return fs_units_name(c->model.units, mi->unit);
	return mi->unit;
}

static void bounds_text(const fs_check *k, const char *unit, char *buf, size_t n)
{
	const char *sp = unit[0] ? " " : "";
	if (k->has_min && k->has_max)
		snprintf(buf, n, "in [%g, %g]%s%s", k->min, k->max, sp, unit);
	else if (k->has_min)
		snprintf(buf, n, ">= %g%s%s", k->min, sp, unit);
	else
		snprintf(buf, n, "<= %g%s%s", k->max, sp, unit);
}

/* The checks' lines and the preset's verdict on fp, and its cases in o. */
static void checks_outcome(FILE *fp, const run_args *a, const fs_config *c,
			   const fs_check_result *r, const char *split, outcome *o)
{
	int failed = 0, xfail = 0, xpass = 0;
	if (split) {
		fprintf(fp, "  FAIL  connectivity: %s\n", split);
		report_case *k = add_case(o, "connectivity");
		k->kind = REPORT_FAIL;
		snprintf(o->message[o->suite.n - 1], sizeof o->message[0], "%s", split);
		failed++;
	}
	for (int i = 0; i < r->n; i++) {
		const fs_check *k = &c->checks[i];
		const char *unit = metric_unit(c, k->metric);
		char want[96], plain[96];
		bounds_text(k, "", plain, sizeof plain);
		bounds_text(k, unit, want, sizeof want);
		bool pass = r->passed[i];
		const char *tag = pass ? (k->expect_fail ? "XPASS" : "PASS ")
				       : (k->expect_fail ? "XFAIL" : "FAIL ");
		fprintf(fp, "  %s %-14s = %-12.6g (want %s)\n", tag, k->metric,
			r->value[i], plain);
		if (k->note[0])
			print_note(fp, k->note);
		if (pass && k->expect_fail)
			fprintf(fp, "        passed, but is marked expect: fail: its note "
				"no longer holds%s\n", a->strict ? " (a failure under "
				"--strict)" : "");
		char name[FS_NAME_MAX + 64];
		snprintf(name, sizeof name, "%s %s", k->metric, plain);
		report_case *rc = add_case(o, name);
		int j = o->suite.n - 1;
		char value[160];
		snprintf(value, sizeof value, "%s = %.6g%s%s, want %s", k->metric,
			 r->value[i], unit[0] ? " " : "", unit, want);
		if (pass && k->expect_fail && a->strict) {
			rc->kind = REPORT_FAIL;
			snprintf(o->message[j], sizeof o->message[j], "%s: passed, but is "
				 "marked expect: fail", value);
			failed++;
		} else if (pass) {
			rc->kind = REPORT_PASS;
			snprintf(o->message[j], sizeof o->message[j], "%s", value);
			xpass += k->expect_fail;
		} else if (k->expect_fail) {
			rc->kind = REPORT_XFAIL;
			snprintf(o->message[j], sizeof o->message[j], "expected failure (%s): "
				 "%s", value, k->note);
			xfail++;
		} else {
			rc->kind = REPORT_FAIL;
			snprintf(o->message[j], sizeof o->message[j], "%s", value);
			failed++;
		}
		if (k->note[0] && rc->kind != REPORT_XFAIL) {
			snprintf(o->detail[j], sizeof o->detail[j], "%s", k->note);
			rc->detail = o->detail[j];
		}
		snprintf(o->metric[j], sizeof o->metric[j], "%s", k->metric);
		snprintf(o->unit[j], sizeof o->unit[j], "%s", unit);
		rc->metric = o->metric[j];
		rc->unit = o->unit[j];
		rc->value = r->value[i];
		rc->min = k->min;
		rc->max = k->max;
		rc->has_min = k->has_min;
		rc->has_max = k->has_max;
	}
	int n = r->n + (split != NULL);
	if (r->n == 0 && !split) {
		report_case *k = add_case(o, "checks");
		k->kind = a->strict ? REPORT_FAIL : REPORT_SKIP;
		snprintf(o->message[o->suite.n - 1], sizeof o->message[0],
			 "the preset has no checks%s", a->strict ? " (--strict)" : "");
		failed += a->strict;
		fprintf(stderr, "flightstand check: %s: warning: no checks (nothing to "
			"pass or fail; a failure under --strict)\n", c->path);
		fprintf(fp, "%s: no checks, %s\n", c->path,
			a->strict ? "FAILED (--strict)" : "nothing checked");
	} else {
		char extra[96] = "";
		if (xfail || xpass)
			snprintf(extra, sizeof extra, " (%s%d expected failure%s%s)",
				 xpass ? "" : "", xfail, xfail == 1 ? "" : "s",
				 xpass ? ", and an expected failure that passed" : "");
		fprintf(fp, "%s: %d check%s, %s%s\n", c->path, n, n == 1 ? "" : "s",
			failed ? "FAILED" : "all passed", extra);
	}
	o->rc = failed ? CLI_CHECK_FAIL : CLI_OK;
}

/* The preset's JSON object: its summary (every number a function of the
 * inputs), its checks, and the wall time in "timing" unless --no-timing. */
static void write_json(json_writer *w, const run_args *a, const fs_config *c,
		       const fs_summary *s, const fs_check_result *r,
		       const char *split, const outcome *o)
{
	json_obj_open(w, NULL);
	json_str(w, "preset", c->path);
	json_str(w, "mode", fs_mode_name(c->run.mode));
	size_t nm;
	const fs_metric_info *mt = fs_metrics(&nm);
	if (s->unstable) {
		json_bool(w, "unstable", true);
		json_num(w, "growth_per_s", s->growth_per_s);
		json_num(w, "left_bounds_t", s->left_bounds_t);
		json_num(w, "bound", s->bound);
		nm = 0; /* the metrics of a diverging run mean nothing */
	}
	for (size_t i = 0; i < nm; i++) {
		double v;
		/* the recorder's x0 only when there is a recorder */
		if (!strcmp(mt[i].name, "x0_pp_rec") && !(c->run.record_filter_hz > 0))
			continue;
		if (!strcmp(mt[i].name, "wall_ms"))
			continue; /* in "timing" */
		if (mt[i].from_summary && fs_summary_metric(s, mt[i].name, &v))
			json_num(w, mt[i].name, v);
	}
	if (c->run.record_filter_hz > 0)
		json_num(w, "record_filter", c->run.record_filter_hz);
	json_int(w, "steps", s->stats.steps);
	json_int(w, "rhs_evals", s->stats.rhs_evals);
	json_str(w, "integrator", fs_integrator_name(s->integrator));
	if (s->integrator == FS_INTEGRATOR_DISCRETE) {
		json_int(w, "mass_nodes", s->mass_nodes);
		json_int(w, "off_grid_breakpoints", s->off_grid);
		json_int(w, "matrix_exponentials", s->expms);
		json_num(w, "mass_transition_err", s->mass_err);
	}
	json_obj_open(w, "units");
	json_str(w, "length", unit_of(c, 'L'));
	json_str(w, "force", unit_of(c, 'F'));
	json_str(w, "impulse", fs_units_name(c->model.units, "force*s"));
	json_str(w, "system", fs_units_system_name(c->model.units));
	json_obj_close(w);
	if (r && !s->unstable) {
		json_arr_open(w, "checks");
		for (int i = 0; i < r->n; i++) {
			const fs_check *k = &c->checks[i];
			json_obj_open(w, NULL);
			json_str(w, "metric", k->metric);
			json_num(w, "value", r->value[i]);
			if (k->has_min) json_num(w, "min", k->min);
			if (k->has_max) json_num(w, "max", k->max);
			if (k->note[0]) json_str(w, "note", k->note);
			if (k->expect_fail) json_str(w, "expect", "fail");
			json_bool(w, "passed", r->passed[i]);
			json_obj_close(w);
		}
		json_arr_close(w);
		json_obj_open(w, "connectivity");
		json_bool(w, "passed", !split);
		json_str(w, "problem", split ? split : "");
		json_obj_close(w);
		json_bool(w, "passed", o->rc == CLI_OK);
	}
	if (!a->no_timing) {
		json_obj_open(w, "timing");
		json_num(w, "wall_ms", s->wall_ms);
		json_obj_close(w);
	}
	json_obj_close(w);
}

/* A preset that did not load or run, in the several-preset JSON. */
static void write_json_error(json_writer *w, const char *path, const char *msg)
{
	json_obj_open(w, NULL);
	json_str(w, "preset", path);
	json_str(w, "error", msg);
	json_bool(w, "passed", false);
	json_obj_close(w);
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

static double now_s(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static bool quiet(const run_args *a)
{
	const char *outs[] = { a->csv, a->json, a->junit, a->tap };
	for (int i = 0; i < 4; i++)
		if (outs[i] && !strcmp(outs[i], "-"))
			return true;
	return false;
}

/* Loads, runs and checks one preset: its text on stdout (unless an output
 * is stdout) and in o->text, its JSON object into w (NULL: none), its
 * channels into csv and its figure; o->rc its exit code. */
static void run_one(const run_args *a, const char *path, fs_config *cfg,
		    json_writer *w, FILE *csv, outcome *o)
{
	double t0 = now_s();
	classname_of(path, o->classname, sizeof o->classname);
	o->suite.name = o->suite.file = path;
	o->suite.cases = o->cases;
	o->suite.time_s = a->no_timing ? -1 : 0;
	fs_error err;
	fs_error_clear(&err);
	fs_run *run = NULL;
	fs_status s = cli_load_preset(path, a->co, cfg, &err);
	const char *stage = "load";
	if (!s) {
		stage = "run";
		/* the trace only for a file that shows it */
		s = fs_run_create_keep(cfg, cfg->run.mode, csv || a->co->plot
				       ? FS_RUN_KEEP_TRACE : FS_RUN_KEEP_SUMMARY,
				       &run, &err);
	}
	if (!s)
		s = fs_run_all(run, NULL, &err);
	fs_summary sum;
	fs_check_result res;
	char why[1024];
	const char *split = NULL;
	if (!s) {
		fs_run_summary(run, &sum);
		if (a->check && !connectivity_ok(cfg, why, sizeof why))
			split = why;
		stage = "checks";
		if (a->check)
			s = fs_checks_eval(cfg, &sum, &res, &err);
	}
	if (!a->no_timing)
		o->suite.time_s = now_s() - t0;
	if (s) {
		o->rc = cli_fail(s, err.msg);
		report_case *k = add_case(o, stage);
		k->kind = REPORT_ERROR;
		k->time_s = o->suite.time_s;
		snprintf(o->message[o->suite.n - 1], sizeof o->message[0], "%s", err.msg);
		if (w && a->presets.n > 1)
			write_json_error(w, path, err.msg);
		fs_run_free(&run);
		return;
	}
	FILE *fp = open_memstream(&o->text, &o->text_len);
	FILE *text = fp ? fp : stdout;
	print_summary(text, cfg, &sum, !a->no_timing);
	print_motor(text, cfg, run);
	if (sum.unstable) { /* a diverging run fails, its checks mean nothing */
		o->rc = CLI_CHECK_FAIL;
		report_case *k = add_case(o, "stable");
		k->kind = REPORT_FAIL;
		snprintf(o->message[o->suite.n - 1], sizeof o->message[0],
			 "UNSTABLE: x0 grows as e^(%.4g t) (1/s); |x0| left its bound "
			 "of %g at t = %.4f s", sum.growth_per_s, sum.bound,
			 sum.left_bounds_t);
		if (a->check)
			fprintf(text, "%s: UNSTABLE, FAILED\n", cfg->path);
	} else if (a->check) {
		checks_outcome(text, a, cfg, &res, split, o);
	}
	if (fp) {
		fclose(fp);
		if (!quiet(a))
			fwrite(o->text, 1, o->text_len, stdout);
		o->suite.system_out = o->text;
	}
	if (o->suite.n && o->suite.time_s >= 0)
		o->cases[0].time_s = o->suite.time_s; /* the run; a check's own
							 evaluation is immeasurable */
	if (w)
		write_json(w, a, cfg, &sum, a->check ? &res : NULL, split, o);
	if (csv)
		write_csv(csv, run);
	if (!a->check) {
		int rc = a->vary ? plot_family(a->co, cfg, a->vary) : plot(a->co, cfg, run);
		if (rc)
			o->rc = rc;
	}
	fs_run_free(&run);
}

/* A report file: JUnit (tap false) or TAP of the n outcomes. */
static int write_report(const char *path, bool tap, outcome *o, int n)
{
	report_suite *s = malloc((size_t)n * sizeof *s);
	if (!s)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	for (int i = 0; i < n; i++)
		s[i] = o[i].suite;
	FILE *fp = cli_open_out(path);
	int rc = fp ? CLI_OK : CLI_FAILURE;
	if (fp) {
		if (tap)
			report_tap(fp, s, n);
		else
			report_junit(fp, s, n);
		rc = cli_close_out(fp);
	}
	free(s);
	return rc;
}

static int cmd_run(int argc, char **argv, const cli_common *co)
{
	run_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	int n = a.presets.n;
	fs_config *cfg = malloc(sizeof *cfg);
	outcome *o = calloc((size_t)n, sizeof *o);
	if (!cfg || !o) {
		free(cfg);
		free(o);
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	}
	FILE *json = NULL, *csv = NULL;
	json_writer w;
	if (a.json && !(json = cli_open_out(a.json)))
		rc = CLI_FAILURE;
	if (!rc && a.csv && !(csv = cli_open_out(a.csv)))
		rc = CLI_FAILURE;
	if (json) {
		json_begin(&w, json);
		if (n > 1)
			json_arr_open(&w, NULL);
	}
	int worst = CLI_OK, n_fail = 0, n_err = 0, n_xfail = 0, n_empty = 0;
	for (int i = 0; !rc && i < n; i++) {
		run_one(&a, a.presets.v[i], cfg, json ? &w : NULL, csv, &o[i]);
		report_counts k = report_count(&o[i].suite, 1);
		n_fail += k.failures > 0;
		n_err += k.errors > 0;
		for (int j = 0; j < o[i].suite.n; j++) {
			n_xfail += o[i].cases[j].kind == REPORT_XFAIL;
			n_empty += o[i].cases[j].kind == REPORT_SKIP ||
				   (a.strict && !strcmp(o[i].cases[j].name, "checks") &&
				    o[i].suite.n == 1 && o[i].cases[j].kind == REPORT_FAIL);
		}
		/* an error (2, 3) outranks a failed check (1) */
		if (o[i].rc && (worst == CLI_OK || worst == CLI_CHECK_FAIL))
			worst = o[i].rc;
	}
	/* one preset that did not load or run writes no file, as before */
	bool nothing = n == 1 && o[0].rc && o[0].rc != CLI_CHECK_FAIL;
	if (json) {
		if (n > 1)
			json_arr_close(&w);
		if (rc || nothing) {
			json_end(&w);
			cli_abort_out(json);
		} else if (!json_end(&w) || cli_close_out(json)) {
			rc = CLI_FAILURE;
		}
	}
	if (csv) {
		if (rc || nothing)
			cli_abort_out(csv);
		else if (cli_close_out(csv))
			rc = CLI_FAILURE;
	}
	if (!rc && a.junit)
		rc = write_report(a.junit, false, o, n);
	if (!rc && a.tap) {
		int r2 = write_report(a.tap, true, o, n);
		rc = rc ? rc : r2;
	}
	if (!rc && n > 1 && !quiet(&a))
		printf("%d presets: %d passed, %d failed, %d did not run; %d expected "
		       "failure%s, %d without checks\n", n, n - n_fail - n_err, n_fail,
		       n_err, n_xfail, n_xfail == 1 ? "" : "s", n_empty);
	for (int i = 0; i < n; i++)
		free(o[i].text);
	free(o);
	free(cfg);
	return rc ? rc : worst;
}

static const cli_opt run_options[] = {
	CLI_FLAG("--no-timing", run_args, no_timing,
		 "leave out the wall time (JSON's timing object, the text's ms)"),
	CLI_STRING("--vary", run_args, vary, "PATH=V1,V2,...", "with --plot: a firing "
		   "at each value overlaid, e.g. reference.e=0.99,0.998,1.0"),
	CLI_END
};

static const cli_opt check_options[] = {
	CLI_STRING("--junit", run_args, junit, "FILE",
		   "write the checks as JUnit XML, a test case each ('-' = stdout)"),
	CLI_STRING("--tap", run_args, tap, "FILE",
		   "write the checks as TAP version 14 ('-' = stdout)"),
	CLI_FLAG("--strict", run_args, strict,
		 "fail a preset with no checks, and an expected failure that passed"),
	CLI_FLAG("--no-timing", run_args, no_timing,
		 "leave out wall times (JSON's timing object, JUnit's case times "
		 "and suite times made 0, the text's ms)"),
	CLI_END
};

const cli_cmd cli_cmd_run = {
	"run", cmd_run, "PRESET",
	"simulate a firing and print its summary",
	run_options, CLI_O_SET | CLI_O_MODE | CLI_O_MOTOR | CLI_O_INTEGRATOR | CLI_O_CSV | CLI_O_JSON |
	CLI_O_PLOT, 0
};

const cli_cmd cli_cmd_check = {
	"check", cmd_run, "PRESET...",
	"run presets and evaluate their checks (exit 1 on a failure)",
	check_options, CLI_O_SET | CLI_O_MODE | CLI_O_MOTOR | CLI_O_INTEGRATOR | CLI_O_CSV | CLI_O_JSON, 0
};
