/*
 * screen_run.c - the Run screen: a simulated firing (run.h) drawn as
 * stacked strip charts of x0, F and T_ind (channels can be added and
 * removed) over one shared time axis, zoom and pan in time, the stand, the
 * free flight or both overlaid, e and f nudged in fine or coarse steps
 * with an immediate re-run, and the run summary and the preset's checks
 * beside the charts; in "both" the fidelity of the stand to flight
 * (fidelity.h) under the summary, with a key that toggles
 * reference.compensation.  The firing, the summary, the checks and the
 * fidelity come from the core (fs_run_*, fs_checks_eval,
 * fs_fidelity_compute).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engines/fidelity.h"
#include "sim/run.h"
#include "tui/tui.h"

#define MAX_STRIPS 6
#define SUMMARY_W 31
#define SUMMARY_W_BOTH 37 /* two columns of values */
#define FIDELITY_H 10   /* rows of the fidelity box in "both"           */
#define FINE_STEP 0.001
#define COARSE_STEP 0.01

enum { VIEW_STAND, VIEW_FLIGHT, VIEW_BOTH };
enum { TAG_EF = 1, TAG_CHANNEL };
#define ACT_PIN ((tui_action)(ACT_SCREEN_OWN + 0))
#define ACT_UNPIN ((tui_action)(ACT_SCREEN_OWN + 1))

typedef struct {
	fs_run *run;
	fs_summary sum;
	unsigned long gen; /* app->gen it was run for; 0 = never     */
	char err[FS_ERROR_MSG_MAX];
	double ms;
} firing;

typedef struct {
	fs_fidelity fid;
	unsigned long gen; /* app->gen + 1 it was computed for; 0 = never */
	char err[FS_ERROR_MSG_MAX];
} fidelity_view;

/* Pinned runs: earlier stand firings kept on the strips, oldest first. */
#define MAX_PINS 6
typedef struct {
	fs_run *run;
	char label[48];
} pin;

typedef struct {
	firing stand, flight;
	pin pins[MAX_PINS];
	int n_pins;
	fidelity_view fid;
	int view;
	char ch[MAX_STRIPS][FS_NAME_MAX];
	int n_ch, sel;
	double t0, t1; /* time window; t1 <= t0: the whole run */
	bool coarse;
	const char *names[256]; /* channel names for completion */
	char plot_lab[MAX_STRIPS][48], plot_title[FS_PATH_MAX + 32];
} run_state;

static void *run_create(tui_app *app)
{
	(void)app;
	run_state *s = calloc(1, sizeof *s);
	if (!s)
		return NULL;
	static const char *const def[] = {"x0", "F", "T_ind"};
	for (int i = 0; i < 3; i++)
		snprintf(s->ch[i], sizeof s->ch[i], "%s", def[i]);
	s->n_ch = 3;
	return s;
}

static void run_destroy(void *p)
{
	run_state *s = p;
	for (int i = 0; i < s->n_pins; i++)
		fs_run_free(&s->pins[i].run);
	fs_run_free(&s->stand.run);
	fs_run_free(&s->flight.run);
	free(s);
}

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* Runs cfg in mode into f (keeps the trace for the charts). */
static void fire(tui_app *app, firing *f, fs_mode mode)
{
	fs_error err;
	fs_error_clear(&err);
	double t0 = now_ms();
	fs_run_free(&f->run);
	f->err[0] = '\0';
	f->gen = app->gen + 1; /* stamped even on failure: no retry loop */
	if (fs_run_create(&app->cfg, mode, &f->run, &err) ||
	    fs_run_all(f->run, NULL, &err)) {
		snprintf(f->err, sizeof f->err, "%s", err.msg);
		fs_run_free(&f->run);
		return;
	}
	fs_run_summary(f->run, &f->sum);
	f->ms = now_ms() - t0;
}

static void run_update(tui_app *app, void *p)
{
	run_state *s = p;
	if (s->view != VIEW_FLIGHT && s->stand.gen != app->gen + 1)
		fire(app, &s->stand, FS_MODE_STAND);
	if (s->view != VIEW_STAND && s->flight.gen != app->gen + 1)
		fire(app, &s->flight, FS_MODE_FLIGHT);
	if (s->view == VIEW_BOTH && s->fid.gen != app->gen + 1) {
		fs_error err;
		fs_error_clear(&err);
		s->fid.gen = app->gen + 1;
		s->fid.err[0] = '\0';
		if (fs_fidelity_compute(&app->cfg, NULL, &s->fid.fid, &err))
			snprintf(s->fid.err, sizeof s->fid.err, "%s", err.msg);
	}
}

