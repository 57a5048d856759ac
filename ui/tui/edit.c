/*
 * edit.c - the one-line editor every screen uses to edit a cell or a field
 * (drawn on the status row), with completion of file paths and of word
 * lists (enum values, channel names).  While it is active it takes every
 * key, so the digits and letters bound to screens type text instead.
 */
#include <dirent.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "tui/tui.h"

void tui_edit_begin(tui_app *app, int tag, const char *initial,
		    tui_complete_fn complete, const char *fmt, ...)
{
	tui_edit *e = &app->edit;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(e->prompt, sizeof e->prompt, fmt, ap);
	va_end(ap);
	snprintf(e->buf, sizeof e->buf, "%s", initial ? initial : "");
	e->len = e->cur = (int)strlen(e->buf);
	e->tag = tag;
	e->complete = complete;
	e->active = true;
}

static void edit_insert(tui_edit *e, int ch)
{
	if (e->len + 1 >= (int)sizeof e->buf)
		return;
	memmove(e->buf + e->cur + 1, e->buf + e->cur, (size_t)(e->len - e->cur + 1));
	e->buf[e->cur++] = (char)ch;
	e->len++;
}

static void edit_delete(tui_edit *e, int at)
{
	if (at < 0 || at >= e->len)
		return;
	memmove(e->buf + at, e->buf + at + 1, (size_t)(e->len - at));
	e->len--;
	if (e->cur > at)
		e->cur--;
}

/* The cursor and deletion keys; false when key is none of them. */
static bool edit_motion(tui_edit *e, int key)
{
	switch (key) {
	case KEY_LEFT: if (e->cur > 0) e->cur--; return true;
	case KEY_RIGHT: if (e->cur < e->len) e->cur++; return true;
	case KEY_HOME: case 1: e->cur = 0; return true;
	case KEY_END: case 5: e->cur = e->len; return true;
	case KEY_BACKSPACE: case 127: case 8: edit_delete(e, e->cur - 1); return true;
	case KEY_DC: edit_delete(e, e->cur); return true;
	case 21: e->buf[0] = '\0'; e->len = e->cur = 0; return true;
	default: return false;
	}
}

int tui_edit_key(tui_app *app, int key)
{
	tui_edit *e = &app->edit;
	const tui_screen_ops *ops = app->screens[app->cur];
	void *st = app->st[app->cur];
	if (key == 27) {
		e->active = false;
		tui_msg(app, false, "edit cancelled");
		return TUI_REDRAW;
	}
	if (key == '\n' || key == '\r' || key == KEY_ENTER) {
		e->active = false;
		if (e->tag < 0)
			return tui_global_edit_done(app, e->tag, e->buf);
		return TUI_REDRAW | (ops->edit_done ? ops->edit_done(app, st, e->tag, e->buf) : 0);
	}
	if (key == '\t' && e->complete) {
		e->complete(app, st, e->buf, sizeof e->buf);
		e->len = e->cur = (int)strlen(e->buf);
	} else if (!edit_motion(e, key)) {
		if (key < 32 || key > 126)
			return 0;
		edit_insert(e, key);
	}
	if (ops->edit_change)
		ops->edit_change(app, st, e->tag, e->buf);
	return TUI_REDRAW;
}

void tui_edit_draw(tui_app *app, int y)
{
	tui_edit *e = &app->edit;
	move(y, 0);
	clrtoeol();
	int pw = (int)strlen(e->prompt) + 2;
	tui_print(y, 0, COLS, A_BOLD, "%s: ", e->prompt);
	int room = COLS - pw - 1;
	int off = e->cur > room ? e->cur - room : 0;
	tui_print(y, pw, room, A_UNDERLINE, "%s", e->buf + off);
	app->cursor_y = y;
	app->cursor_x = pw + e->cur - off;
}

/* ------------------------------------------------------- completion */

/* Extends buf's last `plen` characters (the prefix) to the longest
 * common prefix of the candidates; lists them in the message. */
typedef struct {
	char common[TUI_EDIT_MAX];
	int count;
	char list[300];
} matches;

static void match_add(matches *m, const char *cand)
{
	if (m->count++ == 0)
		snprintf(m->common, sizeof m->common, "%s", cand);
	else {
		size_t i = 0;
		while (m->common[i] && m->common[i] == cand[i])
			i++;
		m->common[i] = '\0';
	}
	size_t l = strlen(m->list);
	if (l + strlen(cand) + 2 < sizeof m->list)
		snprintf(m->list + l, sizeof m->list - l, "%s%s", l ? " " : "", cand);
}

static void match_report(tui_app *app, const matches *m)
{
	if (m->count == 0)
		tui_msg(app, true, "no completion");
	else if (m->count > 1)
		tui_msg(app, false, "%d matches: %s", m->count, m->list);
	else
		tui_msg(app, false, "completed");
}

void tui_complete_words(tui_app *app, char *buf, size_t n,
			const char *const *words)
{
	matches m = {{0}, 0, {0}};
	size_t l = strlen(buf);
	for (int i = 0; words && words[i]; i++)
		if (!strncmp(words[i], buf, l))
			match_add(&m, words[i]);
	if (m.count)
		snprintf(buf, n, "%s", m.common);
	match_report(app, &m);
}

void tui_complete_path(tui_app *app, void *st, char *buf, size_t n)
{
	(void)st;
	char dir[TUI_EDIT_MAX], base[TUI_EDIT_MAX];
	const char *slash = strrchr(buf, '/');
	if (slash) {
		snprintf(dir, sizeof dir, "%.*s", (int)(slash - buf + 1), buf);
		snprintf(base, sizeof base, "%s", slash + 1);
	} else {
		snprintf(dir, sizeof dir, "%s", "");
		snprintf(base, sizeof base, "%s", buf);
	}
	DIR *d = opendir(dir[0] ? dir : ".");
	if (!d) {
		tui_msg(app, true, "%s: cannot read the directory", dir[0] ? dir : ".");
		return;
	}
	matches m = {{0}, 0, {0}};
	struct dirent *de;
	size_t bl = strlen(base);
	while ((de = readdir(d)))
		if (de->d_name[0] != '.' && !strncmp(de->d_name, base, bl))
			match_add(&m, de->d_name);
	closedir(d);
	if (m.count) {
		char out[2 * TUI_EDIT_MAX];
		snprintf(out, sizeof out, "%s%s", dir, m.common);
		if (m.count == 1) {
			DIR *sub = opendir(out);
			if (sub) {
				closedir(sub);
				strncat(out, "/", sizeof out - strlen(out) - 1);
			}
		}
		snprintf(buf, n, "%s", out);
	}
	match_report(app, &m);
}
