/*
 * screen_stabilizer.c - the Stabilizer screen: the stabilizer's fields
 * (kind, attach mass, Omega, S_k, zeta, M_vm, S_c), the damper designed
 * from them (fs_stabilizer_design: eqs. 6.62-6.73 generalised: a, K, M_s,
 * C, S_k K and the roots of the Figure 6-7 quartic), and a chart of the
 * four energy-dissipation schemes (fs_stabilizer_scheme: eqs. 6.37, 6.42,
 * 6.48, 6.49; Figures 6-6 to 6-8), Keff/K and omega Ceff/K against beta,
 * for the current S_k and zeta.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"
#include "model/stabilizer.h"
#include "tui/tui.h"

#define BETA_MAX 3.0  /* the range of Figures 6-6 to 6-8 */
#define N_BETA 241
#define LEFT_W 44

static const tui_field fields[] = {
	{"kind", "stabilizer.kind", ""},
	{"enabled", "stabilizer.enabled", ""},
	{"attach (x_in)", "stabilizer.attach", ""},
	{"Omega", "stabilizer.omega", "rad/s"},
	{"S_k", "stabilizer.sk", ""},
	{"zeta", "stabilizer.zeta", ""},
	{"M_vm (0: M_v+M_m0)", "stabilizer.mvm", "mass"},
	{"S_c (simple)", "stabilizer.sc", ""},
	{"K_ref (simple)", "stabilizer.k_ref", "force/length"},
	{"C_ref (simple)", "stabilizer.c_ref", "force*s/length"},
};
#define N_FIELDS ((int)(sizeof fields / sizeof fields[0]))

typedef struct {
	int field;
	unsigned long gen;
	bool valid;
	fs_stab_design d;
	char err[FS_ERROR_MSG_MAX];
	double beta[N_BETA];
	double re[FS_STAB_N_SCHEMES][N_BETA], im[FS_STAB_N_SCHEMES][N_BETA];
} stabi_state;

static void *stabi_create(tui_app *app)
{
	stabi_state *s = calloc(1, sizeof *s);
	if (s)
		s->gen = app->gen + 1; /* forces the first update */
	return s;
}

static void stabi_destroy(void *p)
{
	free(p);
}

static void compute_schemes(const fs_stab_spec *sp, stabi_state *s)
{
	for (int k = 0; k < FS_STAB_N_SCHEMES; k++)
		for (int i = 0; i < N_BETA; i++) {
			s->beta[i] = BETA_MAX * i / (N_BETA - 1);
			if (fs_stabilizer_scheme((fs_stab_scheme)k, sp->sk, sp->zeta, s->beta[i],
						 &s->re[k][i], &s->im[k][i], NULL))
				s->re[k][i] = s->im[k][i] = NAN;
		}
}

static void stabi_update(tui_app *app, void *p)
{
	stabi_state *s = p;
	if (s->gen == app->gen)
		return;
	s->gen = app->gen;
	const fs_config *c = &app->cfg;
	const fs_stab_spec *sp = &c->stabilizer;
	double mvm = fs_config_mvm(c);
	fs_error err;
	s->valid = fs_stabilizer_design(sp->omega, mvm, sp->sk, sp->zeta, &s->d, &err) == FS_OK;
	if (!s->valid)
		snprintf(s->err, sizeof s->err, "%s", err.msg);
	compute_schemes(sp, s);
}

/* ------------------------------------------------------------ draw */

static void row(tui_app *app, int y, int x, int w, const char *label, double v,
		const char *unit)
{
	tui_num_row(y, x, w, 0, label, 7, v, 6, tui_unit(&app->cfg, unit), 12);
}

static void draw_design(tui_app *app, stabi_state *s, tui_rect r)
{
	tui_box(app, r, "Damper design (eqs. 6.62-6.73)");
	tui_rect in = tui_inner(r);
	if (app->cfg.stabilizer.kind == FS_STAB_SIMPLE)
		tui_print(in.y++, in.x, in.w, A_BOLD, "kind simple: the damper below is not used");
	if (!s->valid) {
		tui_print(in.y, in.x, in.w, tui_color(app, TUI_C_ERROR), "%s", s->err);
		return;
	}
	const fs_stab_design *d = &s->d;
	int y = in.y;
	char a[24], b[24];
	tui_print(y++, in.x, in.w, 0, "beta* %s   a %s rad/s", tui_num(a, sizeof a, d->unit.beta_star, 6),
		  tui_num(b, sizeof b, d->a, 6));
	tui_print(y++, in.x, in.w, 0, "u/a %s   b^2/a^2 %s", tui_num(a, sizeof a, d->unit.u_over_a, 6),
		  tui_num(b, sizeof b, d->unit.b2_over_a2, 6));
	row(app, y++, in.x, in.w, "M_vm", d->mvm, "mass");
	row(app, y++, in.x, in.w, "K", d->k, "force/length");
	row(app, y++, in.x, in.w, "M_s", d->ms, "mass");
	row(app, y++, in.x, in.w, "C", d->c, "force*s/length");
	row(app, y++, in.x, in.w, "S_k K", d->fout_coef, "force/length");
	tui_print(y++, in.x, in.w, A_BOLD, "roots of 6.54 (units of a):");
	for (int i = 0; i < 4 && y < in.y + in.h; i += 2)
		tui_print(y++, in.x + 1, in.w - 1, 0, "%+.4f%+.4fi  %+.4f%+.4fi",
			  d->unit.roots_re[i], d->unit.roots_im[i],
			  d->unit.roots_re[i + 1], d->unit.roots_im[i + 1]);
}

