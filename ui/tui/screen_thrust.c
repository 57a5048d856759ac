/*
 * screen_thrust.c - the Thrust screen: the shape and its parameters
 * (Figure 7-4: step, pulse, trapezoid) or a CSV / RASP .eng file chosen at
 * a prompt with completion; the curve T(t) from fs_thrust_create with its
 * impulse, burn time and peak; and its TSTI spectrum (Chapter X).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/preset.h"
#include "model/thrust.h"
#include "tui/tui.h"
#include "analysis/tsti.h"

#define LEFT_W 44
#define N_CURVE 480
#define N_TSTI 160
#define TSTI_F_LO_HZ 1.0
#define TSTI_F_HI_HZ 2000.0
#define TWO_PI 6.283185307179586

enum { TAG_FILE = 1000 };

static const tui_field all_fields[] = {
	{"shape", "thrust.shape", ""},          /* 0 */
	{"start", "thrust.start", "s"},         /* 1 */
	{"peak", "thrust.peak", "force"},       /* 2 */
	{"duration (pulse)", "thrust.duration", "s"},
	{"rise", "thrust.rise", "s"},           /* 4 */
	{"fall", "thrust.fall", "s"},
	{"impulse (or burn)", "thrust.impulse", "force*s"},
	{"burn time (or imp.)", "thrust.burn_time", "s"},
	{"file (o: open)", "thrust.file", ""},  /* 8 */
	{"motor (.eng)", "thrust.motor", ""},
	{"interpolation", "thrust.interp", ""},
	{"thrust scale", "thrust.scale", ""},
	{"time scale", "thrust.time_scale", ""},
};

/* The fields of each shape (indices into all_fields, -1 ends). */
static const int shape_fields[4][8] = {
	{0, 1, 2, -1},                 /* step      */
	{0, 1, 2, 3, -1},              /* pulse     */
	{0, 1, 2, 4, 5, 6, 7, -1},     /* trapezoid */
	{0, 8, 9, 10, 11, 12, -1},     /* table     */
};

typedef struct {
	int field;
	unsigned long gen;
	fs_thrust *th;
	char err[FS_ERROR_MSG_MAX];
	double t[N_CURVE], T[N_CURVE];
	int n;
	double fn[N_TSTI], tsti[N_TSTI];
	int n_tsti;
	char tsti_err[FS_ERROR_MSG_MAX];
	char plot_y[48], plot_title[FS_PATH_MAX + 32];
} thrust_state;

static int n_visible(const tui_app *app, tui_field *out)
{
	const int *idx = shape_fields[app->cfg.thrust.shape];
	int n = 0;
	for (; idx[n] >= 0; n++)
		if (out)
			out[n] = all_fields[idx[n]];
	return n;
}

static void *thrust_create(tui_app *app)
{
	thrust_state *s = calloc(1, sizeof *s);
	if (s)
		s->gen = app->gen + 1;
	return s;
}

static void thrust_destroy(void *p)
{
	thrust_state *s = p;
	fs_thrust_free(&s->th);
	free(s);
}

/* --------------------------------------------------------- compute */

static int cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;
	return (x > y) - (x < y);
}

/* Samples the curve on [0, t_end] with both sides of every breakpoint. */
static void sample_curve(thrust_state *s, double t_end)
{
	const double *bp;
	size_t nb = fs_thrust_breakpoints(s->th, &bp);
	int n = 0, reserve = 2 * (int)(nb < 100 ? nb : 100);
	int nu = N_CURVE - reserve;
	for (int i = 0; i < nu; i++)
		s->t[n++] = t_end * i / (nu - 1);
	for (size_t i = 0; i < nb && n + 2 <= N_CURVE; i++)
		if (bp[i] >= 0 && bp[i] <= t_end) {
			s->t[n++] = bp[i] - 1e-9 * t_end;
			s->t[n++] = bp[i];
		}
	qsort(s->t, (size_t)n, sizeof s->t[0], cmp_double);
	for (int i = 0; i < n; i++)
		s->T[i] = s->t[i] < 0 ? 0 : fs_thrust_eval(s->th, s->t[i]);
	s->n = n;
}