/* ------------------------------------------------------------ draw */

static const fs_system *any_system(const run_state *s)
{
	if (s->view != VIEW_FLIGHT && s->stand.run)
		return fs_run_system(s->stand.run);
	if (s->view != VIEW_STAND && s->flight.run)
		return fs_run_system(s->flight.run);
	return NULL;
}

static void window(const tui_app *app, const run_state *s, double *t0, double *t1)
{
	if (s->t1 > s->t0) {
		*t0 = s->t0, *t1 = s->t1;
	} else {
		*t0 = 0, *t1 = app->cfg.run.duration_s;
	}
}

/* A series of channel name from firing f (n = 0 if absent). */
static tui_series series_run(const fs_run *run, const char *name, int color, char glyph)
{
	tui_series se = {NULL, NULL, 0, 1, color, glyph};
	if (!run)
		return se;
	const fs_system *sys = fs_run_system(run);
	const fs_trace *tr = fs_run_trace(run);
	int c = fs_system_channel_index(sys, name), ct = fs_system_channel_index(sys, "t");
	if (c < 0 || ct < 0)
		return se;
	se.x = tr->data + ct;
	se.y = tr->data + c;
	se.n = tr->n_samples;
	se.stride = (size_t)tr->n_ch;
	return se;
}

static tui_series series_of(const firing *f, const char *name, int color, char glyph)
{
	return series_run(f->run, name, color, glyph);
}

/* Each pin's colour and, without colours, glyph: apart from the current
 * run's (TUI_C_S1, braille or '*') and the flight's (TUI_C_S2, '+'). */
static const int pin_color[MAX_PINS] = {TUI_C_S3, TUI_C_S4, TUI_C_MARK, TUI_C_S2,
					TUI_C_HEAT0 + 1, TUI_C_HEAT0 + 3};
static const char pin_glyph[MAX_PINS] = {'o', 'x', '#', '%', '@', '&'};

static void draw_strip(tui_app *app, run_state *s, int i, tui_rect r, bool last)
{
	const fs_system *sys = any_system(s);
	int c = sys ? fs_system_channel_index(sys, s->ch[i]) : -1;
	const char *unit = c >= 0 ? fs_system_channel_unit(sys, c) : "?";
	attr_t a = i == s->sel ? A_BOLD | A_REVERSE : A_BOLD;
	tui_print(r.y, r.x, 24, a, " %s [%s] ", s->ch[i], unit);
	if (c < 0)
		tui_print(r.y, r.x + 26, r.w - 26, tui_color(app, TUI_C_ERROR),
			  "no channel '%s' in this mode", s->ch[i]);
	tui_series se[2 + MAX_PINS];
	int n = 0;
	if (s->view != VIEW_FLIGHT)
		se[n++] = series_of(&s->stand, s->ch[i], TUI_C_S1, '*');
	if (s->view != VIEW_STAND)
		se[n++] = series_of(&s->flight, s->ch[i], TUI_C_S2, '+');
	for (int k = 0; k < s->n_pins; k++)
		se[n++] = series_run(s->pins[k].run, s->ch[i], pin_color[k], pin_glyph[k]);
	tui_axes ax = {0, 0, 0, 0, false, last, NULL, last ? "t [s]" : NULL};
	window(app, s, &ax.xmin, &ax.xmax);
	tui_chart_glyphs(s->n_pins > 0);
	tui_chart_lines(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, se, n, &ax);
	tui_chart_glyphs(false);
}