static void draw_schemes(tui_app *app, stabi_state *s, tui_rect r)
{
	static const int colors[FS_STAB_N_SCHEMES] = {TUI_C_S1, TUI_C_S2, TUI_C_S3, TUI_C_S4};
	static const char glyphs[FS_STAB_N_SCHEMES] = {'1', '2', '3', '4'};
	tui_series re[FS_STAB_N_SCHEMES], im[FS_STAB_N_SCHEMES];
	for (int k = 0; k < FS_STAB_N_SCHEMES; k++) {
		re[k] = (tui_series){s->beta, s->re[k], N_BETA, 1, colors[k], glyphs[k]};
		im[k] = (tui_series){s->beta, s->im[k], N_BETA, 1, colors[k], glyphs[k]};
	}
	char sk[24], z[24];
	tui_print(r.y, r.x, r.w, A_BOLD, "schemes at S_k %s, zeta %s:",
		  tui_num(sk, sizeof sk, app->cfg.stabilizer.sk, 4),
		  tui_num(z, sizeof z, app->cfg.stabilizer.zeta, 4));
	int x = r.x + 30;
	for (int k = 0; k < FS_STAB_N_SCHEMES; k++) {
		tui_print(r.y, x, 12, tui_color(app, colors[k]) | A_BOLD, "%c eq. %s",
			  app->ascii ? glyphs[k] : '-', fs_stab_scheme_name((fs_stab_scheme)k));
		x += 12;
	}
	int h = (r.h - 3) / 2;
	tui_axes ax = {0, BETA_MAX, 0, 0, false, false, NULL, NULL};
	tui_print(r.y + 1, r.x, r.w, 0, "Keff/K");
	tui_chart_lines(app, (tui_rect){r.y + 2, r.x, h, r.w}, re, FS_STAB_N_SCHEMES, &ax);
	ax.x_labels = true;
	ax.xlabel = "beta = omega/omega_n";
	tui_print(r.y + 2 + h, r.x, r.w, 0, "omega Ceff/K");
	tui_chart_lines(app, (tui_rect){r.y + 3 + h, r.x, r.h - 3 - h, r.w}, im, FS_STAB_N_SCHEMES, &ax);
}

static void stabi_draw(tui_app *app, void *p, tui_rect r)
{
	stabi_state *s = p;
	int fh = N_FIELDS + 2;
	tui_rect form = {r.y, r.x, fh, LEFT_W};
	tui_box(app, form, "Stabilizer");
	tui_form_draw(app, tui_inner(form), fields, N_FIELDS, NULL, s->field, true);
	draw_design(app, s, (tui_rect){r.y, r.x + LEFT_W, fh, r.w - LEFT_W});
	draw_schemes(app, s, (tui_rect){r.y + fh, r.x, r.h - fh, r.w});
}

/* ---------------------------------------------------------- actions */

static void complete_choice(tui_app *app, void *p, char *buf, size_t n)
{
	stabi_state *s = p;
	const char *path = fields[s->field].path;
	static const char *masses[FS_MAX_MASSES + 1];
	const char *const *words = tui_field_choices(path);
	if (!words) {
		int k = 0;
		for (; k < app->cfg.model.n_masses; k++)
			masses[k] = app->cfg.model.masses[k].name;
		masses[k] = NULL;
		words = masses;
	}
	tui_complete_words(app, buf, n, words);
}

static int stabi_action(tui_app *app, void *p, tui_action a)
{
	stabi_state *s = p;
	char buf[TUI_EDIT_MAX];
	switch (a) {
	case ACT_UP: s->field = (s->field + N_FIELDS - 1) % N_FIELDS; break;
	case ACT_DOWN: s->field = (s->field + 1) % N_FIELDS; break;
	case ACT_EDIT: {
		const tui_field *f = &fields[s->field];
		tui_field_edit_text(&app->cfg, f->path, buf, sizeof buf);
		bool words = tui_field_choices(f->path) || !strcmp(f->path, "stabilizer.attach");
		char hint[160];
		tui_choices_hint(&app->cfg, words ? f->path : "", false, hint, sizeof hint);
		tui_edit_begin(app, s->field, buf, words ? complete_choice : NULL, "%s%s%s%s%s",
			       f->label, *f->unit ? " [" : "", tui_unit(&app->cfg, f->unit),
			       *f->unit ? "]" : "", hint);
		break;
	}
	default: return 0;
	}
	return TUI_REDRAW;
}

static int stabi_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	(void)p;
	tui_apply_setf(app, "%s=%s", fields[tag].path, text);
	return TUI_REDRAW;
}

static const tui_binding stabilizer_keys[] = {
	{KEY_UP, ACT_UP, "select a field"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{'\n', ACT_EDIT, "edit the field"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_stabilizer = {
	.keys = stabilizer_keys,
	.name = "Stabilizer",
	.create = stabi_create,
	.destroy = stabi_destroy,
	.update = stabi_update,
	.draw = stabi_draw,
	.action = stabi_action,
	.edit_done = stabi_edit_done,
};
