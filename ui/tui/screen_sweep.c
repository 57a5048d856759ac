/*
 * screen_sweep.c - the Sweep screen: one or two parameters by their dotted
 * paths, their ranges (START:STOP:N or v1,v2,... as `flightstand sweep`
 * takes them) and a metric; the grid runs on the core's worker threads
 * (fs_sweep_run) started from a thread of this screen, so the main loop
 * keeps drawing the progress bar (the sweep's progress callback) and can
 * cancel (its cancel flag).  The result is a line chart (one axis) or a
 * heat map with a legend (two), with the table; a grid point can be loaded
 * into the configuration.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui/job.h"
#include "model/preset.h"
#include "sim/run.h"
#include "engines/sweep.h"
#include "tui/sweep_mc.h"
#include "tui/tui.h"

#define FORM_W 46
#define RANGE_MAX 128

enum { F_PATH1, F_RANGE1, F_PATH2, F_RANGE2, F_METRIC, F_THREADS, N_FIELDS };

typedef struct {
	char path[2][FS_SWEEP_PATH_MAX];
	char range[2][RANGE_MAX];
	char metric[FS_NAME_MAX];
	int threads;
	int field;
	bool results_focus;
	int pick[2];
	/* the job: the worker thread owns sw while running is set */
	fs_config *base;
	fs_sweep *sw;
	tui_job job;
	fs_status rc;
	fs_error err;
	/* the Monte Carlo mode ('m'), drawn and driven by sweep_mc.c */
	bool mc_on;
	tui_mc *mc;
	/* completion words */
	char *word_buf;
	const char *words[160];
	/* the plot key's figure data (plot_buf) and labels */
	double *plot_buf;
	char plot_title[FS_PATH_MAX + 32], plot_lab[PLOT_MAX_SERIES][96];
} sweep_state;

/* Splits the space-separated list into s->words (NULL-terminated).  With a
 * model, a path with a placeholder (vehicle.masses.NAME.m,
 * vehicle.links.A-B.k) becomes one word per mass or link of the model, so
 * that completion never inserts the placeholder itself. */
static void split_words(sweep_state *s, const char *list, const char *extra,
			const fs_model *m)
{
	free(s->word_buf);
	s->words[0] = NULL;
	size_t n = strlen(list) + (extra ? strlen(extra) : 0) + 2;
	if (m)
		n += (size_t)(m->n_masses + 2 * m->n_links) * (2 * FS_NAME_MAX + 32);
	s->word_buf = malloc(n);
	if (!s->word_buf)
		return;
	size_t ns = strlen(list) + (extra ? strlen(extra) : 0) + 2;
	char *src = malloc(ns);
	if (!src)
		return;
	snprintf(src, ns, "%s %s", list, extra ? extra : "");
	size_t at = 0;
	int k = 0;
	char *save = NULL;
	for (char *t = strtok_r(src, " ", &save); t && k < 159; t = strtok_r(NULL, " ", &save)) {
		const char *name = m ? strstr(t, ".NAME.") : NULL;
		const char *link = m ? strstr(t, ".A-B.") : NULL;
		int count = name ? m->n_masses : link ? m->n_links : 1;
		for (int i = 0; i < count && k < 159; i++) {
			char w[3 * FS_NAME_MAX + 64];
			if (name) {
				snprintf(w, sizeof w, "%.*s.%s.%s", (int)(name - t), t,
					 m->masses[i].name, name + 6);
			} else if (link) {
				const fs_link *l = &m->links[i];
				snprintf(w, sizeof w, "%.*s.%s-%s.%s", (int)(link - t), t,
					 m->masses[l->a].name,
					 l->b == FS_GROUND ? "ground" : m->masses[l->b].name, link + 5);
			} else {
				snprintf(w, sizeof w, "%s", t);
			}
			size_t len = strlen(w) + 1;
			if (at + len > n)
				break;
			memcpy(s->word_buf + at, w, len);
			s->words[k++] = s->word_buf + at;
			at += len;
		}
	}
	s->words[k] = NULL;
	free(src);
}

