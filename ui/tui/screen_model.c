/*
 * screen_model.c - the Model screen: the vehicle's mass and link tables
 * (Appendix A's lumped model), the motor and strut fields, and the derived
 * values of the stand (M_v, M_vm, K_om, K_5m, K_5O, C_5O of eq. 7.7 and
 * Table 7-1) from fs_model_finish, recomputed on a copy as the user types.
 * Every edit goes through fs_preset_set (numbers) or a copy of the tables
 * (names, link ends, rows) and fs_preset_finish; a refused edit shows the
 * core's message and keeps the old value.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/model.h"
#include "model/preset.h"
#include "tui/tui.h"

enum { SEC_MASSES, SEC_LINKS, SEC_FIELDS, N_SEC };

static const tui_field fields[] = {
	{"motor on (attach)", "vehicle.attach", ""},
	{"motor mass M_m0", "motor.mass", "mass"},
	{"motor I_sp", "motor.isp", "s"},
	{"motor link k (K_5m)", "motor.link.k", "force/length"},
	{"motor link c (C_5m)", "motor.link.c", "force*s/length"},
	{"transducer k", "strut.transducer_k", "force/length"},
	{"actuator k", "strut.actuator_k", "force/length"},
	{"strut k (0: series)", "strut.k", "force/length"},
	{"gravity g", "units.g", "length/s^2"},
};
#define N_FIELDS ((int)(sizeof fields / sizeof fields[0]))

typedef struct {
	int sec;
	int row[N_SEC], col[N_SEC];
	fs_config *cand;     /* scratch for edits and the live preview */
	bool previewing, preview_ok;
	char preview_err[FS_ERROR_MSG_MAX];
	char pending[FS_NAME_MAX + 48]; /* the delete waiting for y: its message */
} model_state;

static void *model_create(tui_app *app)
{
	(void)app;
	model_state *s = calloc(1, sizeof *s);
	if (s && !(s->cand = malloc(sizeof *s->cand))) {
		free(s);
		return NULL;
	}
	return s;
}

static void model_destroy(void *p)
{
	model_state *s = p;
	free(s->cand);
	free(s);
}

static int n_rows(const tui_app *app, int sec)
{
	return sec == SEC_MASSES ? app->cfg.model.n_masses
	       : sec == SEC_LINKS ? app->cfg.model.n_links : N_FIELDS;
}

static int n_cols(int sec)
{
	return sec == SEC_MASSES ? 2 : sec == SEC_LINKS ? 4 : 1;
}

/* -------------------------------------------------------- candidates */

static bool fail(char *err, size_t n, const char *msg)
{
	snprintf(err, n, "%s", msg);
	return false;
}

/* Sets link row's k or c through fs_preset_set (its checks and message);
 * that path names the first link between the two masses, so the value is
 * moved to the row when the row is a parallel duplicate. */
static bool set_link_value(fs_config *c, int row, int col, const char *text,
			   char *err, size_t n)
{
	fs_model *m = &c->model;
	fs_link keep = m->links[row];
	const char *a = m->masses[keep.a].name;
	const char *b = keep.b == FS_GROUND ? "ground" : m->masses[keep.b].name;
	char assign[320];
	snprintf(assign, sizeof assign, "vehicle.links.%s-%s.%c=%s", a, b,
		 col == 2 ? 'k' : 'c', text);
	fs_link before[FS_MAX_LINKS];
	memcpy(before, m->links, sizeof before);
	fs_error e;
	if (fs_preset_set(c, assign, &e))
		return fail(err, n, e.msg);
	for (int j = 0; j < m->n_links; j++)
		if (j != row && memcmp(&before[j], &m->links[j], sizeof before[j])) {
			double v = col == 2 ? m->links[j].k : m->links[j].c;
			m->links[j] = before[j];
			if (col == 2) m->links[row].k = v; else m->links[row].c = v;
		}
	return true;
}

static bool set_link_end(fs_config *c, int row, int col, const char *text,
			 char *err, size_t n)
{
	fs_model *m = &c->model;
	int i = fs_model_find_mass(m, text);
	bool ground = col == 1 && !strcmp(text, "ground");
	if (ground)
		i = FS_GROUND;
	else if (i < 0) {
		char msg[FS_ERROR_MSG_MAX];
		snprintf(msg, sizeof msg, "unknown mass '%s' (a mass name%s)", text,
			 col == 1 ? " or ground" : "");
		return fail(err, n, msg);
	}
	if (col == 0) m->links[row].a = i; else m->links[row].b = i;
	return true;
}

