/*
 * chart.c - line charts and heat maps for the screens.  Lines are drawn
 * with Bresenham's algorithm on a dot canvas: Unicode braille cells (2 x 4
 * dots a cell, U+2800 + dot bits) by default, one glyph per cell with
 * --ascii.  Labels are the ranges of the data, printed with %.4g; the data
 * themselves come from the core.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "tui/tui.h"

#define LABEL_W 10 /* y label column: 9 characters and the axis */

typedef struct {
	int w, h, sx, sy;
	unsigned char *bits;
	short *pair;
	char *glyph;
	bool *as_glyph; /* the cell shows its glyph, not braille */
} canvas;

static bool canvas_init(canvas *c, int w, int h, bool ascii)
{
	c->w = w, c->h = h;
	c->sx = ascii ? 1 : 2;
	c->sy = ascii ? 1 : 4;
	size_t n = (size_t)w * (size_t)h;
	c->bits = calloc(n, 1);
	c->pair = calloc(n, sizeof *c->pair);
	c->glyph = calloc(n, 1);
	c->as_glyph = calloc(n, sizeof *c->as_glyph);
	return c->bits && c->pair && c->glyph && c->as_glyph;
}

static void canvas_clear(canvas *c)
{
	free(c->bits), free(c->pair), free(c->glyph), free(c->as_glyph);
}

/* Braille dot bit of dot (dx, dy) within a cell (dx 0..1, dy 0..3). */
static unsigned char braille_bit(int dx, int dy)
{
	static const unsigned char bit[4][2] = {
		{0x01, 0x08}, {0x02, 0x10}, {0x04, 0x20}, {0x40, 0x80}};
	return bit[dy][dx];
}

static void canvas_dot(canvas *c, int x, int y, short pair, char glyph)
{
	if (x < 0 || y < 0 || x >= c->w * c->sx || y >= c->h * c->sy)
		return;
	size_t i = (size_t)(y / c->sy) * (size_t)c->w + (size_t)(x / c->sx);
	c->bits[i] |= c->sx == 1 ? 1 : braille_bit(x % c->sx, y % c->sy);
	c->pair[i] = pair;
	c->glyph[i] = glyph;
}

static void canvas_line(canvas *c, int x0, int y0, int x1, int y1, short pair,
			char glyph)
{
	int dx = abs(x1 - x0), dy = -abs(y1 - y0);
	int stx = x0 < x1 ? 1 : -1, sty = y0 < y1 ? 1 : -1;
	int e = dx + dy;
	for (;;) {
		canvas_dot(c, x0, y0, pair, glyph);
		if (x0 == x1 && y0 == y1)
			break;
		int e2 = 2 * e;
		if (e2 >= dy) e += dy, x0 += stx;
		if (e2 <= dx) e += dx, y0 += sty;
	}
}

static void canvas_blit(const tui_app *app, const canvas *c, int y0, int x0)
{
	for (int y = 0; y < c->h; y++)
		for (int x = 0; x < c->w; x++) {
			size_t i = (size_t)y * (size_t)c->w + (size_t)x;
			if (!c->bits[i])
				continue;
			attr_t a = tui_color(app, c->pair[i]);
			if (c->sx == 1 || c->as_glyph[i])
				mvaddch(y0 + y, x0 + x, (chtype)c->glyph[i] | a);
			else
				tui_put_wc(y0 + y, x0 + x, (wchar_t)(0x2800 + c->bits[i]), a);
		}
}

/* ------------------------------------------------------------ map */

static double map_x(const tui_chart_map *m, double x)
{
	if (m->xlog)
		return (log10(x) - log10(m->xmin)) / (log10(m->xmax) - log10(m->xmin));
	return (x - m->xmin) / (m->xmax - m->xmin);
}

/* Dot coordinates of (x, y); false for non-finite input. */
static bool to_dot(const tui_chart_map *m, double x, double y, int *dx, int *dy)
{
	double u = map_x(m, x), v = (m->ymax - y) / (m->ymax - m->ymin);
	if (!isfinite(u) || !isfinite(v))
		return false;
	int W = m->plot.w * m->sx, H = m->plot.h * m->sy;
	/* clamp far-away points so that lines keep their direction */
	u = fmax(-4.0, fmin(5.0, u));
	v = fmax(-4.0, fmin(5.0, v));
	*dx = (int)lround(u * (W - 1));
	*dy = (int)lround(v * (H - 1));
	return true;
}

