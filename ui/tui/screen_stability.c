/*
 * screen_stability.c - the Stability screen: the Routh array of the
 * stand's characteristic polynomial (fs_modes_charpoly, fs_routh_*; Kroeger
 * Appendix B) with the first column's signs and the right-half-plane count;
 * the stand's modes with and without the stabilizer and the shift it causes
 * (fs_modes_compute, fs_modes_shift; Chapter VI); and the Nichols chart of
 * the stand's own loop broken at the actuator command (fs_standloop_*,
 * fs_margins_*; Chapter VIII), continuous or sampled with a hold (zoh,
 * foh or impulse, loop.h's MATLAB conventions; ZOH by default, as the
 * CLI) and a delay, with the critical point, the crossings, the margins
 * and the core's notes on how far they can be trusted.  When the loop is
 * sampled, the Routh panel follows it (the bilinear map of its
 * characteristic polynomial in z); with a lag on a continuous loop it says
 * it is the stand's without the lag.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "analysis/margins.h"
#include "analysis/modes.h"
#include "analysis/routh.h"
#include "analysis/sampledloop.h"
#include "analysis/standloop.h"
#include "tui/tui.h"

#define RIGID_REL 1e-6   /* as `flightstand modes` and `routh --preset` */
#define MAX_DEGREE 256
#define N_NICHOLS 600
/* the locus refined where it turns fast (a lightly damped mode drawn
   smooth): no step over these, in at most NICHOLS_MAX points */
#define NICHOLS_DB 1.0
#define NICHOLS_DEG 2.0
#define NICHOLS_MAX 20000
#define NICHOLS_UP 60.0    /* dB: the gain axis's top at most   */
#define NICHOLS_DOWN 120.0 /* dB: its bottom at least           */
#define LEFT_W 36

enum { F_TIME, F_TS, F_HOLD, F_DELAY, N_FIELDS };
#define NOTE_ROWS 3      /* the margins' reliability notes under the chart */
#define LIVE_H 6         /* the live loop's box under the Routh array */

typedef struct {
	unsigned long gen;
	bool dirty;
	double t_s, ts_s, delay_s;
	fs_hold hold;        /* ZOH by default, as `margins --ts` */
	int routh_kind;      /* ROUTH_STAND, ROUTH_SAMPLED, ROUTH_NO_DELAY */
	int field;
	fs_routh *routh;
	char routh_err[FS_ERROR_MSG_MAX];
	fs_mode_list with, without;
	double *shift_hz;
	char modes_err[FS_ERROR_MSG_MAX];
	fs_margins mg;
	bool have_mg;
	char mg_err[FS_ERROR_MSG_MAX];
	double *w, *gdb, *ph; /* one allocation, at w */
	int n_nichols;
	fs_config *tmp;
	/* the live computer's exact sampled loop (margins --live) */
	fs_sampledloop live;
	double live_tc;      /* its critical period, s (NAN: none in range) */
	char live_err[FS_ERROR_MSG_MAX];
	char plot_title[FS_PATH_MAX + 48];
	double crit[2];       /* the figure's critical point (phase, gain) */
	char crit_label[64];
} stab_state;

static void *stab_create(tui_app *app)
{
	(void)app;
	stab_state *s = calloc(1, sizeof *s);
	if (s && !(s->tmp = malloc(sizeof *s->tmp))) {
		free(s);
		return NULL;
	}
	if (s) {
		s->dirty = true;
		s->hold = FS_HOLD_ZOH;
	}
	return s;
}

static void clear_results(stab_state *s)
{
	fs_routh_free(&s->routh);
	fs_modes_clear(&s->with);
	fs_modes_clear(&s->without);
	free(s->shift_hz);
	s->shift_hz = NULL;
	if (s->have_mg)
		fs_margins_clear(&s->mg);
	s->have_mg = false;
	free(s->w);
	s->w = s->gdb = s->ph = NULL;
	s->n_nichols = 0;
	s->routh_err[0] = s->modes_err[0] = s->mg_err[0] = '\0';
}

static void stab_destroy(void *p)
{
	stab_state *s = p;
	clear_results(s);
	free(s->tmp);
	free(s);
}

/* ---------------------------------------------------------- compute */

enum { ROUTH_STAND, ROUTH_SAMPLED, ROUTH_NO_DELAY };