/* The strips on show as a figure: the same channels, modes and window. */
static bool run_plot(tui_app *app, void *p, plot_figure *fig)
{
	run_state *s = p;
	const fs_system *sys = any_system(s);
	if (!sys || !s->n_ch)
		return false;
	static const char *const views[] = {"stand", "flight", "stand and flight"};
	snprintf(s->plot_title, sizeof s->plot_title, "%s (%s mode)",
		 app->cfg.name[0] ? app->cfg.name : app->path, views[s->view]);
	*fig = (plot_figure){ .title = s->plot_title };
	double t0, t1;
	window(app, s, &t0, &t1);
	for (int i = 0; i < s->n_ch && fig->n < PLOT_MAX_PANELS; i++) {
		int c = fs_system_channel_index(sys, s->ch[i]);
		plot_panel *pn = &fig->p[fig->n++];
		snprintf(s->plot_lab[i], sizeof s->plot_lab[i], "%s [%s]", s->ch[i],
			 c >= 0 ? fs_system_channel_unit(sys, c) : "?");
		pn->xlabel = "t [s]";
		pn->ylabel = s->plot_lab[i];
		for (int k = 0; k < 2; k++) {
			if (s->view == (k ? VIEW_STAND : VIEW_FLIGHT))
				continue;
			tui_series se = series_of(k ? &s->flight : &s->stand, s->ch[i], 0, 0);
			size_t i0 = 0, i1 = se.n;
			while (i0 < se.n && se.x[i0 * se.stride] < t0)
				i0++;
			while (i1 > i0 && se.x[(i1 - 1) * se.stride] > t1)
				i1--;
			if (i1 > i0)
				plot_add(pn, k ? "flight" : "stand", se.x + i0 * se.stride,
					 se.y + i0 * se.stride, i1 - i0, se.stride, PLOT_LINE);
		}
		for (int k = 0; k < s->n_pins; k++) {
			tui_series se = series_run(s->pins[k].run, s->ch[i], 0, 0);
			size_t i0 = 0, i1 = se.n;
			while (i0 < se.n && se.x[i0 * se.stride] < t0)
				i0++;
			while (i1 > i0 && se.x[(i1 - 1) * se.stride] > t1)
				i1--;
			if (i1 > i0)
				plot_add(pn, s->pins[k].label, se.x + i0 * se.stride,
					 se.y + i0 * se.stride, i1 - i0, se.stride, PLOT_LINE);
		}
	}
	return true;
}

static void draw_header(tui_app *app, run_state *s, tui_rect r)
{
	static const char *const views[] = {"stand", "flight", "stand*+flight+"};
	char e[24], f[24], a[24], b[24];
	double t0, t1;
	window(app, s, &t0, &t1);
	fs_compensation comp = app->cfg.reference.compensation;
	char step[32], line[160];
	snprintf(step, sizeof step, "  step %s %s", s->coarse ? "0.01" : "0.001",
		 s->coarse ? "coarse" : "fine");
	/* the step goes first when it does not fit, then the blanks around = */
	for (int k = 0; k < 3; k++) {
		snprintf(line, sizeof line, k < 2 ? "mode %s  e = %s  f = %s%s%s%s  t %s..%s s"
			 : "mode %s  e=%s f=%s%s%s%s  t %s..%s s",
			 views[s->view], tui_num(e, sizeof e, app->cfg.reference.e, 6),
			 tui_num(f, sizeof f, app->cfg.reference.f, 6),
			 comp ? "  comp " : "", comp ? fs_compensation_names[comp] : "",
			 k ? "" : step, tui_num(a, sizeof a, t0, 4), tui_num(b, sizeof b, t1, 4));
		if (tui_text_cols(line) <= r.w)
			break;
	}
	tui_print(r.y, r.x, r.w, 0, "%s", line);
}

/* The pins' legend: each pin's glyph (its colour) and label, then the
 * current run's. */
static void draw_legend(tui_app *app, run_state *s, int y, int x, int w)
{
	int at = x;
	for (int k = 0; k < s->n_pins && at < x + w; k++) {
		char e[64];
		int len = snprintf(e, sizeof e, "%c %s", pin_glyph[k], s->pins[k].label);
		tui_print(y, at, x + w - at, A_BOLD | tui_color(app, pin_color[k]), "%s", e);
		at += len + 2;
	}
	if (at < x + w)
		tui_print(y, at, x + w - at, A_BOLD | tui_color(app, TUI_C_S1), "%s now",
			  app->color ? "-" : (app->ascii ? "*" : "braille"));
}

static void draw_strips(tui_app *app, run_state *s, tui_rect r)
{
	draw_header(app, s, r);
	if (s->n_pins) {
		draw_legend(app, s, r.y + 1, r.x, r.w);
		r.y++, r.h--;
	}
	int avail = r.h - 2; /* header and the time labels */
	if (s->n_ch == 0) {
		tui_print(r.y + 2, r.x + 2, r.w - 4, 0, "no strips: press a to add a channel");
		return;
	}
	int h = avail / s->n_ch;
	int y = r.y + 1;
	for (int i = 0; i < s->n_ch; i++) {
		bool last = i == s->n_ch - 1;
		int hh = last ? r.y + r.h - y : h;
		draw_strip(app, s, i, (tui_rect){y, r.x, hh, r.w}, last);
		y += h;
	}
}

