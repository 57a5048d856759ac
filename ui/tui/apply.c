/*
 * apply.c - every change the TUI makes to the configuration goes through
 * here: "PATH=VALUE" with fs_preset_set on a copy, then fs_preset_finish,
 * and the copy replaces the configuration only when the core accepts it
 * (otherwise the core's message, the one `--set` would print, is shown and
 * the old value kept), and the undo history.  The text of a field for
 * display is fieldtext.c's.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/preset.h"
#include "tui/tui.h"

/* ---- the undo history ----------------------------------------------- */

static void drop(tui_undo_step *h, int *n)
{
	for (int i = 0; i < *n; i++)
		free(h[i].cfg);
	*n = 0;
}

/* Pushes a copy of cfg onto h (the oldest step falls off a full one). */
static bool push(tui_undo_step *h, int *n, const fs_config *cfg, const char *what)
{
	fs_config *c = malloc(sizeof *c);
	if (!c)
		return false;
	*c = *cfg;
	if (*n == TUI_UNDO_MAX) {
		free(h[0].cfg);
		memmove(h, h + 1, (TUI_UNDO_MAX - 1) * sizeof *h);
		(*n)--;
	}
	h[*n].cfg = c;
	snprintf(h[*n].what, sizeof h[*n].what, "%s", what);
	(*n)++;
	return true;
}

void tui_undo_clear(tui_app *app)
{
	drop(app->undo, &app->n_undo);
	drop(app->redo, &app->n_redo);
}

/* Moves the top of from onto to (with the current configuration) and
 * makes it current. */
static bool step(tui_app *app, tui_undo_step *from, int *nf, tui_undo_step *to,
		 int *nt, const char *verb)
{
	if (*nf == 0) {
		tui_msg(app, true, "nothing to %s", verb);
		return false;
	}
	tui_undo_step *top = &from[*nf - 1];
	if (!push(to, nt, &app->cfg, top->what)) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	app->cfg = *top->cfg;
	/* back at the saved configuration: nothing left to save */
	app->modified = !app->saved || memcmp(&app->cfg, app->saved, sizeof app->cfg) != 0;
	app->gen++;
	tui_msg(app, false, "%s: %s (%d more)", verb, top->what, *nf - 1);
	free(top->cfg);
	(*nf)--;
	return true;
}

void tui_mark_saved(tui_app *app)
{
	if (!app->saved)
		app->saved = malloc(sizeof *app->saved);
	if (app->saved)
		*app->saved = app->cfg;
}

bool tui_undo(tui_app *app)
{
	return step(app, app->undo, &app->n_undo, app->redo, &app->n_redo, "undid");
}

bool tui_redo(tui_app *app)
{
	return step(app, app->redo, &app->n_redo, app->undo, &app->n_undo, "redid");
}

/* ---- changes --------------------------------------------------------- */

bool tui_apply_config(tui_app *app, fs_config *cand, const char *what)
{
	fs_error err;
	fs_error_clear(&err);
	if (fs_preset_finish(cand, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return false;
	}
	if (!memcmp(cand, &app->cfg, sizeof *cand)) {
		tui_msg(app, false, "unchanged");
		return true;
	}
	if (push(app->undo, &app->n_undo, &app->cfg, what))
		drop(app->redo, &app->n_redo);
	app->cfg = *cand;
	app->modified = true;
	app->gen++;
	tui_msg(app, false, "%s", what);
	return true;
}

bool tui_apply_set(tui_app *app, const char *assignment)
{
	fs_config *cand = malloc(sizeof *cand);
	if (!cand) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	*cand = app->cfg;
	fs_error err;
	fs_error_clear(&err);
	bool ok = false;
	if (fs_preset_set(cand, assignment, &err))
		tui_msg(app, true, "%s", err.msg);
	else {
		char what[320];
		snprintf(what, sizeof what, "set %s", assignment);
		ok = tui_apply_config(app, cand, what);
	}
	free(cand);
	return ok;
}

bool tui_apply_setf(tui_app *app, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return tui_apply_set(app, buf);
}