/* The Routh array of the loop shown: the stand's characteristic
 * polynomial (Appendix B), or, sampled, the closed loop's in z mapped by
 * the bilinear w = (z - 1)/(z + 1), whose RHP roots are the poles outside
 * the unit circle.  A continuous loop with a lag has no finite
 * polynomial: the panel then says it is the stand's without the lag. */
static void compute_routh(tui_app *app, stab_state *s, const fs_loop *l)
{
	double coef[MAX_DEGREE + 1];
	int deg = 0;
	fs_error err;
	fs_status st;
	if (s->ts_s > 0 && l) {
		s->routh_kind = ROUTH_SAMPLED;
		st = fs_loop_bilinear_charpoly(l, coef, MAX_DEGREE, &deg, &err);
	} else {
		s->routh_kind = s->delay_s > 0 ? ROUTH_NO_DELAY : ROUTH_STAND;
		st = fs_modes_charpoly(&app->cfg, FS_MODE_STAND, s->t_s, RIGID_REL,
				       MAX_DEGREE, coef, &deg, &err);
	}
	if (st || fs_routh_create(coef, deg, &s->routh, &err))
		snprintf(s->routh_err, sizeof s->routh_err, "%s",
			 s->ts_s > 0 && !l ? s->mg_err : err.msg);
}

static void compute_modes(tui_app *app, stab_state *s)
{
	fs_error err;
	*s->tmp = app->cfg;
	s->tmp->stabilizer.enabled = false;
	if (fs_modes_compute(&app->cfg, FS_MODE_STAND, s->t_s, RIGID_REL, &s->with, &err) ||
	    fs_modes_compute(s->tmp, FS_MODE_STAND, s->t_s, RIGID_REL, &s->without, &err)) {
		snprintf(s->modes_err, sizeof s->modes_err, "%s", err.msg);
		return;
	}
	s->shift_hz = malloc(2 * (s->with.n + 1) * sizeof *s->shift_hz);
	if (!s->shift_hz)
		return;
	fs_modes_shift(&s->with, &s->without, s->shift_hz, s->shift_hz + s->with.n);
	/* shown as `flightstand modes` does: with minus without */
	for (size_t i = 0; i < s->with.n; i++)
		s->shift_hz[i] = -s->shift_hz[i];
}

/* The Nichols range: a decade around the gain crossovers (where the
 * margins are), else the range the margins scanned. */
static void nichols_range(const fs_margins *m, double *lo, double *hi)
{
	*lo = m->w_lo_rad_s, *hi = m->w_hi_rad_s;
	if (m->n_pm > 0) {
		*lo = fmax(*lo, 0.3 * m->pm[0].w_rad_s);
		*hi = fmin(*hi, 3.0 * m->pm[m->n_pm - 1].w_rad_s);
	}
}

/* The loop and its margins; the caller frees the loop. */
static fs_loop *compute_loop(tui_app *app, stab_state *s)
{
	fs_loop *l = NULL;
	fs_error err;
	fs_status st = s->ts_s > 0
		? fs_standloop_create_sampled(&app->cfg, s->t_s, s->ts_s, s->hold, s->delay_s, &l, &err)
		: fs_standloop_create(&app->cfg, s->t_s, &l, &err);
	if (!st && s->ts_s <= 0 && s->delay_s > 0)
		st = fs_loop_set_delay(l, s->delay_s, &err);
	if (!st)
		st = fs_margins_compute(l, NULL, &s->mg, &err);
	if (!st) {
		s->have_mg = true;
		double lo, hi;
		nichols_range(&s->mg, &lo, &hi);
		size_t n = 0;
		st = fs_margins_nichols_adaptive(l, NULL, lo, hi, N_NICHOLS, NICHOLS_DB,
						 NICHOLS_DEG, NICHOLS_MAX, &s->w, &s->gdb,
						 &s->ph, &n, &err);
		if (!st)
			s->n_nichols = (int)n;
	}
	if (st)
		snprintf(s->mg_err, sizeof s->mg_err, "%s", err.msg);
	return l;
}

/* The live loop at live.rate with live.delay_samples, and its critical
 * period: the first unstable one of a geometric scan from that period to
 * 0.1 s (24 steps; the loop need not lose stability only once), then
 * bisection to 1 %. */