/* v with 5 significant digits, or fewer when that is more than 9
 * characters ("-1.137e-13"): a column of the "both" summary. */
static const char *col_num(char *buf, size_t n, double v)
{
	return tui_num_fit(buf, n, v, 5, NULL, 9);
}

/* One summary row: label, stand value, flight value, unit. */
static void sum_row(tui_app *app, run_state *s, int y, int x, const char *label,
		    const char *metric, const char *unit)
{
	char a[24], b[24];
	double vs = NAN, vf = NAN;
	if (s->stand.run) fs_summary_metric(&s->stand.sum, metric, &vs);
	if (s->flight.run) fs_summary_metric(&s->flight.sum, metric, &vf);
	const char *u = tui_unit(&app->cfg, unit);
	if (s->view == VIEW_BOTH) /* at most 9 characters a value, so the
				   * columns always keep a space between them */
		tui_print(y, x, SUMMARY_W_BOTH - 3, 0, "%-10s%-10s%-10s%s", label,
			  col_num(a, sizeof a, vs), col_num(b, sizeof b, vf), u);
	else
		tui_num_row(y, x, SUMMARY_W - 2, 0, label, 11,
			    s->view == VIEW_STAND ? vs : vf, 6, u, 11);
}

/* The checks as `check` reports them: a failure marked expect: fail is
 * XFAIL and does not fail the verdict; a pass marked so is XPASS. */
static void draw_checks(tui_app *app, const firing *f, int y, int x, int ymax)
{
	fs_check_result res;
	fs_error err;
	if (!f->run || app->cfg.n_checks == 0)
		return;
	if (fs_checks_eval(&app->cfg, &f->sum, &res, &err)) {
		tui_print_wrap(y, x, SUMMARY_W - 3, ymax - y, tui_color(app, TUI_C_ERROR),
			       err.msg);
		return;
	}
	int failed = 0, xfail = 0;
	for (int i = 0; i < res.n; i++) {
		bool xf = app->cfg.checks[i].expect_fail;
		failed += !res.passed[i] && !xf;
		xfail += !res.passed[i] && xf;
	}
	char extra[48] = "";
	if (xfail)
		snprintf(extra, sizeof extra, " (%d expected failure%s)", xfail, xfail > 1 ? "s" : "");
	char verdict[96];
	snprintf(verdict, sizeof verdict, "checks (stand): %s%s", failed ? "FAIL" : "PASS", extra);
	y += tui_print_wrap(y, x, SUMMARY_W - 3, ymax - y > 2 ? 2 : ymax - y, A_BOLD, verdict);
	int first, shown = tui_list_window(res.n, ymax - y, 0, &first);
	for (int i = 0; i < shown; i++) {
		const fs_check *c = &app->cfg.checks[i];
		bool xf = c->expect_fail, ok = res.passed[i];
		const char *tag = ok ? (xf ? "XPASS" : "ok  ") : (xf ? "XFAIL" : "FAIL");
		char line[FS_NAME_MAX + 32];
		int lw = snprintf(line, sizeof line, "%s %s ", tag, c->metric);
		tui_num_row(y++, x, SUMMARY_W - 2, tui_color(app, ok || xf ? TUI_C_OK : TUI_C_ERROR),
			    line, lw, res.value[i], 5, NULL, SUMMARY_W - 3 - lw);
	}
	tui_list_more(y, x, SUMMARY_W - 3, 0, first, shown, res.n);
}