static bool set_mass_name(fs_config *c, int row, const char *text, char *err,
			  size_t n)
{
	fs_model *m = &c->model;
	if (!*text || strlen(text) >= FS_NAME_MAX || strchr(text, '-') ||
	    strchr(text, ' ') || !strcmp(text, "ground"))
		return fail(err, n, "a mass name is 1-63 characters without '-' or "
			    "spaces, and not 'ground'");
	int j = fs_model_find_mass(m, text);
	if (j >= 0 && j != row)
		return fail(err, n, "that name is taken by another mass");
	snprintf(m->masses[row].name, FS_NAME_MAX, "%s", text);
	return true;
}

/* Builds the candidate of editing cell (sec, row, col) to text into
 * s->cand (not finished); false with a message in err. */
static bool build(tui_app *app, model_state *s, int tag, const char *text,
		  char *err, size_t n)
{
	int sec = tag / 10000, row = tag / 10 % 1000, col = tag % 10;
	fs_config *c = s->cand;
	*c = app->cfg;
	fs_error e;
	char assign[400];
	if (sec == SEC_FIELDS)
		snprintf(assign, sizeof assign, "%s=%s", fields[row].path, text);
	else if (sec == SEC_MASSES && col == 1)
		snprintf(assign, sizeof assign, "vehicle.masses.%s.m=%s",
			 c->model.masses[row].name, text);
	else if (sec == SEC_MASSES)
		return set_mass_name(c, row, text, err, n);
	else if (col >= 2)
		return set_link_value(c, row, col, text, err, n);
	else
		return set_link_end(c, row, col, text, err, n);
	if (fs_preset_set(c, assign, &e))
		return fail(err, n, e.msg);
	return true;
}

static void model_edit_change(tui_app *app, void *p, int tag, const char *text)
{
	model_state *s = p;
	fs_error e;
	s->previewing = true;
	s->preview_ok = build(app, s, tag, text, s->preview_err, sizeof s->preview_err);
	if (s->preview_ok && fs_preset_finish(s->cand, &e)) {
		s->preview_ok = false;
		snprintf(s->preview_err, sizeof s->preview_err, "%s", e.msg);
	}
}

static int model_edit_done(tui_app *app, void *p, int tag, const char *text)
{
	model_state *s = p;
	char err[FS_ERROR_MSG_MAX], what[400];
	s->previewing = false;
	if (!build(app, s, tag, text, err, sizeof err)) {
		tui_msg(app, true, "%s", err);
		return TUI_REDRAW;
	}
	snprintf(what, sizeof what, "%s = %s", app->edit.prompt, text);
	tui_apply_config(app, s->cand, what);
	return TUI_REDRAW;
}

/* ------------------------------------------------------------ rows */

/* A new mass linked to the selected one (its first link's k and c). */
static void insert_mass(tui_app *app, model_state *s)
{
	fs_config *c = s->cand;
	*c = app->cfg;
	fs_model *m = &c->model;
	if (m->n_masses >= FS_MAX_MASSES || m->n_links >= FS_MAX_LINKS) {
		tui_msg(app, true, "the model is full (%d masses, %d links)",
			FS_MAX_MASSES, FS_MAX_LINKS);
		return;
	}
	int sel = s->row[SEC_MASSES] < m->n_masses ? s->row[SEC_MASSES] : m->n_masses - 1;
	int n = m->n_masses;
	fs_mass *nm = &m->masses[n];
	for (int k = n + 1;; k++) {
		snprintf(nm->name, FS_NAME_MAX, "M%d", k);
		if (fs_model_find_mass(m, nm->name) < 0)
			break;
	}
	nm->m = sel >= 0 ? m->masses[sel].m : 1.0;
	m->n_masses++;
	if (sel >= 0) {
		fs_link l = {sel, n, 1e5, 0};
		for (int j = 0; j < m->n_links; j++)
			if (m->links[j].a == sel || m->links[j].b == sel) {
				l.k = m->links[j].k, l.c = m->links[j].c;
				break;
			}
		m->links[m->n_links++] = l;
	}
	char what[2 * FS_NAME_MAX + 32];
	snprintf(what, sizeof what, "added mass %s (linked to %s)", nm->name,
		 sel >= 0 ? m->masses[sel].name : "nothing");
	if (tui_apply_config(app, c, what))
		s->row[SEC_MASSES] = n;
}