static void compute_live(tui_app *app, stab_state *s)
{
	const fs_config *c = &app->cfg;
	double h = 1 / c->live.rate_hz;
	fs_error err;
	s->live_err[0] = '\0';
	s->live_tc = NAN;
	if (fs_sampledloop_eval(c, h, c->live.delay_samples, &s->live, &err)) {
		snprintf(s->live_err, sizeof s->live_err, "%s", err.msg);
		return;
	}
	double lo = h, tc;
	for (int i = 1; s->live.stable && i <= 24; i++) {
		double hi = h * pow(0.1 / h, i / 24.0);
		fs_sampledloop r;
		if (fs_sampledloop_eval(c, hi, c->live.delay_samples, &r, &err))
			return;
		if (!r.stable) {
			if (fs_sampledloop_critical(c, c->live.delay_samples, lo, hi, 1e-2,
						    &tc, &err) == FS_OK)
				s->live_tc = tc;
			return;
		}
		lo = hi;
	}
}

static void stab_update(tui_app *app, void *p)
{
	stab_state *s = p;
	/* the settings live in the preset (stability:), so a save keeps them */
	const fs_stability_spec *sp = &app->cfg.stability;
	s->t_s = sp->at_s, s->ts_s = sp->ts_s, s->hold = (fs_hold)sp->hold, s->delay_s = sp->delay_s;
	if (!s->dirty && s->gen == app->gen)
		return;
	clear_results(s);
	fs_loop *l = compute_loop(app, s);
	compute_routh(app, s, l);
	fs_loop_free(&l);
	compute_modes(app, s);
	compute_live(app, s);
	s->gen = app->gen;
	s->dirty = false;
}

/* ------------------------------------------------------------ draw */

static void draw_fields(stab_state *s, tui_rect r)
{
	char v[4][32], b[24];
	snprintf(v[0], sizeof v[0], "t %s s", tui_num(b, sizeof b, s->t_s, 6));
	if (s->ts_s > 0)
		snprintf(v[1], sizeof v[1], "T %s s", tui_num(b, sizeof b, s->ts_s, 6));
	else
		snprintf(v[1], sizeof v[1], "T 0 (continuous)");
	snprintf(v[2], sizeof v[2], "hold %s", fs_hold_name(s->hold));
	snprintf(v[3], sizeof v[3], "delay %s s", tui_num(b, sizeof b, s->delay_s, 6));
	int x = r.x;
	tui_print(r.y, x, 10, A_BOLD, "loop at");
	x += 8;
	for (int i = 0; i < N_FIELDS; i++) {
		tui_print(r.y, x, r.x + r.w - x, i == s->field ? A_REVERSE : 0, "%s", v[i]);
		x += (int)strlen(v[i]) + 3;
	}
}

static void draw_routh(tui_app *app, stab_state *s, tui_rect r)
{
	static const char *const titles[] = {"Routh array (stand)",
		"Routh: sampled, w=(z-1)/(z+1)", "Routh: stand without lag"};
	tui_box(app, r, titles[s->routh_kind]);
	tui_rect in = tui_inner(r);
	if (!s->routh) {
		tui_print(in.y, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->routh_err);
		return;
	}
	int deg = fs_routh_degree(s->routh), rows = fs_routh_rows(s->routh);
	const double *fc = fs_routh_first_column(s->routh);
	char b[24];
	tui_print(in.y, in.x, in.w, A_BOLD, "row    first column  sign");
	/* the rows, then (when they do not all fit) the more mark, then the
	 * two verdict lines at the bottom */
	int first, vis = tui_list_window(rows, in.h - 3, 0, &first), y = in.y + 1;
	for (int i = 0; i < vis; i++, y++) {
		bool neg = fc[i] < 0;
		bool change = i > 0 && (fc[i] < 0) != (fc[i - 1] < 0);
		tui_print(y, in.x, in.w, 0, "%s^%-4d %12s", s->routh_kind == ROUTH_SAMPLED ? "w" : "s",
			  deg - i, tui_num(b, sizeof b, fc[i], 6));
		tui_print(y, in.x + 21, 3, A_BOLD | tui_color(app, neg ? TUI_C_ERROR : TUI_C_OK),
			  "%s", neg ? "-" : "+");
		if (change)
			tui_print(y, in.x + 24, in.w - 24, A_BOLD | tui_color(app, TUI_C_ERROR), "<- change");
	}
	tui_list_more(y, in.x, in.w - 1, 0, first, vis, rows);
	int rhp = fs_routh_rhp(s->routh);
	tui_print(in.y + in.h - 2, in.x, in.w, A_BOLD | tui_color(app, rhp ? TUI_C_ERROR : TUI_C_OK),
		  "%s: %d  (sign changes %d)",
		  s->routh_kind == ROUTH_SAMPLED ? "poles |z|>1" : "RHP roots", rhp,
		  fs_routh_sign_changes(s->routh));
	tui_print(in.y + in.h - 1, in.x, in.w, 0, "imag axis %d  %s", fs_routh_imag_axis(s->routh),
		  fs_routh_consistent(s->routh) ? "roots agree" : fs_routh_warning(s->routh));
}