static void compute_tsti(thrust_state *s)
{
	s->n_tsti = 0;
	double wn[N_TSTI];
	for (int i = 0; i < N_TSTI; i++) {
		s->fn[i] = TSTI_F_LO_HZ * pow(TSTI_F_HI_HZ / TSTI_F_LO_HZ, (double)i / (N_TSTI - 1));
		wn[i] = TWO_PI * s->fn[i];
	}
	fs_error err;
	if (fs_tsti_compute(s->th, 0.0, 0.0, wn, N_TSTI, s->tsti, NULL, &err))
		snprintf(s->tsti_err, sizeof s->tsti_err, "%s", err.msg);
	else
		s->n_tsti = N_TSTI;
}

static void thrust_update(tui_app *app, void *p)
{
	thrust_state *s = p;
	if (s->gen == app->gen)
		return;
	s->gen = app->gen;
	fs_thrust_free(&s->th);
	s->n = 0;
	fs_error err;
	if (fs_thrust_create(&app->cfg.thrust, &s->th, &err)) {
		snprintf(s->err, sizeof s->err, "%s", err.msg);
		return;
	}
	double end = fs_thrust_burn_end(s->th), start = fs_thrust_burn_start(s->th);
	double t_end = isfinite(end) ? end + 0.1 * (end - start) + 1e-3 : app->cfg.run.duration_s;
	sample_curve(s, t_end);
	compute_tsti(s);
}

/* ------------------------------------------------------------ draw */

static void draw_stats(tui_app *app, thrust_state *s, tui_rect r)
{
	tui_box(app, r, "Curve");
	tui_rect in = tui_inner(r);
	if (!s->th) {
		tui_print(in.y, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->err);
		return;
	}
	char a[24], b[24];
	double st = fs_thrust_burn_start(s->th), en = fs_thrust_burn_end(s->th);
	double burn = fs_thrust_burn_time(s->th);
	const fs_thrust_source *src = fs_thrust_source_of(s->th);
	tui_print(in.y, in.x, in.w, 0, "%-14s%-12s %s", "impulse",
		  tui_num(a, sizeof a, fs_thrust_total_impulse(s->th), 6), tui_unit(&app->cfg, "force*s"));
	tui_print(in.y + 1, in.x, in.w, 0, "%-14s%-12s %s", "peak",
		  tui_num(a, sizeof a, fs_thrust_peak(s->th), 6), tui_unit(&app->cfg, "force"));
	tui_print(in.y + 2, in.x, in.w, 0, "%-14s%s .. %s s", "thrust from",
		  tui_num(a, sizeof a, st, 6), tui_num(b, sizeof b, en, 6));
	tui_print(in.y + 3, in.x, in.w, 0, "%-14s%-12s s >%g%% peak", "burn time",
		  isfinite(burn) ? tui_num(a, sizeof a, burn, 6) : "inf (step)",
		  100 * FS_BURN_FRACTION);
	if (src && src->file_force[0] && src->factor != 1)
		tui_print(in.y + 4, in.x, in.w, 0, "%-14s%s, x %s on load", "file units",
			  src->file_force, tui_num(a, sizeof a, src->factor, 6));
	else if (src && !src->file_force[0])
		tui_print(in.y + 4, in.x, in.w, 0, "%-14snot stated: %s", "file units",
			  tui_unit(&app->cfg, "force"));
	else {
		const double *bp;
		tui_print(in.y + 4, in.x, in.w, 0, "%-14s%zu", "breakpoints",
			  fs_thrust_breakpoints(s->th, &bp));
	}
	if (src && src->n_motors > 1 && in.h > 5) /* which of the file's motors */
		tui_print(in.y + 5, in.x, in.w - 1, 0, "%-14s%s, %d of %d (thrust.motor)",
			  "motor", src->eng.name, src->motor_index + 1, src->n_motors);
}