static void draw_summary(tui_app *app, run_state *s, tui_rect r)
{
	tui_box(app, r, "Summary");
	int x = r.x + 1, y = r.y + 1;
	if (s->view == VIEW_BOTH)
		tui_print(y++, x, r.w - 2, A_BOLD, "%-10s%-10s%s", "", "stand", "flight");
	static const char *const rows[][3] = {
		{"x0 p-p", "x0_pp", "length"}, {"max |x0|", "x0_max_abs", "length"},
		{"x0 final", "x0_final", "length"}, {"F max", "F_max", "force"},
		{"T_ind err", "T_ind_err_max", "force"}, {"T_ind rel", "T_ind_err_rel", ""},
		{"xm p-p", "xm_pp", "length"}, {"drift", "drift_amplitude", "length"},
		{"settle", "settle_time", "s"}, {"samples", "samples", ""}};
	for (size_t i = 0; i < sizeof rows / sizeof rows[0] && y < r.y + r.h - 1; i++)
		sum_row(app, s, y++, x, rows[i][0], rows[i][1], rows[i][2]);
	const firing *f = s->view == VIEW_FLIGHT ? &s->flight : &s->stand;
	if (!app->scripted && f->run && y < r.y + r.h - 1)
		tui_print(y++, x, r.w - 2, 0, "%-11s%.0f ms", "run time", f->ms);
	y++;
	for (int k = 0; k < 2; k++) {
		const firing *g = k ? &s->flight : &s->stand;
		if (g->err[0] && y < r.y + r.h - 1)
			tui_print(y++, x, r.w - 2, tui_color(app, TUI_C_ERROR), "%s: %s",
				  k ? "flight" : "stand", g->err);
	}
	if (s->view != VIEW_FLIGHT)
		draw_checks(app, &s->stand, y, x, r.y + r.h - 1);
}

/* One fidelity row: channel, stand/flight peak-to-peak ratio, NRMSE. */
static void fid_row(const fs_fidelity_channel *c, int y, int x, int w)
{
	char a[24], b[24];
	tui_print(y, x, w, 0, "%-12s%-11s%s", c->name, tui_num(a, sizeof a, c->ratio_pp, 5),
		  tui_num(b, sizeof b, c->nrmse, 3));
}

/* The fidelity of item 1 and 2 of docs/fidelity.md: ratios stand/flight of
 * the elastic parts, the prediction, the worst vehicle mass and the modes. */
static void draw_fidelity(tui_app *app, run_state *s, tui_rect r)
{
	const fs_fidelity *f = &s->fid.fid;
	char t[64], a[24];
	snprintf(t, sizeof t, "Fidelity, comp %s (c)",
		 fs_compensation_names[app->cfg.reference.compensation]);
	tui_box(app, r, t);
	int x = r.x + 1, w = r.w - 2, y = r.y + 1, ymax = r.y + r.h - 1;
	if (s->fid.err[0]) {
		tui_print(y, x, w, tui_color(app, TUI_C_ERROR), "%s", s->fid.err);
		return;
	}
	if (s->fid.gen == 0 || f->n_channels < 3)
		return;
	tui_print(y++, x, w, 0, "predicted ratio %s", tui_num(a, sizeof a, f->predicted_ratio, 5));
	tui_print(y++, x, w, A_BOLD, "%-12s%-11s%s", "elastic", "st/fl p-p", "nrmse");
	for (int i = 0; i < 3 && y < ymax; i++)
		fid_row(&f->ch[i], y++, x, w);
	int worst = -1;
	for (int i = 3; i < f->n_channels; i++)
		if (worst < 0 || fabs(f->ch[i].ratio_pp - 1) > fabs(f->ch[worst].ratio_pp - 1))
			worst = i;
	if (worst >= 0 && y < ymax)
		fid_row(&f->ch[worst], y++, x, w);
	if (y >= ymax)
		return;
	tui_print(y++, x, w, A_BOLD, "modes 1-%d, amplitude st/fl", f->n_modes);
	char line[128] = "";
	for (int k = 0; k < f->n_modes; k++) {
		size_t n = strlen(line);
		if (n + 8 >= sizeof line)
			break;
		snprintf(line + n, sizeof line - n, " %.3f", f->mode[k].amplitude_ratio);
	}
	if (y < ymax)
		tui_print(y, x, w, 0, "%s", line);
}

/* The fidelity box in one line, when it has no room: the predicted and
 * the elastic F_interface ratio. */
static void draw_fidelity_line(tui_app *app, run_state *s, int y, int x, int w)
{
	const fs_fidelity *f = &s->fid.fid;
	char a[24], b[24];
	if (s->fid.err[0])
		tui_print(y, x, w - 1, tui_color(app, TUI_C_ERROR), "fidelity: %s", s->fid.err);
	else if (s->fid.gen && f->n_channels >= 3)
		tui_print(y, x, w - 1, 0, "%s st/fl %s, pred %s", f->ch[0].name,
			  tui_num(a, sizeof a, f->ch[0].ratio_pp, 4),
			  tui_num(b, sizeof b, f->predicted_ratio, 4));
}