static void draw_modes(tui_app *app, stab_state *s, tui_rect r)
{
	tui_box(app, r, "Modes (stand, with stabilizer)");
	tui_rect in = tui_inner(r);
	if (s->modes_err[0]) {
		tui_print(in.y, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->modes_err);
		return;
	}
	/* 31 columns before the shift: "stab. shift" when it leaves a blank */
	tui_print(in.y, in.x, in.w - 1, A_BOLD, "%9s %8s %-11s %s", "f [Hz]", "zeta", "kind",
		  in.w - 1 >= 31 + 11 ? "stab. shift" : "shift");
	int first, shown = tui_list_window((int)s->with.n, in.h - 1, 0, &first);
	for (size_t i = 0; (int)i < shown; i++) {
		const fs_mode_info *m = &s->with.mode[i];
		char f[24], z[24], sh[32] = "";
		if (s->shift_hz && !isnan(s->shift_hz[i]))
			snprintf(sh, sizeof sh, "%+.4f Hz", s->shift_hz[i]);
		else if (m->kind == FS_MODE_KIND_OSCILLATORY)
			snprintf(sh, sizeof sh, "(its own)");
		tui_print(in.y + 1 + (int)i, in.x, in.w - 1, 0, "%9s %8s %-11s %s",
			  tui_num_fit(f, sizeof f, m->freq_hz, 6, NULL, 9),
			  tui_num_fit(z, sizeof z, m->zeta, 4, NULL, 8),
			  fs_mode_kind_name(m->kind), sh);
	}
	tui_list_more(in.y + 1 + shown, in.x, in.w - 1, 0, first, shown, (int)s->with.n);
}

/* Interpolates the Nichols locus at w (log w) into (phase, gain). */
static bool locus_at(const stab_state *s, double w, double *ph, double *g)
{
	for (int i = 1; i < s->n_nichols; i++)
		if (s->w[i - 1] <= w && w <= s->w[i]) {
			double u = log(w / s->w[i - 1]) / log(s->w[i] / s->w[i - 1]);
			*ph = s->ph[i - 1] + u * (s->ph[i] - s->ph[i - 1]);
			*g = s->gdb[i - 1] + u * (s->gdb[i] - s->gdb[i - 1]);
			return true;
		}
	return false;
}

static void mark(const tui_chart_map *m, double x, double y, char c, attr_t a)
{
	int cy, cx;
	if (tui_chart_cell(m, x, y, &cy, &cx))
		mvaddch(cy, cx, (chtype)c | a);
}

static void draw_marks(tui_app *app, stab_state *s, const tui_chart_map *m)
{
	attr_t a = A_BOLD | tui_color(app, TUI_C_MARK);
	for (size_t i = 0; i < s->mg.n_pm; i++) {
		double ph, g;
		if (locus_at(s, s->mg.pm[i].w_rad_s, &ph, &g))
			mark(m, ph, g, 'o', a);
	}
	for (size_t i = 0; i < s->mg.n_gm; i++) {
		double ph, g;
		if (locus_at(s, s->mg.gm[i].w_rad_s, &ph, &g))
			mark(m, ph, g, '#', a);
	}
	/* the critical point -1: 0 dB at -180 deg + k 360, drawn last */
	for (int k = -20; k <= 20; k++)
		mark(m, -180.0 + 360.0 * k, 0.0, 'X', a);
}

/* The margins under the chart (the smallest by magnitude with its sign,
 * as MATLAB's allmargin), the verdict, the delay margin only for a stable
 * loop, and the core's reliability notes; returns the rows used. */