bool tui_chart_cell(const tui_chart_map *m, double x, double y, int *cy, int *cx)
{
	int dx, dy;
	if (!to_dot(m, x, y, &dx, &dy))
		return false;
	if (dx < 0 || dy < 0 || dx >= m->plot.w * m->sx || dy >= m->plot.h * m->sy)
		return false;
	*cx = m->plot.x + dx / m->sx;
	*cy = m->plot.y + dy / m->sy;
	return true;
}

/* The y range of the series over the x window. */
static void data_range(const tui_series *s, int n, double xmin, double xmax,
		       double *lo, double *hi)
{
	*lo = INFINITY, *hi = -INFINITY;
	for (int k = 0; k < n; k++)
		for (size_t i = 0; i < s[k].n; i++) {
			double x = s[k].x[i * s[k].stride], y = s[k].y[i * s[k].stride];
			if (x < xmin || x > xmax || !isfinite(y))
				continue;
			if (y < *lo) *lo = y;
			if (y > *hi) *hi = y;
		}
	if (!isfinite(*lo))
		*lo = -1, *hi = 1;
	if (*hi - *lo <= 1e-12 * fmax(fabs(*lo), fabs(*hi))) {
		double d = fabs(*lo) > 0 ? 0.1 * fabs(*lo) : 1;
		*lo -= d, *hi += d;
	}
}

static bool glyph_mode;

void tui_chart_glyphs(bool on)
{
	glyph_mode = on;
}

/* The cells last drawn by the series of pair and glyph show the glyph
 * (on) or braille (off). */
static void mark_glyphs(canvas *c, short pair, char glyph, bool on)
{
	size_t n = (size_t)c->w * (size_t)c->h;
	for (size_t i = 0; i < n; i++)
		if (c->bits[i] && c->pair[i] == pair && c->glyph[i] == glyph)
			c->as_glyph[i] = on;
}

static void draw_series(canvas *c, const tui_chart_map *m, const tui_series *s)
{
	bool have = false;
	int px = 0, py = 0;
	for (size_t i = 0; i < s->n; i++) {
		double x = s->x[i * s->stride], y = s->y[i * s->stride];
		int dx, dy;
		if (m->xlog && x <= 0) {
			have = false;
			continue;
		}
		if (!to_dot(m, x, y, &dx, &dy)) {
			have = false;
			continue;
		}
		if (have)
			canvas_line(c, px, py, dx, dy, (short)s->color, s->glyph);
		else
			canvas_dot(c, dx, dy, (short)s->color, s->glyph);
		px = dx, py = dy, have = true;
	}
}

/* A tick label: %.3g, with values that are rounding noise against the
 * range shown as 0. */
static const char *tick(char *b, size_t n, double v, double range)
{
	if (fabs(v) < 1e-9 * fabs(range))
		v = 0;
	return tui_num(b, n, v, 3);
}

static void draw_labels(const tui_app *app, const tui_chart_map *m,
			const tui_axes *ax, tui_rect r)
{
	char b[32];
	int ph = m->plot.h;
	double span = m->ymax - m->ymin;
	tui_print(r.y, r.x, LABEL_W - 1, 0, "%*s", LABEL_W - 1, tick(b, sizeof b, m->ymax, span));
	if (ph > 2)
		tui_print(r.y + ph / 2, r.x, LABEL_W - 1, 0, "%*s", LABEL_W - 1,
			  tick(b, sizeof b, 0.5 * (m->ymin + m->ymax), span));
	tui_print(r.y + ph - 1, r.x, LABEL_W - 1, 0, "%*s", LABEL_W - 1,
		  tick(b, sizeof b, m->ymin, span));
	for (int y = 0; y < ph; y++)
		if (app->ascii)
			mvaddch(r.y + y, r.x + LABEL_W - 1, '|');
		else
			tui_put_wc(r.y + y, r.x + LABEL_W - 1, L'│', 0);
	if (!ax->x_labels)
		return;
	int y = r.y + ph, pw = m->plot.w;
	double mid = m->xlog ? sqrt(m->xmin * m->xmax) : 0.5 * (m->xmin + m->xmax);
	tui_print(y, m->plot.x, 12, 0, "%s", tui_num(b, sizeof b, m->xmin, 4));
	tui_num(b, sizeof b, mid, 4);
	tui_print(y, m->plot.x + pw / 2 - (int)strlen(b) / 2, 12, 0, "%s", b);
	tui_num(b, sizeof b, m->xmax, 4);
	tui_print(y, m->plot.x + pw - (int)strlen(b), 12, 0, "%s", b);
	/* the axis name between the middle and the right-hand label; a log
	 * axis says so (its middle label is the geometric mean) */
	char name[96];
	snprintf(name, sizeof name, "%s%s", ax->xlabel ? ax->xlabel : "",
		 ax->xlabel && m->xlog ? ", log" : "");
	int xl = ax->xlabel ? (int)strlen(name) : 0;
	int at = m->plot.x + pw - (int)strlen(b) - xl - 2;
	if (xl && at <= m->plot.x + pw / 2 + 7 && m->xlog) { /* no room: the bare name */
		snprintf(name, sizeof name, "%s", ax->xlabel);
		xl = (int)strlen(name);
		at = m->plot.x + pw - (int)strlen(b) - xl - 2;
	}
	if (xl && at > m->plot.x + pw / 2 + 7)
		tui_print(y, at, xl, 0, "%s", name);
}