static void run_draw(tui_app *app, void *p, tui_rect r)
{
	run_state *s = p;
	int sw = s->view == VIEW_BOTH ? SUMMARY_W_BOTH : SUMMARY_W;
	tui_rect left = {r.y, r.x, r.h, r.w - sw - 1};
	tui_rect right = {r.y, r.x + r.w - sw, r.h, sw};
	draw_strips(app, s, left);
	if (s->view == VIEW_BOTH && r.h > 2 * FIDELITY_H) {
		right.h -= FIDELITY_H;
		draw_fidelity(app, s, (tui_rect){right.y + right.h, right.x, FIDELITY_H, sw});
	} else if (s->view == VIEW_BOTH) { /* no room for the box: its one line */
		right.h -= 1;
		draw_fidelity_line(app, s, right.y + right.h, right.x, sw);
	}
	draw_summary(app, s, right);
}

/* ---------------------------------------------------------- actions */

static void nudge(tui_app *app, run_state *s, const char *what, double v, int dir)
{
	double step = s->coarse ? COARSE_STEP : FINE_STEP;
	/* keep the value on the step's decimal grid (no 0.9990000000000001) */
	double nv = nearbyint((v + dir * step) * 1e9) / 1e9;
	tui_apply_setf(app, "reference.%s=%.10g", what, nv);
}

static void zoom(tui_app *app, run_state *s, double factor)
{
	double t0, t1, dur = app->cfg.run.duration_s;
	window(app, s, &t0, &t1);
	double c = 0.5 * (t0 + t1), h = 0.5 * (t1 - t0) * factor;
	if (h > 0.5 * dur)
		h = 0.5 * dur;
	if (c - h < 0) c = h;
	if (c + h > dur) c = dur - h;
	s->t0 = c - h, s->t1 = c + h;
}

static void pan(tui_app *app, run_state *s, int dir)
{
	double t0, t1, dur = app->cfg.run.duration_s;
	window(app, s, &t0, &t1);
	double d = 0.25 * (t1 - t0) * dir;
	if (t0 + d < 0) d = -t0;
	if (t1 + d > dur) d = dur - t1;
	s->t0 = t0 + d, s->t1 = t1 + d;
}

static void channel_names(run_state *s)
{
	const fs_system *sys = any_system(s);
	int n = sys ? fs_system_n_channels(sys) : 0, k = 0;
	for (int i = 0; i < n && k < 255; i++)
		s->names[k++] = fs_system_channel_name(sys, i);
	s->names[k] = NULL;
}

static void complete_channel(tui_app *app, void *st, char *buf, size_t n)
{
	tui_complete_words(app, buf, n, ((run_state *)st)->names);
}