/* Adopts the delete prepared in s->cand and keeps the rows in range. */
static void do_delete(tui_app *app, void *p)
{
	model_state *s = p;
	if (!tui_apply_config(app, s->cand, s->pending))
		return;
	const fs_model *m = &app->cfg.model;
	if (s->row[SEC_MASSES] >= m->n_masses)
		s->row[SEC_MASSES] = m->n_masses - 1;
	if (s->row[SEC_LINKS] >= m->n_links)
		s->row[SEC_LINKS] = m->n_links > 0 ? m->n_links - 1 : 0;
}

/* A delete that would split the vehicle or tie it to ground (or free a
 * grounded one) asks first and says what it does; any other goes ahead.
 * Either way u undoes it. */
static void confirm_delete(tui_app *app, model_state *s, const char *what)
{
	snprintf(s->pending, sizeof s->pending, "%s", what);
	fs_connectivity was, now;
	fs_model_connectivity(&app->cfg.model, &was);
	fs_model_connectivity(&s->cand->model, &now);
	if (now.n_pieces <= was.n_pieces && (now.n_ground > 0) == (was.n_ground > 0)) {
		do_delete(app, s);
		return;
	}
	char text[256];
	fs_model_connectivity_text(&s->cand->model, &now, text, sizeof text);
	tui_confirm(app, do_delete, s, "delete %s? The vehicle would be in %s",
		    strncmp(what, "deleted ", 8) ? what : what + 8, text);
}

static void delete_mass(tui_app *app, model_state *s)
{
	fs_config *c = s->cand;
	*c = app->cfg;
	fs_model *m = &c->model;
	int i = s->row[SEC_MASSES];
	if (i >= m->n_masses)
		return;
	if (i == m->attach || i == c->stabilizer.attach) {
		tui_msg(app, true, "%s carries the %s: move it first", m->masses[i].name,
			i == m->attach ? "motor (vehicle.attach)" : "stabilizer");
		return;
	}
	char what[FS_NAME_MAX + 32];
	snprintf(what, sizeof what, "deleted mass %s and its links", m->masses[i].name);
	int k = 0;
	for (int j = 0; j < m->n_links; j++) {
		fs_link l = m->links[j];
		if (l.a == i || l.b == i)
			continue;
		if (l.a > i) l.a--;
		if (l.b > i) l.b--;
		m->links[k++] = l;
	}
	m->n_links = k;
	memmove(&m->masses[i], &m->masses[i + 1], (size_t)(m->n_masses - i - 1) * sizeof m->masses[0]);
	m->n_masses--;
	if (m->attach > i) m->attach--;
	if (c->stabilizer.attach > i) c->stabilizer.attach--;
	confirm_delete(app, s, what);
}

static void insert_link(tui_app *app, model_state *s)
{
	fs_config *c = s->cand;
	*c = app->cfg;
	fs_model *m = &c->model;
	if (m->n_links >= FS_MAX_LINKS || m->n_links == 0) {
		tui_msg(app, true, "cannot add a link here");
		return;
	}
	int sel = s->row[SEC_LINKS] < m->n_links ? s->row[SEC_LINKS] : m->n_links - 1;
	fs_link l = m->links[sel];
	l.b = FS_GROUND;
	m->links[m->n_links++] = l;
	if (tui_apply_config(app, c, "added a link to ground (edit its ends, k and c)"))
		s->row[SEC_LINKS] = m->n_links - 1;
}

static void delete_link(tui_app *app, model_state *s)
{
	fs_config *c = s->cand;
	*c = app->cfg;
	fs_model *m = &c->model;
	int i = s->row[SEC_LINKS];
	if (i >= m->n_links)
		return;
	memmove(&m->links[i], &m->links[i + 1], (size_t)(m->n_links - i - 1) * sizeof m->links[0]);
	m->n_links--;
	confirm_delete(app, s, "deleted the link");
}

/* ---------------------------------------------------------- actions */