tui_chart_map tui_chart_lines(tui_app *app, tui_rect r, const tui_series *s,
			      int n, const tui_axes *ax)
{
	tui_chart_map m;
	m.plot = (tui_rect){r.y, r.x + LABEL_W, r.h - (ax->x_labels ? 1 : 0),
			    r.w - LABEL_W};
	m.xmin = ax->xmin, m.xmax = ax->xmax, m.xlog = ax->xlog;
	m.sx = app->ascii ? 1 : 2;
	m.sy = app->ascii ? 1 : 4;
	if (ax->ymin < ax->ymax)
		m.ymin = ax->ymin, m.ymax = ax->ymax;
	else
		data_range(s, n, m.xmin, m.xmax, &m.ymin, &m.ymax);
	if (m.plot.w < 2 || m.plot.h < 1 || !(m.xmax > m.xmin))
		return m;
	canvas c;
	if (canvas_init(&c, m.plot.w, m.plot.h, app->ascii)) {
		for (int k = 0; k < n; k++) {
			draw_series(&c, &m, &s[k]);
			if (glyph_mode && !app->color && c.sx > 1)
				mark_glyphs(&c, (short)s[k].color, s[k].glyph, k > 0);
		}
		canvas_blit(app, &c, m.plot.y, m.plot.x);
	}
	canvas_clear(&c);
	draw_labels(app, &m, ax, r);
	return m;
}

/* -------------------------------------------------------- heat map */

#define HEAT_GLYPHS 8

static void heat_glyph(const tui_app *app, int y, int x, int level, attr_t a)
{
	static const char ascii[HEAT_GLYPHS + 1] = ".:-=+*#@";
	static const wchar_t uni[HEAT_GLYPHS] = {L'⠁', L'⠃', L'⠇', L'⡇', L'⡏',
						 L'⡟', L'⡿', L'⣿'};
	int pair = TUI_C_HEAT0 + level * TUI_HEAT_LEVELS / HEAT_GLYPHS;
	a |= tui_color(app, pair);
	if (level == -2) /* not run (a cancelled sweep) */
		mvaddch(y, x, ' ' | (a & A_REVERSE));
	else if (level < 0)
		mvaddch(y, x, '?' | a);
	else if (app->ascii)
		mvaddch(y, x, (chtype)ascii[level] | a);
	else
		tui_put_wc(y, x, uni[level], a);
}

static void z_range(const double *z, int n, double *lo, double *hi)
{
	*lo = INFINITY, *hi = -INFINITY;
	for (int i = 0; i < n; i++)
		if (isfinite(z[i])) {
			if (z[i] < *lo) *lo = z[i];
			if (z[i] > *hi) *hi = z[i];
		}
}

static int z_level(double v, double lo, double hi)
{
	if (isinf(v) && v < 0)
		return -2;
	if (!isfinite(v))
		return -1;
	if (!(hi > lo))
		return HEAT_GLYPHS / 2;
	int l = (int)floor((v - lo) / (hi - lo) * HEAT_GLYPHS);
	return l < 0 ? 0 : l >= HEAT_GLYPHS ? HEAT_GLYPHS - 1 : l;
}