/* The preset's own sweep (its first axis and metric), or e over 0.99..1.01. */
static void defaults(const tui_app *app, sweep_state *s)
{
	const fs_sweep_spec *sp = &app->cfg.sweep;
	snprintf(s->path[0], sizeof s->path[0], "reference.e");
	snprintf(s->range[0], sizeof s->range[0], "0.99:1.01:21");
	snprintf(s->metric, sizeof s->metric, "%s", sp->n_metrics ? sp->metrics[0] : "x0_pp");
	for (int a = 0; a < 2 && a < sp->n_params; a++) {
		const char *eq = strchr(sp->params[a], '=');
		if (!eq)
			continue;
		snprintf(s->path[a], sizeof s->path[a], "%.*s", (int)(eq - sp->params[a]), sp->params[a]);
		snprintf(s->range[a], sizeof s->range[a], "%s", eq + 1);
	}
}

static void *sweep_create(tui_app *app)
{
	sweep_state *s = calloc(1, sizeof *s);
	if (!s || !(s->base = malloc(sizeof *s->base))) {
		free(s);
		return NULL;
	}
	tui_job_init(&s->job);
	defaults(app, s);
	if (!(s->mc = tui_mc_create(app))) {
		free(s->base);
		free(s);
		return NULL;
	}
	return s;
}

static void sweep_destroy(void *p)
{
	sweep_state *s = p;
	tui_job_clear(&s->job);
	fs_sweep_free(&s->sw);
	tui_mc_destroy(s->mc);
	free(s->base);
	free(s->word_buf);
	free(s->plot_buf);
	free(s);
}

/* -------------------------------------------------------------- job */

static void *job_main(void *arg)
{
	sweep_state *s = arg;
	fs_error_clear(&s->err);
	s->rc = fs_sweep_run(s->sw, s->threads, &s->job.cancel, tui_job_progress,
			     &s->job, &s->err);
	return NULL;
}

static int n_axes(const sweep_state *s)
{
	return s->path[1][0] ? 2 : 1;
}