static int draw_margins(tui_app *app, stab_state *s, int y, int x, int w, bool narrow)
{
	const fs_margins *m = &s->mg;
	char a[24], b[24], c[24], d[24], gm[64], pm[64], dm[48];
	attr_t st = A_BOLD | tui_color(app, m->closed_loop_stable ? TUI_C_OK : TUI_C_ERROR);
	if (m->n_gm)
		snprintf(gm, sizeof gm, "GM %s dB at %s rad/s", tui_num(a, sizeof a, m->gm_db, 4),
			 tui_num(b, sizeof b, m->gm_w_rad_s, 4));
	else
		snprintf(gm, sizeof gm, "GM none (no phase crossover)");
	if (m->n_pm)
		snprintf(pm, sizeof pm, "PM %s deg at %s rad/s", tui_num(c, sizeof c, m->pm_deg, 4),
			 tui_num(d, sizeof d, m->pm_w_rad_s, 4));
	else
		snprintf(pm, sizeof pm, "PM none (no gain crossover)");
	/* the verdict, short on a narrow chart, and the delay margin in the
	 * columns left (fewer digits when it needs them) */
	char verdict[64];
	if (narrow && m->closed_loop_stable)
		snprintf(verdict, sizeof verdict, "closed loop stable");
	else if (narrow)
		snprintf(verdict, sizeof verdict, "UNSTABLE (%d poles)", m->closed_loop_unstable_poles);
	else
		snprintf(verdict, sizeof verdict, "closed loop %s (%d unstable)",
			 m->closed_loop_stable ? "stable" : "UNSTABLE", m->closed_loop_unstable_poles);
	int room = w - 1 - (int)strlen(verdict) - 2 - 3;
	if (isnan(m->delay_margin_s))
		snprintf(dm, sizeof dm, "no delay margin");
	else
		snprintf(dm, sizeof dm, "DM %s", tui_num_fit(b, sizeof b, m->delay_margin_s, 4, "s",
							     room > 1 ? room : 1));
	int r = 0;
	if (narrow) {
		tui_print(y + r++, x, w - 1, 0, "%s", gm);
		tui_print(y + r++, x, w - 1, 0, "%s", pm);
	} else {
		tui_print(y + r++, x, w - 1, 0, "%s   %s", gm, pm);
	}
	tui_print(y + r++, x, w - 1, st, "%s  %s", verdict, dm);
	tui_print_wrap(y + r, x, w - 1, NOTE_ROWS, tui_color(app, TUI_C_MARK), m->note);
	return r + NOTE_ROWS;
}

/* The phase axis: the locus's range widened to the critical point
 * (-180 deg + k 360) nearest to its middle. */
static void phase_range(const stab_state *s, double *lo, double *hi)
{
	*lo = INFINITY, *hi = -INFINITY;
	for (int i = 0; i < s->n_nichols; i++) {
		if (s->ph[i] < *lo) *lo = s->ph[i];
		if (s->ph[i] > *hi) *hi = s->ph[i];
	}
	double mid = 0.5 * (*lo + *hi);
	double crit = -180.0 + 360.0 * floor((mid + 180.0) / 360.0 + 0.5);
	*lo = fmin(*lo, crit - 10.0);
	*hi = fmax(*hi, crit + 10.0);
}

/* The Nichols chart of the stand loop on show. */
static bool stab_plot(tui_app *app, void *p, plot_figure *fig)
{
	stab_state *s = p;
	if (!s->have_mg || !s->n_nichols)
		return false;
	snprintf(s->plot_title, sizeof s->plot_title, "%s: stand loop at the actuator command",
		 app->cfg.name[0] ? app->cfg.name : app->path);
	*fig = (plot_figure){ .title = s->plot_title, .n = 1 };
	fig->p[0] = (plot_panel){ .xlabel = "open-loop phase [deg]",
				  .ylabel = "open-loop gain [dB]" };
	plot_add(&fig->p[0], "L(jw)", s->ph, s->gdb, (size_t)s->n_nichols, 1, PLOT_LINE);
	double gmin = INFINITY, gmax = -INFINITY;
	for (int i = 0; i < s->n_nichols; i++)
		if (isfinite(s->gdb[i]))
			gmin = fmin(gmin, s->gdb[i]), gmax = fmax(gmax, s->gdb[i]);
	gmin = fmax(fmin(gmin, -6), -NICHOLS_DOWN);
	gmax = fmin(fmax(gmax, 6), NICHOLS_UP);
	fig->p[0].ymin = gmin - 0.05 * (gmax - gmin);
	fig->p[0].ymax = gmax + 0.05 * (gmax - gmin);
	double lo, hi;
	phase_range(s, &lo, &hi);
	s->crit[0] = -180.0 + 360.0 * floor((0.5 * (lo + hi) + 180.0) / 360.0 + 0.5);
	s->crit[1] = 0;
	snprintf(s->crit_label, sizeof s->crit_label, "critical point (%g deg, 0 dB)", s->crit[0]);
	plot_add(&fig->p[0], s->crit_label, &s->crit[0], &s->crit[1], 1, 1, PLOT_POINTS);
	return true;
}