static void draw_curve(tui_app *app, thrust_state *s, tui_rect r)
{
	char u[48];
	snprintf(u, sizeof u, "T(t) [%s]", tui_unit(&app->cfg, "force"));
	tui_print(r.y, r.x, r.w, A_BOLD, "%s", u);
	if (!s->n)
		return;
	tui_series se = {s->t, s->T, (size_t)s->n, 1, TUI_C_S1, '*'};
	tui_axes ax = {s->t[0] < 0 ? 0 : s->t[0], s->t[s->n - 1], 0, 0, false, true, NULL, "t [s]"};
	double pk = fs_thrust_peak(s->th);
	ax.ymin = 0, ax.ymax = pk > 0 ? 1.05 * pk : 1;
	tui_chart_lines(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, &se, 1, &ax);
}

/* The curve, and the TSTI chart when there is one. */
static bool thrust_plot(tui_app *app, void *p, plot_figure *fig)
{
	thrust_state *s = p;
	if (!s->n)
		return false;
	snprintf(s->plot_title, sizeof s->plot_title, "%s: thrust curve",
		 app->cfg.name[0] ? app->cfg.name : app->path);
	snprintf(s->plot_y, sizeof s->plot_y, "T(t) [%s]", tui_unit(&app->cfg, "force"));
	*fig = (plot_figure){ .title = s->plot_title, .n = 1 };
	fig->p[0] = (plot_panel){ .xlabel = "t [s]", .ylabel = s->plot_y };
	plot_add(&fig->p[0], "T(t)", s->t, s->T, (size_t)s->n, 1, PLOT_LINE);
	if (s->n_tsti) {
		fig->p[fig->n++] = (plot_panel){ .xlabel = "f_n [Hz]", .ylabel = "TSTI (zeta 0)",
						 .xlog = true };
		plot_add(&fig->p[1], "TSTI", s->fn, s->tsti, (size_t)s->n_tsti, 1, PLOT_LINE);
	}
	return true;
}

static void draw_tsti(tui_app *app, thrust_state *s, tui_rect r)
{
	const char *title = "TSTI vs stand natural frequency f_n [Hz] (zeta 0)";
	tui_print(r.y, r.x, r.w, A_BOLD, "%s", tui_text_cols(title) <= r.w ? title
		  : "TSTI vs f_n [Hz] (zeta 0)");
	if (!s->n_tsti) {
		tui_print(r.y + 1, r.x, r.w, tui_color(app, TUI_C_ERROR), "%s", s->tsti_err);
		return;
	}
	tui_series se = {s->fn, s->tsti, (size_t)s->n_tsti, 1, TUI_C_S2, '*'};
	tui_axes ax = {s->fn[0], s->fn[s->n_tsti - 1], 0, 0, true, true, NULL, "f_n [Hz]"};
	tui_chart_lines(app, (tui_rect){r.y + 1, r.x, r.h - 1, r.w}, &se, 1, &ax);
}

static void thrust_draw(tui_app *app, void *p, tui_rect r)
{
	thrust_state *s = p;
	tui_field vis[8];
	int n = n_visible(app, vis);
	if (s->field >= n)
		s->field = n - 1;
	tui_rect form = {r.y, r.x, n + 2, LEFT_W};
	tui_box(app, form, "Thrust");
	tui_form_draw(app, tui_inner(form), vis, n, NULL, s->field, true);
	/* a row more for the motor used when the file holds several */
	const fs_thrust_source *src = s->th ? fs_thrust_source_of(s->th) : NULL;
	int sh = src && src->n_motors > 1 ? 8 : 7;
	if (r.y + n + 2 + sh > r.y + r.h)
		sh = 7;
	draw_stats(app, s, (tui_rect){r.y + n + 2, r.x, sh, LEFT_W});
	tui_rect right = {r.y, r.x + LEFT_W + 1, r.h, r.w - LEFT_W - 1};
	int h = right.h / 2;
	draw_curve(app, s, (tui_rect){right.y, right.x, h, right.w});
	draw_tsti(app, s, (tui_rect){right.y + h, right.x, right.h - h, right.w});
}

/* ---------------------------------------------------------- actions */

static void complete_choice(tui_app *app, void *p, char *buf, size_t n)
{
	thrust_state *s = p;
	tui_field vis[8];
	n_visible(app, vis);
	tui_complete_words(app, buf, n, tui_field_choices(vis[s->field].path));
}