/* Builds the sweep from the fields and starts its thread. */
static void start(tui_app *app, sweep_state *s)
{
	if (tui_job_busy(&s->job)) {
		tui_msg(app, true, "a sweep is running: c cancels it");
		return;
	}
	fs_sweep_axis axes[2];
	memset(axes, 0, sizeof axes);
	fs_error err;
	int na = n_axes(s), ok = 0;
	for (; ok < na; ok++) {
		char text[FS_SWEEP_PATH_MAX + RANGE_MAX + 2];
		snprintf(text, sizeof text, "%s=%s", s->path[ok], s->range[ok]);
		if (fs_sweep_axis_parse(text, &axes[ok], &err))
			break;
	}
	fs_sweep_free(&s->sw);
	const char *metrics[1] = {s->metric};
	*s->base = app->cfg;
	fs_status st = ok < na ? FS_ERR_INPUT
		: fs_sweep_create(s->base, axes, na, metrics, 1, &s->sw, &err);
	for (int a = 0; a < ok; a++)
		fs_sweep_axis_clear(&axes[a]);
	if (st) {
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	s->pick[0] = s->pick[1] = 0;
	if (!tui_job_start(&s->job, job_main, s, fs_sweep_n_points(s->sw))) {
		fs_sweep_free(&s->sw);
		tui_msg(app, true, "cannot start the sweep thread");
		return;
	}
	tui_msg(app, false, "sweep of %zu points started", fs_sweep_n_points(s->sw));
}

static bool sweep_busy(void *p)
{
	sweep_state *s = p;
	return tui_job_busy(&s->job) || tui_mc_busy(s->mc);
}

static int sweep_poll(tui_app *app, void *p)
{
	sweep_state *s = p;
	int mask = tui_mc_poll(app, s->mc);
	tui_job_state js = tui_job_poll(&s->job);
	if (js == TUI_JOB_IDLE)
		return mask;
	if (js == TUI_JOB_RUNNING)
		return TUI_REDRAW; /* the progress bar moves */
	size_t done = atomic_load(&s->job.done), total = fs_sweep_n_points(s->sw);
	if (s->rc == FS_ERR_CANCELLED)
		tui_msg(app, false, "sweep cancelled: %zu of %zu points kept", done, total);
	else if (s->rc)
		tui_msg(app, true, "%s", s->err.msg);
	else
		tui_msg(app, false, "sweep done: %zu points", total);
	return TUI_REDRAW;
}

/* ------------------------------------------------------------ results */

static size_t axis_n(const sweep_state *s, int a)
{
	size_t total = fs_sweep_n_points(s->sw);
	if (fs_sweep_n_axes(s->sw) == 1)
		return a == 0 ? total : 1;
	/* the first axis varies slowest: count the points of its first value */
	size_t n2 = 1;
	while (n2 < total && fs_sweep_param(s->sw, n2, 0) == fs_sweep_param(s->sw, 0, 0))
		n2++;
	return a == 1 ? n2 : total / n2;
}

static size_t pick_index(const sweep_state *s)
{
	return fs_sweep_n_axes(s->sw) == 1 ? (size_t)s->pick[0]
	       : (size_t)s->pick[0] * axis_n(s, 1) + (size_t)s->pick[1];
}

static void load_point(tui_app *app, sweep_state *s)
{
	if (!s->sw || tui_job_busy(&s->job)) {
		tui_msg(app, true, "no finished sweep to load from");
		return;
	}
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return;
	*c = app->cfg;
	size_t i = pick_index(s);
	char what[300] = "loaded", as[200];
	fs_error err;
	for (int a = 0; a < fs_sweep_n_axes(s->sw); a++) {
		snprintf(as, sizeof as, "%s=%.15g", fs_sweep_axis_path(s->sw, a),
			 fs_sweep_param(s->sw, i, a));
		if (fs_preset_set(c, as, &err)) {
			tui_msg(app, true, "%s", err.msg);
			free(c);
			return;
		}
		size_t l = strlen(what);
		snprintf(what + l, sizeof what - l, " %s", as);
	}
	tui_apply_config(app, c, what);
	free(c);
}

/* ------------------------------------------------------------ draw */

static void draw_form(tui_app *app, sweep_state *s, tui_rect r)
{
	static const tui_field fields[N_FIELDS] = {
		{"axis 1 path", NULL, ""}, {"axis 1 range", NULL, ""},
		{"axis 2 path", NULL, ""}, {"axis 2 range", NULL, ""},
		{"metric", NULL, ""}, {"threads", NULL, ""}};
	char thr[16];
	snprintf(thr, sizeof thr, "%d", s->threads);
	const char *local[N_FIELDS] = {s->path[0], s->range[0],
		s->path[1][0] ? s->path[1] : "(none)", s->path[1][0] ? s->range[1] : "-",
		s->metric, s->threads ? thr : "all cores"};
	tui_box(app, r, s->results_focus ? "Sweep" : "Sweep *");
	tui_rect in = tui_inner(r);
	tui_form_draw(app, (tui_rect){in.y, in.x, N_FIELDS, in.w}, fields, N_FIELDS,
		      local, s->field, !s->results_focus);
	tui_print(in.y + N_FIELDS + 1, in.x, in.w, 0, "range START:STOP:N or v1,v2,...");
	tui_print(in.y + N_FIELDS + 2, in.x, in.w, 0, "r runs  c cancels  l loads the point");
}

/* [####....] done/total, and (not in a script, whose dumps must not
 * depend on the clock) the points per second and the time left. */
static void draw_progress(tui_app *app, sweep_state *s, tui_rect r)
{
	size_t done = atomic_load(&s->job.done), total = atomic_load(&s->job.total);
	if (!app->scripted && r.h >= 1) {
		double dt = (tui_job_now_ms() - s->job.t_start_ms) / 1e3;
		double rate = dt > 0 ? (double)done / dt : 0;
		if (done > 0 && rate > 0)
			tui_print(r.y + 1, r.x, r.w, 0, "%.1f points/s, about %.0f s left",
				  rate, (double)(total - done) / rate);
		else
			tui_print(r.y + 1, r.x, r.w, 0, "starting...");
	}
	tui_job_draw_bar(app, &s->job, r.y, r.x, r.w);
}

static void draw_table(tui_app *app, sweep_state *s, tui_rect r)
{
	tui_box(app, r, "Points");
	tui_rect in = tui_inner(r);
	size_t n = fs_sweep_n_points(s->sw), sel = pick_index(s);
	int na = fs_sweep_n_axes(s->sw);
	tui_print(in.y, in.x, in.w, A_BOLD, "%-10s%-10s%s", "axis 1", na > 1 ? "axis 2" : "", s->metric);
	int f, vis = tui_list_window((int)n, in.h - 1, (int)sel, &f);
	size_t first = (size_t)f;
	for (size_t i = first; i < first + (size_t)vis; i++) {
		char a[24], b[24] = "", m[24];
		tui_num_fit(a, sizeof a, fs_sweep_param(s->sw, i, 0), 5, NULL, 9);
		if (na > 1)
			tui_num_fit(b, sizeof b, fs_sweep_param(s->sw, i, 1), 5, NULL, 9);
		const char *e = fs_sweep_point_error(s->sw, i);
		tui_print(in.y + 1 + (int)(i - first), in.x, in.w - 1, i == sel ? A_REVERSE : 0,
			  "%-10s%-10s%s", a, b, e ? "failed" :
			  tui_num_fit(m, sizeof m, fs_sweep_metric(s->sw, i, 0), 6, NULL, in.w - 21));
	}
	tui_list_more(in.y + 1 + vis, in.x, in.w - 1, 0, f, vis, (int)n);
}

static void draw_chart1(tui_app *app, sweep_state *s, tui_rect r)
{
	size_t n = fs_sweep_n_points(s->sw);
	double *x = malloc(2 * n * sizeof *x);
	if (!x)
		return;
	for (size_t i = 0; i < n; i++) {
		x[i] = fs_sweep_param(s->sw, i, 0);
		x[n + i] = fs_sweep_metric(s->sw, i, 0);
	}
	tui_series se = {x, x + n, n, 1, TUI_C_S1, '*'};
	tui_axes ax = {x[0], x[n - 1], 0, 0, false, true, NULL, fs_sweep_axis_path(s->sw, 0)};
	if (!(ax.xmax > ax.xmin))
		ax.xmin -= 0.5, ax.xmax += 0.5;
	tui_print(r.y, r.x, r.w, A_BOLD, "%s vs %s", s->metric, fs_sweep_axis_path(s->sw, 0));
	tui_chart_map m = tui_chart_lines(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, &se, 1, &ax);
	int cy, cx, k = s->pick[0];
	if (tui_chart_cell(&m, x[k], x[n + k], &cy, &cx))
		mvaddch(cy, cx, 'O' | A_BOLD | tui_color(app, TUI_C_MARK));
	free(x);
}

/* The metric against the last axis, one line per value of the first (the
 * first PLOT_MAX_SERIES rows of the heat map); points not run are gaps. */
static bool sweep_plot(tui_app *app, void *p, plot_figure *fig)
{
	sweep_state *s = p;
	if (!s->sw || tui_job_busy(&s->job))
		return false;
	int two = fs_sweep_n_axes(s->sw) > 1;
	size_t n1 = two ? axis_n(s, 0) : 1, n2 = two ? axis_n(s, 1) : fs_sweep_n_points(s->sw);
	size_t rows = n1 < PLOT_MAX_SERIES ? n1 : PLOT_MAX_SERIES;
	free(s->plot_buf);
	s->plot_buf = malloc(sizeof(double) * 2 * n2 * rows + 1);
	if (!s->plot_buf)
		return false;
	snprintf(s->plot_title, sizeof s->plot_title, "%s: sweep",
		 app->cfg.name[0] ? app->cfg.name : app->path);
	*fig = (plot_figure){ .title = s->plot_title, .n = 1 };
	fig->p[0] = (plot_panel){ .xlabel = fs_sweep_axis_path(s->sw, two),
				  .ylabel = s->metric };
	for (size_t r = 0; r < rows; r++) {
		double *x = s->plot_buf + 2 * n2 * r, *y = x + n2;
		for (size_t j = 0; j < n2; j++) {
			size_t i = r * n2 + j;
			x[j] = fs_sweep_param(s->sw, i, two);
			y[j] = fs_sweep_point_done(s->sw, i) ? fs_sweep_metric(s->sw, i, 0) : NAN;
		}
		if (two)
			snprintf(s->plot_lab[r], sizeof s->plot_lab[r], "%s = %g",
				 fs_sweep_axis_path(s->sw, 0), fs_sweep_param(s->sw, r * n2, 0));
		plot_add(&fig->p[0], two ? s->plot_lab[r] : s->metric, x, y, n2, 1,
			 n2 < 12 ? PLOT_POINTS : PLOT_LINE);
	}
	return true;
}

static void draw_chart2(tui_app *app, sweep_state *s, tui_rect r)
{
	int n1 = (int)axis_n(s, 0), n2 = (int)axis_n(s, 1);
	double *z = malloc(((size_t)n1 * (size_t)n2 + (size_t)n1 + (size_t)n2) * sizeof *z);
	if (!z)
		return;
	double *y1 = z + n1 * n2, *x2 = y1 + n1;
	for (int i = 0; i < n1; i++)
		for (int j = 0; j < n2; j++) { /* -inf: not run; NaN: failed */
			size_t k = (size_t)(i * n2 + j);
			z[i * n2 + j] = fs_sweep_point_done(s->sw, k) ? fs_sweep_metric(s->sw, k, 0)
								     : -INFINITY;
		}
	for (int i = 0; i < n1; i++)
		y1[i] = fs_sweep_param(s->sw, (size_t)(i * n2), 0);
	for (int j = 0; j < n2; j++)
		x2[j] = fs_sweep_param(s->sw, (size_t)j, 1);
	tui_print(r.y, r.x, r.w, A_BOLD, "%s: rows %s, columns %s", s->metric,
		  fs_sweep_axis_path(s->sw, 0), fs_sweep_axis_path(s->sw, 1));
	tui_heatmap(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, z, n2, n1, x2, y1,
		    s->pick[0], s->pick[1]);
	free(z);
}

static void sweep_draw(tui_app *app, void *p, tui_rect r)
{
	sweep_state *s = p;
	if (s->mc_on) {
		tui_mc_draw(app, s->mc, r, FORM_W);
		return;
	}
	tui_rect form = {r.y, r.x, N_FIELDS + 5, FORM_W};
	draw_form(app, s, form);
	tui_rect res = {r.y, r.x + FORM_W + 1, r.h, r.w - FORM_W - 1};
	if (tui_job_busy(&s->job)) {
		tui_print(res.y, res.x, res.w, A_BOLD, "running on the core's threads...");
		draw_progress(app, s, (tui_rect){res.y + 2, res.x, 2, res.w});
		return;
	}
	if (!s->sw) {
		tui_print(res.y, res.x, res.w, 0, "no sweep yet: r runs it");
		return;
	}
	draw_table(app, s, (tui_rect){r.y + form.h, r.x, r.h - form.h, FORM_W});
	if (fs_sweep_n_axes(s->sw) == 1)
		draw_chart1(app, s, res);
	else
		draw_chart2(app, s, res);
}

/* ---------------------------------------------------------- actions */

static void complete_field(tui_app *app, void *p, char *buf, size_t n)
{
	tui_complete_words(app, buf, n, ((sweep_state *)p)->words);
}

static void begin_edit(tui_app *app, sweep_state *s)
{
	static const char *const prompts[N_FIELDS] = {
		"axis 1 path (Tab completes)", "axis 1 range START:STOP:N or v1,v2,...",
		"axis 2 path (empty: one axis)", "axis 2 range", "metric (Tab completes)",
		"threads (0: all cores)"};
	char thr[16];
	snprintf(thr, sizeof thr, "%d", s->threads);
	const char *init[N_FIELDS] = {s->path[0], s->range[0], s->path[1], s->range[1],
				      s->metric, thr};
	tui_complete_fn c = NULL;
	if (s->field == F_PATH1 || s->field == F_PATH2) {
		split_words(s, fs_preset_paths(), NULL, &app->cfg.model);
		c = complete_field;
	} else if (s->field == F_METRIC) {
		split_words(s, fs_metric_names(), NULL, NULL);
		c = complete_field;
	}
	tui_edit_begin(app, s->field, init[s->field], c, "%s", prompts[s->field]);
}

/* The set-up on show into the preset's sweep: (its first two axes and its
 * first metric; any further ones the preset had are kept), so that a save
 * keeps it and `flightstand sweep PRESET` runs the same grid. */
static void store_setup(tui_app *app, const sweep_state *s)
{
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return;
	*c = app->cfg;
	fs_sweep_spec *sp = &c->sweep;
	int na = s->path[1][0] ? 2 : 1;
	for (int a = 0; a < na; a++)
		snprintf(sp->params[a], sizeof sp->params[a], "%s=%s", s->path[a], s->range[a]);
	if (sp->n_params < na || (na == 1 && sp->n_params == 2))
		sp->n_params = na;
	snprintf(sp->metrics[0], sizeof sp->metrics[0], "%s", s->metric);
	if (!sp->n_metrics)
		sp->n_metrics = 1;
	tui_apply_config(app, c, "sweep set-up (saved with the preset)");
	free(c);
}

static int sweep_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	sweep_state *s = p;
	if (tag >= TUI_MC_TAG0)
		return tui_mc_edit_done(app, s->mc, tag, text);
	switch (tag) {
	case F_PATH1: snprintf(s->path[0], sizeof s->path[0], "%s", text); break;
	case F_RANGE1: snprintf(s->range[0], sizeof s->range[0], "%s", text); break;
	case F_PATH2: snprintf(s->path[1], sizeof s->path[1], "%s", text); break;
	case F_RANGE2: snprintf(s->range[1], sizeof s->range[1], "%s", text); break;
	case F_METRIC:
		if (!fs_sweep_metric_known(text)) {
			tui_msg(app, true, "unknown metric '%s' (%s)", text,
				fs_metric_names());
			return TUI_REDRAW;
		}
		snprintf(s->metric, sizeof s->metric, "%s", text);
		break;
	case F_THREADS: {
		char *end;
		long v = strtol(text, &end, 10);
		if (end == text || *end || v < 0 || v > 1024) {
			tui_msg(app, true, "threads: a whole number 0..1024 (0: all cores)");
			return TUI_REDRAW;
		}
		s->threads = (int)v;
		break;
	}
	}
	if (tag != F_THREADS)
		store_setup(app, s);
	else
		tui_msg(app, false, "sweep field set (r runs)");
	return TUI_REDRAW;
}

