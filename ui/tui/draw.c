/*
 * draw.c - small drawing helpers for the screens: clipped text, frames with
 * titles (Unicode box lines, or +-| in --ascii mode), colour attributes that
 * vanish without colours, number formatting and form rows of
 * label / value / unit.  Everything draws into stdscr, which the scripted
 * mode reads back for its dump.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "tui.h"

static bool cut_ascii; /* the cut mark: '~' in --ascii mode, else U+2026 */

void tui_draw_set_ascii(bool ascii)
{
	cut_ascii = ascii;
}

void tui_print(int y, int x, int w, attr_t attr, const char *fmt, ...)
{
	if (w <= 0 || y < 0 || y >= LINES || x >= COLS)
		return;
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (x + w > COLS)
		w = COLS - x;
	/* by display columns, not bytes: a cut never splits a character, and
	 * a text that does not fit ends in a mark instead of a silent cut */
	wchar_t wbuf[512];
	size_t n = mbstowcs(wbuf, buf, sizeof wbuf / sizeof wbuf[0] - 1);
	if (n == (size_t)-1) { /* not valid in this locale: bytes, as ASCII */
		for (n = 0; buf[n] && n < sizeof wbuf / sizeof wbuf[0] - 1; n++)
			wbuf[n] = (unsigned char)buf[n] < 128 ? (wchar_t)buf[n] : L'?';
	}
	wbuf[n] = L'\0';
	int cols = 0;
	size_t k = 0;
	for (; k < n; k++) {
		int cw = wcwidth(wbuf[k]);
		if (cols + (cw > 0 ? cw : 0) > w)
			break;
		cols += cw > 0 ? cw : 0;
	}
	bool cut = k < n;
	if (cut) { /* room for the mark: drop characters until it fits */
		while (k > 0 && cols + 1 > w) {
			int cw = wcwidth(wbuf[--k]);
			cols -= cw > 0 ? cw : 0;
		}
		wbuf[k++] = cut_ascii ? L'~' : L'\u2026';
	}
	wbuf[k] = L'\0';
	attron(attr);
	mvaddwstr(y, x, wbuf);
	attroff(attr);
}

attr_t tui_color(const tui_app *app, int pair)
{
	return app->color ? COLOR_PAIR(pair) : 0;
}

void tui_put_wc(int y, int x, wchar_t wc, attr_t attr)
{
	if (y < 0 || y >= LINES || x < 0 || x >= COLS)
		return;
	wchar_t s[2] = {wc, 0};
	cchar_t cc;
	setcchar(&cc, s, attr, PAIR_NUMBER(attr), NULL);
	mvadd_wch(y, x, &cc);
}

/* One box-drawing piece: Unicode or its ASCII stand-in. */
static void put_line(const tui_app *app, int y, int x, wchar_t uc, char ac)
{
	if (app->ascii)
		mvaddch(y, x, (chtype)ac);
	else
		tui_put_wc(y, x, uc, 0);
}

void tui_box(tui_app *app, tui_rect r, const char *title)
{
	if (r.w < 2 || r.h < 2)
		return;
	for (int x = r.x + 1; x < r.x + r.w - 1; x++) {
		put_line(app, r.y, x, L'─', '-');
		put_line(app, r.y + r.h - 1, x, L'─', '-');
	}
	for (int y = r.y + 1; y < r.y + r.h - 1; y++) {
		put_line(app, y, r.x, L'│', '|');
		put_line(app, y, r.x + r.w - 1, L'│', '|');
	}
	put_line(app, r.y, r.x, L'┌', '+');
	put_line(app, r.y, r.x + r.w - 1, L'┐', '+');
	put_line(app, r.y + r.h - 1, r.x, L'└', '+');
	put_line(app, r.y + r.h - 1, r.x + r.w - 1, L'┘', '+');
	if (title && *title)
		tui_print(r.y, r.x + 2, r.w - 4, A_BOLD | tui_color(app, TUI_C_TITLE),
			  " %s ", title);
}

tui_rect tui_inner(tui_rect r)
{
	return (tui_rect){r.y + 1, r.x + 1, r.h - 2, r.w - 2};
}

const char *tui_num(char *buf, size_t n, double v, int sig)
{
	if (isnan(v))
		snprintf(buf, n, "-");
	else if (isinf(v))
		snprintf(buf, n, v > 0 ? "inf" : "-inf");
	else
		snprintf(buf, n, "%.*g", sig, v);
	return buf;
}

void tui_form_draw(tui_app *app, tui_rect r, const tui_field *fields, int n,
		   const char *const *local, int selected, bool focus)
{
	int lw = 0;
	for (int i = 0; i < n; i++)
		if ((int)strlen(fields[i].label) > lw)
			lw = (int)strlen(fields[i].label);
	int first = selected >= r.h ? selected - r.h + 1 : 0;
	for (int i = first; i < n && i - first < r.h; i++) {
		char val[FS_PATH_MAX];
		if (fields[i].path)
			tui_field_text(&app->cfg, fields[i].path, val, sizeof val);
		else
			snprintf(val, sizeof val, "%s", local ? local[i] : "");
		attr_t a = (i == selected && focus) ? A_REVERSE : 0;
		int y = r.y + i - first;
		/* a long value (a path) keeps its end, where the file name is */
		int room = r.w - lw - 1;
		size_t len = strlen(val);
		if (room > 8 && (int)len > room)
			memmove(val + 3, val + len - (size_t)(room - 3), (size_t)(room - 3) + 1),
				memcpy(val, "...", 3);
		tui_print(y, r.x, lw + 1, 0, "%-*s", lw, fields[i].label);
		tui_print(y, r.x + lw + 1, r.w - lw - 1, a, "%-11s", val);
		int vx = r.x + lw + 1 + ((int)strlen(val) > 11 ? (int)strlen(val) : 11);
		const char *u = tui_unit(&app->cfg, fields[i].unit);
		if (u && *u)
			tui_print(y, vx + 1, r.x + r.w - vx - 1, 0, "%s", u);
	}
}
