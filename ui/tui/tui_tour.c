/*
 * tui_tour.c - the guided tour over the workbench (tui.h, docs/tour.md):
 * the tour file read by the core (tour.h), one step on show at a time in
 * a panel under the current screen.  A step loads its preset and
 * overrides afresh (tui_load_preset), saving to a copy in the working
 * directory; the shipped preset is only ever read.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "files/tour.h"
#include "tui/tui.h"

#define TOUR_PANEL_MIN 4     /* rows: the bar, keys and two of what to see */
#define SCREEN_ROWS_MIN 18   /* rows the screen keeps beside the panel     */

struct tui_tour {
	fs_tour t;
	int cur; /* 0-based step on show */
	int go;  /* the step a confirmed change goes to */
};

/* tour-NN-NAME.yaml: where a step's edits are saved. */
static void copy_name(const fs_tour_step *s, int i, char *buf, size_t n)
{
	const char *base = strrchr(s->preset, '/');
	base = base ? base + 1 : s->preset;
	snprintf(buf, n, "tour-%02d-%.900s", i + 1, base);
}

static bool show(tui_app *app, int i)
{
	struct tui_tour *tt = app->tour;
	const fs_tour_step *s = &tt->t.steps[i];
	const char *sets[FS_TOUR_MAX_SETS];
	for (int j = 0; j < s->n_sets; j++)
		sets[j] = s->sets[j];
	char copy[FS_PATH_MAX];
	copy_name(s, i, copy, sizeof copy);
	if (!tui_load_preset(app, s->preset, sets, s->n_sets, copy))
		return false;
	tt->cur = i;
	int scr = tui_screen_find(s->screen);
	if (scr >= 0)
		app->cur = scr;
	tui_msg(app, false, "tour step %d of %d", i + 1, tt->t.n);
	return true;
}

static void go_confirmed(tui_app *app, void *st)
{
	(void)st;
	show(app, app->tour->go);
}

/* To step i, asking first when the step's edits are unsaved. */
static void go(tui_app *app, int i)
{
	struct tui_tour *tt = app->tour;
	tt->go = i;
	if (app->modified)
		tui_confirm(app, go_confirmed, NULL, "drop this step's unsaved edits?");
	else
		show(app, i);
}

bool tui_tour_start(tui_app *app, const char *path, int step)
{
	const char *names[TUI_MAX_SCREENS + 1];
	int k = 0;
	for (; tui_screens[k] && k < TUI_MAX_SCREENS; k++)
		names[k] = tui_screens[k]->name;
	names[k] = NULL;
	struct tui_tour *tt = calloc(1, sizeof *tt);
	if (!tt) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	fs_error err;
	fs_error_clear(&err);
	if (fs_tour_load(path, names, &tt->t, &err)) {
		tui_msg(app, true, "%s", err.msg);
		free(tt);
		return false;
	}
	if (step < 1 || step > tt->t.n) {
		tui_msg(app, true, "%s: no step %d (it has %d)", path, step, tt->t.n);
		fs_tour_clear(&tt->t);
		free(tt);
		return false;
	}
	tui_tour_free(app);
	app->tour = tt;
	snprintf(app->tour_path, sizeof app->tour_path, "%s", path);
	if (!show(app, step - 1)) {
		char why[sizeof app->msg];
		snprintf(why, sizeof why, "%s", app->msg);
		tui_tour_free(app);
		tui_msg(app, true, "%s", why);
		return false;
	}
	return true;
}

int tui_tour_key(tui_app *app, int key)
{
	struct tui_tour *tt = app->tour;
	switch (key) {
	case '>':
		if (tt->cur + 1 < tt->t.n)
			go(app, tt->cur + 1);
		else
			tui_msg(app, false, "the last step of the tour: < goes back, Esc leaves");
		return TUI_REDRAW;
	case '<':
		if (tt->cur > 0)
			go(app, tt->cur - 1);
		else
			tui_msg(app, false, "the first step of the tour: > goes on");
		return TUI_REDRAW;
	case 'T':
		go(app, tt->cur);
		return TUI_REDRAW;
	case 27:
		tui_msg(app, false, "left the tour at step %d (? then t opens it again)",
			tt->cur + 1);
		tui_tour_free(app);
		return TUI_REDRAW | TUI_RESIZE;
	default:
		return -1;
	}
}

/* The length of the next line of text at most w columns, broken at a
 * space; *next gets where the line after it starts. */