/* Moves the grid point (results focus). */
static void move_pick(sweep_state *s, int d0, int d1)
{
	if (!s->sw || tui_job_busy(&s->job))
		return;
	int n0 = (int)axis_n(s, 0), n1 = (int)axis_n(s, 1);
	s->pick[0] += d0, s->pick[1] += d1;
	if (s->pick[0] < 0) s->pick[0] = 0;
	if (s->pick[0] >= n0) s->pick[0] = n0 - 1;
	if (s->pick[1] < 0) s->pick[1] = 0;
	if (s->pick[1] >= n1) s->pick[1] = n1 - 1;
}

static int sweep_action(tui_app *app, void *p, tui_action a)
{
	sweep_state *s = p;
	bool one = !s->sw || fs_sweep_n_axes(s->sw) == 1;
	if (a == ACT_MODE) {
		s->mc_on = !s->mc_on;
		tui_msg(app, false, s->mc_on ? "Monte Carlo mode: the preset's "
			"uncertainty: section (m: grid sweep)" : "grid sweep mode");
		return TUI_REDRAW;
	}
	if (s->mc_on)
		return tui_mc_action(app, s->mc, a);
	switch (a) {
	case ACT_UP:
		if (s->results_focus) move_pick(s, -1, 0);
		else s->field = (s->field + N_FIELDS - 1) % N_FIELDS;
		break;
	case ACT_DOWN:
		if (s->results_focus) move_pick(s, 1, 0);
		else s->field = (s->field + 1) % N_FIELDS;
		break;
	case ACT_LEFT: if (s->results_focus) move_pick(s, one ? -1 : 0, one ? 0 : -1); break;
	case ACT_RIGHT: if (s->results_focus) move_pick(s, one ? 1 : 0, one ? 0 : 1); break;
	case ACT_PGUP: if (s->results_focus) move_pick(s, -10, 0); break;
	case ACT_PGDN: if (s->results_focus) move_pick(s, 10, 0); break;
	case ACT_HOME: if (s->results_focus) move_pick(s, -1000000, 0); break;
	case ACT_END: if (s->results_focus) move_pick(s, 1000000, 0); break;
	case ACT_NEXT: s->results_focus = !s->results_focus; break;
	case ACT_EDIT:
		if (s->results_focus) load_point(app, s);
		else begin_edit(app, s);
		break;
	case ACT_RUN: start(app, s); break;
	case ACT_CANCEL:
		if (tui_job_busy(&s->job)) {
			tui_job_cancel(&s->job);
			tui_msg(app, false, "cancelling the sweep...");
		}
		break;
	case ACT_LOAD: load_point(app, s); break;
	default: return 0;
	}
	return TUI_REDRAW;
}