/* The text and prompt of the selected cell. */
static void cell_text(tui_app *app, model_state *s, char *buf, size_t n,
		      char *prompt, size_t pn)
{
	const fs_model *m = &app->cfg.model;
	int row = s->row[s->sec], col = s->col[s->sec];
	static const char *const lcol[] = {"from", "to", "k", "c"};
	static const char *const lunit[] = {"", "", "force/length", "force*s/length"};
	if (s->sec == SEC_FIELDS) {
		tui_field_edit_text(&app->cfg, fields[row].path, buf, n);
		snprintf(prompt, pn, "%s [%s]", fields[row].label,
			 tui_unit(&app->cfg, fields[row].unit));
	} else if (s->sec == SEC_MASSES) {
		const fs_mass *ms = &m->masses[row];
		if (col == 0) snprintf(buf, n, "%s", ms->name);
		else snprintf(buf, n, "%.15g", ms->m);
		snprintf(prompt, pn, "%s %s%s%s", ms->name, col ? "m [" : "name",
			 col ? tui_unit(&app->cfg, "mass") : "", col ? "]" : "");
	} else {
		const fs_link *l = &m->links[row];
		if (col == 0) snprintf(buf, n, "%s", m->masses[l->a].name);
		else if (col == 1) snprintf(buf, n, "%s", l->b == FS_GROUND ? "ground" : m->masses[l->b].name);
		else snprintf(buf, n, "%.15g", col == 2 ? l->k : l->c);
		snprintf(prompt, pn, "link %d %s%s%s%s", row + 1, lcol[col],
			 col >= 2 ? " [" : "", tui_unit(&app->cfg, lunit[col]),
			 col >= 2 ? "]" : "");
	}
}

/* Tab on a link end or the attach field: the vehicle's masses (and
 * ground for a link's second end). */
static void complete_mass(tui_app *app, void *p, char *buf, size_t n)
{
	model_state *s = p;
	const char *words[FS_MAX_MASSES + 2];
	int k = 0;
	for (int i = 0; i < app->cfg.model.n_masses; i++)
		words[k++] = app->cfg.model.masses[i].name;
	if (s->sec == SEC_LINKS)
		words[k++] = "ground";
	words[k] = NULL;
	tui_complete_words(app, buf, n, words);
}

static void begin_edit(tui_app *app, model_state *s)
{
	if (n_rows(app, s->sec) == 0)
		return;
	char buf[TUI_EDIT_MAX], prompt[96], hint[200] = "";
	cell_text(app, s, buf, sizeof buf, prompt, sizeof prompt);
	int tag = s->sec * 10000 + s->row[s->sec] * 10 + s->col[s->sec];
	bool mass = (s->sec == SEC_LINKS && s->col[s->sec] < 2) ||
		    (s->sec == SEC_FIELDS && !strcmp(fields[s->row[s->sec]].path, "vehicle.attach"));
	if (mass)
		tui_choices_hint(&app->cfg, NULL, s->sec == SEC_LINKS && s->col[s->sec] == 1,
				 hint, sizeof hint);
	tui_edit_begin(app, tag, buf, mass ? complete_mass : NULL, "%s%s", prompt, hint);
	model_edit_change(app, s, tag, buf);
}

static void move_cursor(tui_app *app, model_state *s, int dr, int dc)
{
	int *r = &s->row[s->sec], *c = &s->col[s->sec];
	int nr = n_rows(app, s->sec), nc = n_cols(s->sec);
	*r += dr, *c += dc;
	if (*r >= nr) *r = nr - 1;
	if (*r < 0) *r = 0;
	if (*c >= nc) *c = nc - 1;
	if (*c < 0) *c = 0;
}

static int model_action(tui_app *app, void *p, tui_action a)
{
	model_state *s = p;
	switch (a) {
	case ACT_UP: move_cursor(app, s, -1, 0); break;
	case ACT_DOWN: move_cursor(app, s, 1, 0); break;
	case ACT_LEFT: move_cursor(app, s, 0, -1); break;
	case ACT_RIGHT: move_cursor(app, s, 0, 1); break;
	case ACT_NEXT: s->sec = (s->sec + 1) % N_SEC; break;
	case ACT_PREV: s->sec = (s->sec + N_SEC - 1) % N_SEC; break;
	case ACT_EDIT: begin_edit(app, s); break;
	case ACT_INSERT:
		if (s->sec == SEC_MASSES) insert_mass(app, s);
		else if (s->sec == SEC_LINKS) insert_link(app, s);
		break;
	case ACT_DELETE:
		if (s->sec == SEC_MASSES) delete_mass(app, s);
		else if (s->sec == SEC_LINKS) delete_link(app, s);
		break;
	default: return 0;
	}
	return TUI_REDRAW;
}