static int wrap(const char *text, int w, const char **next)
{
	int n = (int)strlen(text);
	if (n <= w) {
		*next = text + n;
		return n;
	}
	int cut = w;
	while (cut > 0 && text[cut] != ' ')
		cut--;
	if (cut == 0)
		cut = w;
	*next = text + cut;
	while (**next == ' ')
		(*next)++;
	return cut;
}

static int lines_of(const char *text, int w)
{
	int n = 0;
	for (const char *p = text; *p; n++)
		wrap(p, w, &p);
	return n;
}

/* Up to max rows of label + text wrapped in r's width from row *y; the
 * last row shown ends in the cut mark when text is longer. */
static void para(tui_app *app, tui_rect r, int *y, int max, const char *label,
		 const char *text)
{
	int lw = (int)strlen(label), w = r.w - lw - 1;
	if (w < 10 || max < 1)
		return;
	tui_print(*y, r.x, lw, A_BOLD | tui_color(app, TUI_C_TITLE), "%s", label);
	const char *p = text;
	for (int k = 0; *p && k < max && *y < r.y + r.h; k++) {
		const char *next;
		int len = wrap(p, w, &next);
		if (k == max - 1 && *next)
			tui_print(*y, r.x + lw, w, 0, "%s", p); /* tui_print marks the cut */
		else
			tui_print(*y, r.x + lw, w, 0, "%.*s", len, p);
		(*y)++;
		p = next;
	}
}

#define L_LOOK "Look: "
#define L_KEYS "Keys: "
#define L_CAPT "Caption: "

int tui_tour_height(const tui_app *app, int h)
{
	if (!app->tour)
		return 0;
	const fs_tour_step *s = &app->tour->t.steps[app->tour->cur];
	int w = COLS - 2;
	int need = 1 + lines_of(s->keys, w - (int)strlen(L_KEYS) - 1) +
		   lines_of(s->look, w - (int)strlen(L_LOOK) - 1) +
		   (s->caption[0] ? lines_of(s->caption, w - (int)strlen(L_CAPT) - 3) : 0);
	int room = h - SCREEN_ROWS_MIN;
	if (room < TOUR_PANEL_MIN)
		room = TOUR_PANEL_MIN;
	return need < room ? need : room;
}

void tui_tour_draw(tui_app *app, tui_rect r)
{
	struct tui_tour *tt = app->tour;
	const fs_tour_step *s = &tt->t.steps[tt->cur];
	attr_t bar = A_REVERSE | A_BOLD;
	move(r.y, r.x);
	for (int x = 0; x < r.w; x++)
		addch(' ' | bar);
	const char *nav = "> next  < back  T again  Esc leave ";
	int nw = (int)strlen(nav);
	char head[400];
	snprintf(head, sizeof head, " Tour %d/%d  %s: %s", tt->cur + 1, tt->t.n,
		 s->figure, s->title);
	int hw = r.w - nw - 1;
	if (hw < 20)
		hw = r.w, nw = 0;
	tui_print(r.y, r.x, hw, bar, "%s", head);
	if (nw)
		tui_print(r.y, r.x + r.w - nw, nw, bar, "%s", nav);
	tui_rect in = {r.y + 1, r.x + 1, r.h - 1, r.w - 2};
	int y = in.y, rows = in.h;
	/* the keys first, then what to look at, then the caption with the room left */
	int kw = in.w - (int)strlen(L_KEYS) - 1, lw = in.w - (int)strlen(L_LOOK) - 1;
	int nk = lines_of(s->keys, kw), nl = lines_of(s->look, lw);
	if (nk > rows - 1 && rows > 1)
		nk = rows - 1;
	if (nk > rows)
		nk = rows;
	int left = rows - nk;
	int look_rows = nl < left ? nl : left;
	int cap_rows = left - look_rows;
	if (s->caption[0] && cap_rows > 0) {
		char q[600];
		snprintf(q, sizeof q, "\"%s\"", s->caption);
		para(app, in, &y, cap_rows, L_CAPT, q);
	}
	para(app, in, &y, look_rows, L_LOOK, s->look);
	para(app, in, &y, nk, L_KEYS, s->keys);
}

void tui_tour_free(tui_app *app)
{
	if (!app->tour)
		return;
	fs_tour_clear(&app->tour->t);
	free(app->tour);
	app->tour = NULL;
}