static const tui_binding sweep_keys[] = {
	{KEY_UP, ACT_UP, "select a field / grid point"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{KEY_LEFT, ACT_LEFT, NULL},
	{KEY_RIGHT, ACT_RIGHT, NULL},
	{KEY_PPAGE, ACT_PGUP, "results: ten rows up / down"},
	{KEY_NPAGE, ACT_PGDN, NULL},
	{KEY_HOME, ACT_HOME, "results: the first / last row"},
	{KEY_END, ACT_END, NULL},
	{'\t', ACT_NEXT, "fields / results"},
	{'\n', ACT_EDIT, "edit the field"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{'r', ACT_RUN, "run the sweep (on all cores)"},
	{'c', ACT_CANCEL, "cancel the sweep"},
	{27, ACT_CANCEL, NULL},
	{'l', ACT_LOAD, "load the selected grid point"},
	{'m', ACT_MODE, "Monte Carlo of the uncertainty: / grid sweep"},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_sweep = {
	.keys = sweep_keys,
	.plot = sweep_plot,
	.name = "Sweep",
	.create = sweep_create,
	.destroy = sweep_destroy,
	.draw = sweep_draw,
	.action = sweep_action,
	.edit_done = sweep_edit_done,
	.busy = sweep_busy,
	.poll = sweep_poll,
};