static void heat_legend(tui_app *app, int y, int x, int w, double lo, double hi)
{
	char a[24], b[24];
	tui_print(y, x, w, 0, "%s", tui_num(a, sizeof a, lo, 4));
	int gx = x + (int)strlen(a) + 1;
	for (int l = 0; l < HEAT_GLYPHS; l++)
		heat_glyph(app, y, gx + l, l, 0);
	tui_print(y, gx + HEAT_GLYPHS + 1, w, 0, "%s   ? failed  blank: not run",
		  tui_num(b, sizeof b, hi, 4));
}

/* The fewest significant digits (4 ... 9) that tell every label of v[0..n)
 * apart from its neighbours. */
static int label_digits(const double *v, int n)
{
	for (int sig = 4; sig < 9; sig++) {
		bool distinct = true;
		char a[24], b[24];
		for (int i = 1; i < n && distinct; i++)
			distinct = strcmp(tui_num(a, sizeof a, v[i - 1], sig),
					  tui_num(b, sizeof b, v[i], sig)) != 0 || v[i - 1] == v[i];
		if (distinct)
			return sig;
	}
	return 9;
}

void tui_heatmap(tui_app *app, tui_rect r, const double *z, int nx, int ny,
		 const double *xv, const double *yv, int cur_y, int cur_x)
{
	if (nx < 1 || ny < 1 || r.h < 4 || r.w < LABEL_W + 4)
		return;
	int cw = (r.w - LABEL_W - 1) / nx, ch = (r.h - 2) / ny;
	if (cw < 1) cw = 1;
	if (ch < 1) ch = 1;
	/* rows that fit; more scroll a page at a time to keep cur_y on show */
	int vis = (r.h - 2) / ch;
	if (vis > ny)
		vis = ny;
	int top = cur_y >= 0 && vis > 0 ? (cur_y / vis) * vis : 0;
	if (top + vis > ny)
		top = ny - vis;
	double lo, hi;
	z_range(z, nx * ny, &lo, &hi);
	int sig = label_digits(yv, ny);
	char b[24];
	for (int k = 0; k < vis; k++) {
		int iy = top + k;
		tui_print(r.y + k * ch, r.x, LABEL_W - 1, 0, "%*s", LABEL_W - 1,
			  tui_num(b, sizeof b, yv[iy], sig));
		for (int ix = 0; ix < nx && ix * cw < r.w - LABEL_W - 1; ix++) {
			int lv = z_level(z[iy * nx + ix], lo, hi);
			attr_t a = (iy == cur_y && ix == cur_x) ? A_REVERSE : 0;
			for (int dy = 0; dy < ch; dy++)
				for (int dx = 0; dx < cw; dx++)
					heat_glyph(app, r.y + k * ch + dy,
						   r.x + LABEL_W + ix * cw + dx, lv, a);
		}
	}
	/* the "more" marks: an arrow beside the first/last row shown when
	 * rows are above/below, and which rows are on show */
	int xm = r.x + LABEL_W + (nx * cw < r.w - LABEL_W - 1 ? nx * cw : r.w - LABEL_W - 1);
	attr_t ma = A_BOLD | tui_color(app, TUI_C_MARK);
	if (top > 0 && app->ascii)
		mvaddch(r.y, xm, '^' | ma);
	else if (top > 0)
		tui_put_wc(r.y, xm, L'↑', ma);
	if (top + vis < ny && app->ascii)
		mvaddch(r.y + (vis - 1) * ch, xm, 'v' | ma);
	else if (top + vis < ny)
		tui_put_wc(r.y + (vis - 1) * ch, xm, L'↓', ma);
	int yl = r.y + vis * ch;
	tui_print(yl, r.x + LABEL_W, 12, 0, "%s", tui_num(b, sizeof b, xv[0], 4));
	int xe = r.x + LABEL_W + (int)strlen(b) + 1;
	if (vis < ny) {
		char more[48];
		snprintf(more, sizeof more, "rows %d-%d/%d", top + 1, top + vis, ny);
		tui_print(yl, xe, r.x + r.w - xe, ma, "%s", more);
		xe += (int)strlen(more) + 1;
	}
	tui_num(b, sizeof b, xv[nx - 1], 4);
	int xr = r.x + LABEL_W + nx * cw - (int)strlen(b);
	if (xr > xe)
		tui_print(yl, xr, 12, 0, "%s", b);
	heat_legend(app, r.y + r.h - 1, r.x, r.w, lo, hi);
}