static void draw_nichols(tui_app *app, stab_state *s, tui_rect r)
{
	tui_box(app, r, "Nichols: stand loop at the actuator command");
	tui_rect in = tui_inner(r);
	if (!s->have_mg || !s->n_nichols) {
		tui_print(in.y, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->mg_err);
		return;
	}
	double pmin, pmax;
	phase_range(s, &pmin, &pmax);
	tui_series se = {s->ph, s->gdb, (size_t)s->n_nichols, 1, TUI_C_S1, '*'};
	/* a mode of near-zero damping peaks hundreds of dB high: the gain axis
	   stops NICHOLS_UP over 0 dB so the rest stays readable */
	double gmin = INFINITY, gmax = -INFINITY;
	for (int i = 0; i < s->n_nichols; i++)
		if (isfinite(s->gdb[i]))
			gmin = fmin(gmin, s->gdb[i]), gmax = fmax(gmax, s->gdb[i]);
	gmin = fmax(fmin(gmin, -6), -NICHOLS_DOWN);
	gmax = fmin(fmax(gmax, 6), NICHOLS_UP);
	tui_axes ax = {pmin, pmax, gmin, gmax, false, true, NULL, "phase [deg]"};
	bool narrow = in.w < 60;
	int mr = (narrow ? 3 : 2) + NOTE_ROWS;
	/* the chart keeps a blank column before the box's edge, as text does */
	tui_chart_map m = tui_chart_lines(app, (tui_rect){in.y + 1, in.x, in.h - 1 - mr, in.w - 1},
					  &se, 1, &ax);
	char w0[24], w1[24], head[96];
	tui_num(w0, sizeof w0, s->w[0], 3), tui_num(w1, sizeof w1, s->w[s->n_nichols - 1], 3);
	snprintf(head, sizeof head, "dB; X -1  o |L|=1  # GM;  %s..%s rad/s", w0, w1);
	if ((int)strlen(head) > in.w - 1) /* the legend's short form */
		snprintf(head, sizeof head, "X -1 o |L|=1 # GM; %s..%s rad/s", w0, w1);
	tui_print(in.y, in.x, in.w - 1, 0, "%s", head);
	draw_marks(app, s, &m);
	draw_margins(app, s, in.y + in.h - mr, in.x, in.w, narrow);
}

/* The live computer and its sampled loop: which computer, K_om and the
 * servo as identified (with their age) or as the preset has them, the
 * spectral radius, the dominant pole and the critical rate. */
static void draw_live(tui_app *app, stab_state *s, tui_rect r)
{
	const fs_config *c = &app->cfg;
	tui_box(app, r, "Live loop (margins --live)");
	tui_rect in = tui_inner(r);
	int y = in.y, end = in.y + in.h;
	char b[24], b2[24];
	if (y < end)
		tui_print(y++, in.x, in.w, 0, "%s computer, %s Hz, delay %ld",
			  fs_live_computer_names[c->live.computer],
			  tui_num(b, sizeof b, c->live.rate_hz, 6), c->live.delay_samples);
	if (y < end) {
		double age = c->live.identified > 0 ? difftime(time(NULL), (time_t)c->live.identified) : -1;
		if (c->live.kom > 0 && age >= 0)
			tui_print(y++, in.x, in.w, 0, "K_om %s identified %s ago",
				  tui_num(b, sizeof b, c->live.kom, 6),
				  age < 5400 ? (snprintf(b2, sizeof b2, "%.0f min", age / 60), b2)
				  : age < 172800 ? (snprintf(b2, sizeof b2, "%.0f h", age / 3600), b2)
				  : (snprintf(b2, sizeof b2, "%.0f d", age / 86400), b2));
		else
			tui_print(y++, in.x, in.w, 0, "K_om %s %s, not identified",
				  tui_num(b, sizeof b, c->live.kom > 0 ? c->live.kom : c->model.kom, 6),
				  c->live.kom > 0 ? "live.kom" : "strut");
	}
	if (s->live_err[0]) {
		if (y < end)
			tui_print(y++, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->live_err);
		return;
	}
	if (y < end)
		tui_print(y++, in.x, in.w, A_BOLD | tui_color(app, s->live.stable ? TUI_C_OK
			  : TUI_C_ERROR), "rho %.6f, pole %s%+.4gj", s->live.rho,
			  tui_num(b, sizeof b, s->live.pole_re, 4), s->live.pole_im);
	if (y < end) {
		if (isfinite(s->live_tc))
			tui_print(y++, in.x, in.w, 0, "critical rate %s Hz (%s)",
				  tui_num(b, sizeof b, 1 / s->live_tc, 4),
				  s->live.stable ? "stable" : "UNSTABLE");
		else
			tui_print(y++, in.x, in.w, 0, "critical rate %s",
				  s->live.stable ? "below 10 Hz" : "above live.rate");
	}
}