/* ------------------------------------------------------------ draw */

static attr_t cell_attr(const model_state *s, int sec, int row, int col)
{
	return s->sec == sec && s->row[sec] == row && s->col[sec] == col ? A_REVERSE : 0;
}

static void draw_masses(tui_app *app, model_state *s, tui_rect r)
{
	const fs_model *m = &app->cfg.model;
	tui_box(app, r, s->sec == SEC_MASSES ? "Masses *" : "Masses");
	tui_rect in = tui_inner(r);
	tui_print(in.y, in.x, in.w - 1, A_BOLD, "%-3s%-10sm [%s]", "#", "name",
		  tui_unit(&app->cfg, "mass"));
	int f, vis = tui_list_window(m->n_masses, in.h - 1, s->row[SEC_MASSES], &f);
	for (int i = f; i < f + vis; i++) {
		int y = in.y + 1 + i - f;
		char v[24];
		tui_print(y, in.x, 3, 0, "%-3d", i + 1);
		tui_print(y, in.x + 3, 9, cell_attr(s, SEC_MASSES, i, 0), "%-9s", m->masses[i].name);
		tui_print(y, in.x + 13, in.w - 14, cell_attr(s, SEC_MASSES, i, 1), "%-10s",
			  tui_num_fit(v, sizeof v, m->masses[i].m, 6, NULL, in.w - 14));
	}
	tui_list_more(in.y + 1 + vis, in.x, in.w - 1, 0, f, vis, m->n_masses);
}

static void draw_links(tui_app *app, model_state *s, tui_rect r)
{
	const fs_model *m = &app->cfg.model;
	tui_box(app, r, s->sec == SEC_LINKS ? "Links *" : "Links");
	tui_rect in = tui_inner(r);
	char k[32], c[32];
	snprintf(k, sizeof k, "k [%s]", tui_unit(&app->cfg, "force/length"));
	snprintf(c, sizeof c, "c [%s]", tui_unit(&app->cfg, "force*s/length"));
	tui_print(in.y, in.x, in.w - 1, A_BOLD, "%-3s%-8s%-8s%-14s%s", "#", "from", "to", k, c);
	int f, vis = tui_list_window(m->n_links, in.h - 1, s->row[SEC_LINKS], &f);
	for (int i = f; i < f + vis; i++) {
		const fs_link *l = &m->links[i];
		int y = in.y + 1 + i - f;
		char k[24], c[24];
		tui_print(y, in.x, 3, 0, "%-3d", i + 1);
		tui_print(y, in.x + 3, 7, cell_attr(s, SEC_LINKS, i, 0), "%-7s", m->masses[l->a].name);
		tui_print(y, in.x + 11, 7, cell_attr(s, SEC_LINKS, i, 1), "%-7s",
			  l->b == FS_GROUND ? "ground" : m->masses[l->b].name);
		tui_print(y, in.x + 19, 12, cell_attr(s, SEC_LINKS, i, 2), "%-12s",
			  tui_num_fit(k, sizeof k, l->k, 6, NULL, 12));
		tui_print(y, in.x + 33, in.w - 34, cell_attr(s, SEC_LINKS, i, 3), "%-10s",
			  tui_num_fit(c, sizeof c, l->c, 6, NULL, in.w - 34));
	}
	tui_list_more(in.y + 1 + vis, in.x, in.w - 1, 0, f, vis, m->n_links);
}

/* One derived value; its value column is as wide as the widest unit of
 * the box leaves it (11 at most), so the units stay in one column. */
static void derived_row(tui_app *app, int y, int x, int w, const char *label,
			double v, const char *unit)
{
	static const char *const units[] = {"mass", "force/length", "force*s/length"};
	int uw = 0;
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++) {
		int c = tui_text_cols(tui_unit(&app->cfg, units[i]));
		uw = c > uw ? c : uw;
	}
	int vw = w - 1 - 12 - 1 - uw;
	tui_num_row(y, x, w, 0, label, 12, v, 6, tui_unit(&app->cfg, unit),
		    vw > 11 ? 11 : vw);
}

