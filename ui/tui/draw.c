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

#include "model/preset.h"
#include "tui/tui.h"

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
		/* never in the middle of a word or a number, nor right after
		 * one (a number whose unit was cut): the mark goes after the
		 * last blank, when the text shown has one */
		size_t b = k;
		while (b > 0 && wbuf[b - 1] != L' ')
			b--;
		if (b > 0)
			k = b;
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

/* v with sig digits in %g, with its exponent shortened ("1.5e-04" as
 * "1.5e-4") when shorter is set. */
static void num_text(char *buf, size_t n, double v, int sig, bool shorter)
{
	tui_num(buf, n, v, sig);
	char *e = strchr(buf, 'e');
	if (!shorter || !e)
		return;
	char *d = e + 1;
	char *from = d;
	if (*from == '+')
		from++;
	else if (*from == '-')
		d++, from++;
	while (*from == '0' && from[1])
		from++;
	memmove(d, from, strlen(from) + 1);
}

int tui_text_cols(const char *s)
{
	wchar_t w[512];
	size_t n = mbstowcs(w, s, sizeof w / sizeof w[0] - 1);
	if (n == (size_t)-1)
		return (int)strlen(s);
	int cols = 0;
	for (size_t i = 0; i < n; i++) {
		int cw = wcwidth(w[i]);
		cols += cw > 0 ? cw : 0;
	}
	return cols;
}

const char *tui_num_fit(char *buf, size_t n, double v, int sig, const char *unit,
			int w)
{
	bool has_unit = unit && *unit;
	for (int s = sig; s >= 1; s--)
		for (int shorter = 0; shorter < 2; shorter++) {
			char num[48];
			num_text(num, sizeof num, v, s, shorter);
			snprintf(buf, n, "%s%s%s", num, has_unit ? " " : "", has_unit ? unit : "");
			if (tui_text_cols(buf) <= w)
				return buf;
		}
	snprintf(buf, n, "%s", w >= 1 ? (cut_ascii ? "~" : "\u2026") : "");
	return buf;
}

/* Splits text into rows of at most w columns at blanks (a word longer
 * than w is split): calls row(line, arg) for each of at most max rows
 * (max < 0: no limit), the last one ending in the cut mark when text is
 * longer; returns the rows text needs (not only those drawn). */
static int wrap_text(const char *text, int w, int max,
		     void (*row)(const wchar_t *line, int i, void *arg), void *arg)
{
	wchar_t t[1024], line[1024];
	size_t n = mbstowcs(t, text, sizeof t / sizeof t[0] - 1);
	if (n == (size_t)-1) {
		for (n = 0; text[n] && n < sizeof t / sizeof t[0] - 1; n++)
			t[n] = (unsigned char)text[n] < 128 ? (wchar_t)text[n] : L'?';
	}
	t[n] = 0;
	if (w < 1)
		return 0;
	int rows = 0;
	size_t p = 0;
	while (p < n) {
		while (p < n && t[p] == L' ')
			p++;
		if (p >= n)
			break;
		size_t end = p, brk = 0;
		int cols = 0;
		while (end < n) {
			int cw = wcwidth(t[end]);
			cw = cw > 0 ? cw : 0;
			if (cols + cw > w)
				break;
			cols += cw;
			end++;
			if (end < n && t[end] == L' ')
				brk = end;
		}
		if (end < n && t[end] != L' ' && brk > p)
			end = brk; /* at the last blank, not inside a word */
		size_t len = end - p;
		wmemcpy(line, t + p, len);
		line[len] = 0;
		bool last = max >= 0 && rows == max - 1;
		if (last && end < n) { /* more than fits: the rest, marked */
			size_t rest = n - p;
			while (rest > len && t[p + rest - 1] == L' ')
				rest--;
			wmemcpy(line, t + p, rest);
			line[rest] = 0;
		}
		if (row && (max < 0 || rows < max))
			row(line, rows, arg);
		rows++;
		p = end;
	}
	return rows;
}

int tui_wrap_rows(int w, const char *text)
{
	return wrap_text(text, w, -1, NULL, NULL);
}

typedef struct {
	int y, x, w;
	attr_t a;
} wrap_at;

static void wrap_row(const wchar_t *line, int i, void *arg)
{
	const wrap_at *at = arg;
	char b[4 * 1024 + 1]; /* a row of 1024 characters of up to 4 bytes */
	size_t n = wcstombs(b, line, sizeof b - 1);
	if (n == (size_t)-1)
		return;
	b[n] = '\0';
	tui_print(at->y + i, at->x, at->w, at->a, "%s", b);
}