static void stab_draw(tui_app *app, void *p, tui_rect r)
{
	stab_state *s = p;
	draw_fields(s, (tui_rect){r.y, r.x + 1, 1, r.w - 1});
	int lh = r.h - 1 >= 2 * LIVE_H ? LIVE_H : 0;
	draw_routh(app, s, (tui_rect){r.y + 1, r.x, r.h - 1 - lh, LEFT_W});
	if (lh)
		draw_live(app, s, (tui_rect){r.y + r.h - lh, r.x, lh, LEFT_W});
	int mh = (int)s->with.n + 3;
	if (mh > (r.h - 1) / 2 - 1)
		mh = (r.h - 1) / 2 - 1;
	if (mh < 4)
		mh = 4;
	tui_rect right = {r.y + 1, r.x + LEFT_W, r.h - 1, r.w - LEFT_W};
	draw_modes(app, s, (tui_rect){right.y, right.x, mh, right.w});
	draw_nichols(app, s, (tui_rect){right.y + mh, right.x, right.h - mh, right.w});
}

/* ---------------------------------------------------------- actions */

static int stab_action(tui_app *app, void *p, tui_action a)
{
	stab_state *s = p;
	char b[32];
	static const char *const prompts[] = {"frozen at t [s]", "sample period T [s] (0 = continuous)",
					      "hold", "delay [s]"};
	switch (a) {
	case ACT_UP: case ACT_LEFT: s->field = (s->field + N_FIELDS - 1) % N_FIELDS; break;
	case ACT_DOWN: case ACT_RIGHT: s->field = (s->field + 1) % N_FIELDS; break;
	case ACT_TOGGLE:
		tui_apply_setf(app, "stability.hold=%s", fs_hold_name((fs_hold)((s->hold + 1) % FS_HOLD_COUNT)));
		break;
	case ACT_EDIT:
		if (s->field == F_HOLD) {
			tui_apply_setf(app, "stability.hold=%s", fs_hold_name((fs_hold)((s->hold + 1) % FS_HOLD_COUNT)));
			break;
		}
		snprintf(b, sizeof b, "%.15g", s->field == F_TIME ? s->t_s
			 : s->field == F_TS ? s->ts_s : s->delay_s);
		tui_edit_begin(app, s->field, b, NULL, "%s", prompts[s->field]);
		break;
	default: return 0;
	}
	return TUI_REDRAW;
}

static int stab_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	(void)p;
	char *end;
	double v = strtod(text, &end);
	while (*end == ' ')
		end++;
	if (end == text || *end || !isfinite(v) || v < 0) {
		tui_msg(app, true, "'%s': expected a number >= 0 (s)", text);
		return TUI_REDRAW;
	}
	static const char *const keys[] = {"at", "ts", "hold", "delay"};
	tui_apply_setf(app, "stability.%s=%s", keys[tag], text);
	return TUI_REDRAW;
}

static const tui_binding stability_keys[] = {
	{KEY_UP, ACT_UP, "select a field"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{'\n', ACT_EDIT, "edit the field (toggles ZOH)"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{'z', ACT_TOGGLE, "toggle the zero-order hold"},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_stability = {
	.keys = stability_keys,
	.plot = stab_plot,
	.name = "Stability",
	.create = stab_create,
	.destroy = stab_destroy,
	.update = stab_update,
	.draw = stab_draw,
	.action = stab_action,
	.edit_done = stab_edit_done,
};