static void draw_derived(tui_app *app, model_state *s, tui_rect r)
{
	bool pre = s->previewing && app->edit.active && s->preview_ok;
	const fs_config *c = pre ? s->cand : &app->cfg;
	const fs_model *m = &c->model;
	tui_box(app, r, pre ? "Derived (as typed)" : "Derived");
	tui_rect in = tui_inner(r);
	double mv = fs_model_vehicle_mass(m);
	double mvm = fs_config_mvm(c);
	int y = in.y;
	derived_row(app, y++, in.x, in.w, "M_v", mv, "mass");
	derived_row(app, y++, in.x, in.w, "M_vm", mvm, "mass");
	derived_row(app, y++, in.x, in.w, "K_om strut", m->kom, "force/length");
	derived_row(app, y++, in.x, in.w, "K_5m flight", m->kam, "force/length");
	derived_row(app, y++, in.x, in.w, "C_5m flight", m->cam, "force*s/length");
	derived_row(app, y++, in.x, in.w, "K_5O analog", m->kao, "force/length");
	derived_row(app, y++, in.x, in.w, "C_5O analog", m->cao, "force*s/length");
	fs_connectivity k;
	fs_model_connectivity(m, &k);
	char text[256];
	fs_model_connectivity_text(m, &k, text, sizeof text);
	bool whole = (k.n_pieces <= 1 || c->intended.split) &&
		     (!k.n_ground || c->intended.grounded);
	char line[600];
	bool typed_err = s->previewing && app->edit.active && !s->preview_ok;
	int end = in.y + in.h;
	snprintf(line, sizeof line, "%s %s", whole ? "vehicle:" : "WARNING", text);
	y += tui_print_wrap(y, in.x, in.w - 1, end - y - (typed_err ? 1 : 0),
			    whole ? 0 : A_BOLD | tui_color(app, TUI_C_ERROR), line);
	if (typed_err) {
		snprintf(line, sizeof line, "as typed: %s", s->preview_err);
		tui_print_wrap(y, in.x, in.w - 1, end - y, A_BOLD | tui_color(app, TUI_C_ERROR),
			       line);
	}
}

static void model_draw(tui_app *app, void *p, tui_rect r)
{
	model_state *s = p;
	int bottom = N_FIELDS + 2;
	int top = r.h - bottom;
	tui_rect masses = {r.y, r.x, top, 30};
	tui_rect links = {r.y, r.x + 30, top, r.w - 30};
	tui_rect form = {r.y + top, r.x, bottom, 44};
	tui_rect der = {r.y + top, r.x + 44, bottom, r.w - 44};
	draw_masses(app, s, masses);
	draw_links(app, s, links);
	tui_box(app, form, s->sec == SEC_FIELDS ? "Motor and strut *" : "Motor and strut");
	tui_form_draw(app, tui_inner(form), fields, N_FIELDS, NULL, s->row[SEC_FIELDS],
		      s->sec == SEC_FIELDS);
	draw_derived(app, s, der);
}

static const tui_binding model_keys[] = {
	{KEY_UP, ACT_UP, "move the cursor"},
	{KEY_DOWN, ACT_DOWN, NULL},
	{KEY_LEFT, ACT_LEFT, NULL},
	{KEY_RIGHT, ACT_RIGHT, NULL},
	{'\t', ACT_NEXT, "next table (masses, links, motor/strut)"},
	{KEY_BTAB, ACT_PREV, "previous table"},
	{'\n', ACT_EDIT, "edit the cell (Esc cancels)"},
	{'\r', ACT_EDIT, NULL},
	{KEY_ENTER, ACT_EDIT, NULL},
	{KEY_IC, ACT_INSERT, "add a mass (linked to this one) or a link"},
	{KEY_DC, ACT_DELETE, "delete the row"},
	{0, ACT_NONE, NULL}
};

const tui_screen_ops tui_screen_model = {
	.keys = model_keys,
	.name = "Model",
	.create = model_create,
	.destroy = model_destroy,
	.draw = model_draw,
	.action = model_action,
	.edit_change = model_edit_change,
	.edit_done = model_edit_done,
};