static void begin_field_edit(tui_app *app, thrust_state *s)
{
	tui_field vis[8];
	n_visible(app, vis);
	const tui_field *f = &vis[s->field];
	char buf[TUI_EDIT_MAX];
	tui_field_edit_text(&app->cfg, f->path, buf, sizeof buf);
	tui_complete_fn c = !strcmp(f->path, "thrust.file") ? tui_complete_path
			    : tui_field_choices(f->path) ? complete_choice : NULL;
	char hint[96];
	tui_choices_hint(&app->cfg, f->path, false, hint, sizeof hint);
	tui_edit_begin(app, s->field, buf, c, "%s%s%s%s%s", f->label, *f->unit ? " [" : "",
		       tui_unit(&app->cfg, f->unit), *f->unit ? "]" : "", hint);
}

static int thrust_action(tui_app *app, void *p, tui_action a)
{
	thrust_state *s = p;
	int n = n_visible(app, NULL);
	switch (a) {
	case ACT_UP: s->field = (s->field + n - 1) % n; break;
	case ACT_DOWN: s->field = (s->field + 1) % n; break;
	case ACT_EDIT: begin_field_edit(app, s); break;
	case ACT_OPEN:
		tui_edit_begin(app, TAG_FILE, app->cfg.thrust.file, tui_complete_path,
			       "thrust file, .csv or .eng (Tab completes)");
		break;
	default: return 0;
	}
	return TUI_REDRAW;
}

/* A table file: thrust.file and thrust.shape=table on one copy. */
static void open_file(tui_app *app, const char *path)
{
	fs_config *c = malloc(sizeof *c);
	fs_error err;
	char as[TUI_EDIT_MAX + 16], what[TUI_EDIT_MAX + 16];
	if (!c)
		return;
	*c = app->cfg;
	snprintf(as, sizeof as, "thrust.file=%s", path);
	if (fs_preset_set(c, as, &err) || fs_preset_set(c, "thrust.shape=table", &err))
		tui_msg(app, true, "%s", err.msg);
	else {
		snprintf(what, sizeof what, "thrust from %s", path);
		tui_apply_config(app, c, what);
	}
	free(c);
}

static int thrust_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	(void)p;
	if (tag == TAG_FILE) {
		open_file(app, text);
		return TUI_REDRAW;
	}
	tui_field vis[8];
	n_visible(app, vis);
	const char *path = vis[tag].path;
	if (!strcmp(path, "thrust.shape") && !strcmp(text, "table") &&
	    app->cfg.thrust.shape != FS_THRUST_TABLE) {
		/* a table needs its file: the shape field leads to the picker */
		tui_edit_begin(app, TAG_FILE, app->cfg.thrust.file, tui_complete_path,
			       "table shape: thrust file, .csv or .eng (Tab completes)");
		return TUI_REDRAW;
	}
	bool imp = !strcmp(path, "thrust.impulse"), burn = !strcmp(path, "thrust.burn_time");
	if (!imp && !burn) {
		tui_apply_setf(app, "%s=%s", path, text);
		return TUI_REDRAW;
	}
	/* a trapezoid takes one of impulse and burn time: the one typed
	   replaces the other */
	fs_config *c = malloc(sizeof *c);
	fs_error err;
	char as[TUI_EDIT_MAX + 32];
	if (!c)
		return TUI_REDRAW;
	*c = app->cfg;
	if (imp) c->thrust.burn_time_s = 0; else c->thrust.impulse = 0;
	snprintf(as, sizeof as, "%s=%s", path, text);
	if (fs_preset_set(c, as, &err))
		tui_msg(app, true, "%s", err.msg);
	else
		tui_apply_config(app, c, as);
	free(c);
	return TUI_REDRAW;
}

static const tui_binding thrust_keys[] = {
	{KEY_UP, ACT_UP, "select a field"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{'\n', ACT_EDIT, "edit the field"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{'o', ACT_OPEN, "open a CSV/RASP file (Tab completes)"},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_thrust = {
	.keys = thrust_keys,
	.plot = thrust_plot,
	.name = "Thrust",
	.create = thrust_create,
	.destroy = thrust_destroy,
	.update = thrust_update,
	.draw = thrust_draw,
	.action = thrust_action,
	.edit_done = thrust_edit_done,
};