static int run_action(tui_app *app, void *p, tui_action a)
{
	run_state *s = p;
	fs_reference *ref = &app->cfg.reference;
	switch ((int)a) {
	case ACT_RUN: s->stand.gen = s->flight.gen = 0; tui_msg(app, false, "run again"); break;
	case ACT_E_DOWN: nudge(app, s, "e", ref->e, -1); break;
	case ACT_E_UP: nudge(app, s, "e", ref->e, +1); break;
	case ACT_F_DOWN: nudge(app, s, "f", ref->f, -1); break;
	case ACT_F_UP: nudge(app, s, "f", ref->f, +1); break;
	case ACT_STEP: s->coarse = !s->coarse; break;
	case ACT_PIN:
		if (!s->stand.run) {
			tui_msg(app, true, "pin: no stand run to keep (m to the stand view)");
			break;
		}
		if (s->n_pins == MAX_PINS) {
			fs_run_free(&s->pins[0].run);
			memmove(s->pins, s->pins + 1, (MAX_PINS - 1) * sizeof s->pins[0]);
			s->n_pins--;
		}
		{
			pin *pn = &s->pins[s->n_pins++];
			char e[24], f[24];
			snprintf(pn->label, sizeof pn->label, "e=%s f=%s",
				 tui_num(e, sizeof e, ref->e, 6), tui_num(f, sizeof f, ref->f, 6));
			pn->run = s->stand.run;
			s->stand.run = NULL;
			s->stand.gen = 0; /* the current run again, as itself */
			tui_msg(app, false, "pinned %s (%d of %d kept; D drops them)", pn->label,
				s->n_pins, MAX_PINS);
		}
		break;
	case ACT_UNPIN:
		for (int k = 0; k < s->n_pins; k++)
			fs_run_free(&s->pins[k].run);
		tui_msg(app, false, "dropped %d pinned run%s", s->n_pins, s->n_pins == 1 ? "" : "s");
		s->n_pins = 0;
		break;
	case ACT_MODE: s->view = (s->view + 1) % 3; break;
	case ACT_TOGGLE:
		tui_apply_setf(app, "reference.compensation=%s",
			       fs_compensation_names[ref->compensation == FS_COMP_NONE
						     ? FS_COMP_DALEMBERT : FS_COMP_NONE]);
		break;
	case ACT_ZOOM_IN: zoom(app, s, 0.5); break;
	case ACT_ZOOM_OUT: zoom(app, s, 2.0); break;
	case ACT_ZOOM_RESET: s->t0 = s->t1 = 0; break;
	case ACT_LEFT: pan(app, s, -1); break;
	case ACT_RIGHT: pan(app, s, +1); break;
	case ACT_UP: if (s->sel > 0) s->sel--; break;
	case ACT_DOWN: if (s->sel + 1 < s->n_ch) s->sel++; break;
	case ACT_CH_DEL:
		if (s->n_ch > 0) {
			memmove(s->ch[s->sel], s->ch[s->sel + 1],
				(size_t)(s->n_ch - s->sel - 1) * sizeof s->ch[0]);
			s->n_ch--;
			if (s->sel >= s->n_ch && s->sel > 0) s->sel--;
		}
		break;
	case ACT_CH_ADD:
		if (s->n_ch >= MAX_STRIPS) {
			tui_msg(app, true, "at most %d strips: remove one with x", MAX_STRIPS);
			break;
		}
		channel_names(s);
		tui_edit_begin(app, TAG_CHANNEL, "", complete_channel, "add channel");
		break;
	case ACT_EDIT: {
		char buf[64];
		snprintf(buf, sizeof buf, "%.10g %.10g", ref->e, ref->f);
		tui_edit_begin(app, TAG_EF, buf, NULL, "e f");
		break;
	}
	default: return 0;
	}
	return TUI_REDRAW;
}

static int run_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	run_state *s = p;
	if (tag == TAG_CHANNEL) {
		const fs_system *sys = any_system(s);
		if (!sys || fs_system_channel_index(sys, text) < 0) {
			channel_names(s);
			tui_msg(app, true, "no channel '%s' (Tab completes)", text);
		} else {
			snprintf(s->ch[s->n_ch++], sizeof s->ch[0], "%s", text);
			tui_msg(app, false, "added strip %s", text);
		}
		return TUI_REDRAW;
	}
	char e[64] = "", f[64] = "";
	int n = sscanf(text, "%63s %63s", e, f);
	if (n >= 1 && tui_apply_setf(app, "reference.e=%s", e) && n == 2)
		tui_apply_setf(app, "reference.f=%s", f);
	return TUI_REDRAW;
}

static const tui_binding run_keys[] = {
	{'r', ACT_RUN, "run again"},
	{'e', ACT_E_DOWN, "e down one step"},
	{'E', ACT_E_UP, "e up one step"},
	{'f', ACT_F_DOWN, "f down one step"},
	{'F', ACT_F_UP, "f up one step"},
	{'s', ACT_STEP, "step: fine 0.001 / coarse 0.01"},
	{'P', ACT_PIN, "pin this run on the strips (up to 6)"},
	{'D', ACT_UNPIN, "drop the pinned runs"},
	{'m', ACT_MODE, "stand, flight, both overlaid"},
	{'c', ACT_TOGGLE, "compensation none / dalembert"},
	{'+', ACT_ZOOM_IN, "zoom in (time)"},
	{'=', ACT_ZOOM_IN, NULL},
	{'-', ACT_ZOOM_OUT, "zoom out"},
	{'z', ACT_ZOOM_RESET, "whole run"},
	{KEY_LEFT, ACT_LEFT, "pan in time"},
	{KEY_RIGHT, ACT_RIGHT, NULL},
	{KEY_UP, ACT_UP, "select a strip"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{'a', ACT_CH_ADD, "add a channel (Tab completes)"},
	{'x', ACT_CH_DEL, "remove the selected strip"},
	{'\n', ACT_EDIT, "type e and f (\"0.998 1\")"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_run = {
	.keys = run_keys,
	.plot = run_plot,
	.name = "Run",
	.create = run_create,
	.destroy = run_destroy,
	.update = run_update,
	.draw = run_draw,
	.action = run_action,
	.edit_done = run_edit_done,
};