int tui_print_wrap(int y, int x, int w, int rows, attr_t a, const char *text)
{
	wrap_at at = {y, x, w, a};
	int need = wrap_text(text, w, rows, wrap_row, &at);
	return need < rows ? need : rows;
}

void tui_num_row(int y, int x, int w, attr_t a, const char *label, int lw,
		 double v, int sig, const char *unit, int vw)
{
	w -= 1; /* the blank before the box's edge */
	int uw = unit && *unit ? tui_text_cols(unit) + 1 : 0;
	if (lw + vw + uw > w)
		vw = w - lw - uw;
	char num[48];
	tui_num_fit(num, sizeof num, v, sig, NULL, vw > 1 ? vw : 1);
	tui_print(y, x, w, a, "%-*s%-*s%s%s", lw, label, vw, num, uw ? " " : "",
		  uw ? unit : "");
}

int tui_list_window(int n, int h, int sel, int *first)
{
	int vis = n > h ? h - 1 : h;
	if (vis < 1)
		vis = h;
	int f = sel >= vis ? sel - vis + 1 : 0;
	if (f > n - vis)
		f = n - vis > 0 ? n - vis : 0;
	*first = f;
	return vis < n ? vis : n;
}

void tui_list_more(int y, int x, int w, attr_t a, int first, int shown, int n)
{
	if (shown >= n)
		return;
	bool above = first > 0, below = first + shown < n;
	tui_print(y, x, w, a, "%s rows %d-%d of %d, more %s", cut_ascii ? "..." : "\u2026",
		  first + 1, first + shown, n,
		  above && below ? "above and below" : above ? "above" : "below");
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
	int lw = 0, uw = 0;
	for (int i = 0; i < n; i++) {
		if ((int)strlen(fields[i].label) > lw)
			lw = (int)strlen(fields[i].label);
		const char *u = tui_unit(&app->cfg, fields[i].unit);
		if (u && tui_text_cols(u) > uw)
			uw = tui_text_cols(u);
	}
	/* the value column: 11 wide, narrower when the units would otherwise
	 * reach the right edge (a blank stays before it) */
	int vw = r.w - lw - 1 - (uw ? uw + 1 : 0) - 1;
	if (vw > 11)
		vw = 11;
	if (vw < 6)
		vw = 6;
	int first, shown = tui_list_window(n, r.h, selected, &first);
	for (int i = first; i < first + shown; i++) {
		char val[FS_PATH_MAX];
		double v;
		const char *u = tui_unit(&app->cfg, fields[i].unit);
		attr_t a = (i == selected && focus) ? A_REVERSE : 0;
		int y = r.y + i - first;
		/* room for the value: up to the unit's column, or to the blank
		 * before the edge when the value is longer than its column */
		int room = r.w - lw - 1 - 1;
		if (fields[i].path)
			tui_field_text(&app->cfg, fields[i].path, val, sizeof val);
		else
			snprintf(val, sizeof val, "%s", local ? local[i] : "");
		if (fields[i].path && fs_preset_get(&app->cfg, fields[i].path, &v, NULL) == FS_OK &&
		    tui_text_cols(val) > vw) /* a number: fewer digits, never cut */
			tui_num_fit(val, sizeof val, v, 6, NULL, vw);
		int len = tui_text_cols(val);
		if (room > 8 && len > room) { /* a path keeps its end (the file name) */
			size_t bytes = strlen(val), keep = bytes;
			while (keep > 0 && tui_text_cols(val + bytes - keep) > room - 1)
				keep--;
			memmove(val + strlen(cut_ascii ? "~" : "\u2026"), val + bytes - keep, keep + 1);
			memcpy(val, cut_ascii ? "~" : "\u2026", strlen(cut_ascii ? "~" : "\u2026"));
			len = tui_text_cols(val);
		}
		tui_print(y, r.x, lw + 1, 0, "%-*s", lw, fields[i].label);
		tui_print(y, r.x + lw + 1, room, a, "%-*s", vw, val);
		int vx = r.x + lw + 1 + (len > vw ? len : vw);
		if (u && *u && vx + 1 + tui_text_cols(u) < r.x + r.w)
			tui_print(y, vx + 1, r.x + r.w - vx - 1, 0, "%s", u);
	}
	tui_list_more(r.y + shown, r.x, r.w - 1, 0, first, shown, n);
}
