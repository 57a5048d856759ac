/*
 * plot_render.c - the PLplot half of plot.h, built as the module
 * fs-plot.so (module.h) so that only a command that draws loads PLplot:
 * one subpage a panel, plenv for the axes (log10 axes take log10 data, as
 * PLplot wants), pllab for the axis labels and the title, pllegend for the
 * legend, and a cmap0 made for paper (white page, black axes, eight
 * distinct series colours), drawn into a scratch file that plot.c puts in
 * place through the one safe write (safefile.h).
 */
#include "plot/plot.h"
#include "module/module.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_W 900
#define DEFAULT_H 700

/* ---- data ----------------------------------------------------------- */

/* The plotted value of v on a linear or log axis; NaN when not drawable. */
static double axis_value(double v, bool log)
{
	if (!isfinite(v))
		return NAN;
	return log ? (v > 0 ? log10(v) : NAN) : v;
}

static bool is_marker(plot_style st)
{
	return st == PLOT_POINTS || st == PLOT_CROSSES || st == PLOT_CIRCLES;
}

static bool has_points(const plot_panel *p)
{
	for (int k = 0; k < p->n; k++)
		if (is_marker(p->s[k].style))
			return true;
	return false;
}

/* plpoin's code of a marker style, and the same glyph as pllegend's
 * Hershey string: a filled dot, a cross, an open circle. */
static int marker_code(plot_style st)
{
	return st == PLOT_CROSSES ? 5 : st == PLOT_CIRCLES ? 4 : 17;
}

static const char *marker_glyph(plot_style st)
{
	return st == PLOT_CROSSES ? "#(846)" : st == PLOT_CIRCLES ? "#(840)" : "#(850)";
}

/* Range of a panel's x (ax = 0) or y (ax = 1) over every series, padded. */
static void range(const plot_panel *p, int ax, double *lo, double *hi)
{
	bool log = ax ? p->ylog : p->xlog;
	*lo = INFINITY;
	*hi = -INFINITY;
	for (int k = 0; k < p->n; k++) {
		const plot_series *s = &p->s[k];
		for (size_t i = 0; i < s->n; i++) {
			double v = axis_value(ax ? s->y[i * s->stride] : s->x[i * s->stride], log);
			if (isfinite(v) && isfinite(axis_value(ax ? s->x[i * s->stride]
								  : s->y[i * s->stride],
								  ax ? p->xlog : p->ylog))) {
				*lo = fmin(*lo, v);
				*hi = fmax(*hi, v);
			}
		}
	}
	if (!(*lo <= *hi)) {
		*lo = 0;
		*hi = 1;
	}
	double span = *hi - *lo;
	if (span <= 1e-12 * fmax(1, fabs(*hi))) {
		double d = fabs(*hi) > 0 ? 0.1 * fabs(*hi) : 1;
		*lo -= d;
		*hi += d;
	} else if (ax || has_points(p)) { /* a time axis spans exactly the data */
		*lo -= 0.05 * span;
		*hi += 0.05 * span;
	}
}

/* Points of a line per pixel column past which it is decimated. */
#define DECIMATE_PER_COLUMN 4

/* Draws the m points of a finite run as a line: as they are when there are
 * few, else decimated to at most four points per column of the panel's
 * width (the first, the lowest, the highest and the last of the column, in
 * their order), which keeps every peak and every edge (a 1 ms ramp of a 3 s
 * firing) while the file stays small. */
static void draw_run(PLFLT *x, PLFLT *y, size_t m, double x0, double x1,
		     int columns)
{
	size_t cap = (size_t)columns * DECIMATE_PER_COLUMN;
	if (m <= cap || !(x1 > x0) || columns < 1) {
		plline((PLINT)m, x, y);
		return;
	}
	size_t out = 0, i = 0;
	while (i < m) {
		long col = (long)floor((x[i] - x0) / (x1 - x0) * columns);
		size_t j = i, lo = i, hi = i;
		while (j + 1 < m && (long)floor((x[j + 1] - x0) / (x1 - x0) * columns) == col) {
			j++;
			if (y[j] < y[lo])
				lo = j;
			if (y[j] > y[hi])
				hi = j;
		}
		size_t keep[4] = { i, lo < hi ? lo : hi, lo < hi ? hi : lo, j };
		for (int k = 0; k < 4; k++) {
			if (k && keep[k] == keep[k - 1])
				continue;
			x[out] = x[keep[k]]; /* out <= keep[k]: in place */
			y[out++] = y[keep[k]];
		}
		i = j + 1;
	}
	plline((PLINT)out, x, y);
}

/* Draws the finite runs of s (PLplot draws no gaps itself); lines with
 * more points than the panel has columns are decimated (draw_run). */
static void draw_series(const plot_panel *p, const plot_series *s, int color,
			double x0, double x1, int columns)
{
	PLFLT *x = malloc(sizeof(PLFLT) * (s->n ? s->n : 1));
	PLFLT *y = malloc(sizeof(PLFLT) * (s->n ? s->n : 1));
	if (!x || !y) {
		free(x);
		free(y);
		return;
	}
	plcol0(color);
	pllsty(s->style == PLOT_DASHED ? 2 : 1);
	size_t m = 0;
	for (size_t i = 0; i <= s->n; i++) {
		double xv = i < s->n ? axis_value(s->x[i * s->stride], p->xlog) : NAN;
		double yv = i < s->n ? axis_value(s->y[i * s->stride], p->ylog) : NAN;
		if (isfinite(xv) && isfinite(yv)) {
			x[m] = xv;
			y[m++] = yv;
			continue;
		}
		if (is_marker(s->style) && m)
			plpoin((PLINT)m, x, y, marker_code(s->style));
		else if (m > 1)
			draw_run(x, y, m, x0, x1, columns);
		m = 0;
	}
	pllsty(1);
	free(x);
	free(y);
}

/* How much of the panel's drawing falls in each corner (0 top right, 1
 * top left, 2 bottom right, 3 bottom left: the right or left 45 % and the
 * top or bottom 40 % of the box): a line counts by its length there (each
 * segment walked in steps of 1/200 of the box), so that a densely sampled
 * curve weighs no more than a sparse one of the same length and a straight
 * reference line through a corner counts too; a marker and a label by the
 * room they take. */
/* The places of a legend inside the box: the four corners (0 top right,
 * 1 top left, 2 bottom right, 3 bottom left), then the middle of the
 * right and of the left side (4, 5); LEGEND_OUTSIDE is outside it, on the
 * right. */
enum { LEGEND_PLACES = 6, LEGEND_OUTSIDE = 6 };

/* Whether (u, v) (0 ... 1 across the box) is under a legend of lw x lh
 * (fractions of the box) at place c. */
static bool in_corner(double u, double v, double lw, double lh, int c)
{
	bool x = c % 2 ? u < lw : u > 1 - lw;
	bool y = c < 2 ? v > 1 - lh : c < 4 ? v < lh : fabs(v - 0.5) < 0.5 * lh;
	return x && y;
}

/* The part [*ta, *tb] of the segment (u, v) + t (du, dv), 0 <= t <= 1,
 * inside the unit box; false when none is (Liang-Barsky). */
static bool clip_unit(double u, double v, double du, double dv, double *ta,
		      double *tb)
{
	const double p[4] = { -du, du, -dv, dv }, q[4] = { u, 1 - u, v, 1 - v };
	for (int k = 0; k < 4; k++) {
		if (p[k] == 0) {
			if (q[k] < 0)
				return false;
			continue;
		}
		double t = q[k] / p[k];
		if (p[k] < 0)
			*ta = fmax(*ta, t);
		else
			*tb = fmin(*tb, t);
	}
	return *ta <= *tb;
}

static void corner_counts(const plot_panel *p, double x0, double x1, double y0,
			  double y1, double lw, double lh, double count[LEGEND_PLACES])
{
	for (int c = 0; c < LEGEND_PLACES; c++)
		count[c] = 0;
	enum { STEPS = 200 };
	for (int k = 0; k < p->n; k++) {
		const plot_series *s = &p->s[k];
		double pu = NAN, pv = NAN;
		for (size_t i = 0; i < s->n; i++) {
			double x = axis_value(s->x[i * s->stride], p->xlog);
			double y = axis_value(s->y[i * s->stride], p->ylog);
			if (!isfinite(x) || !isfinite(y)) {
				pu = pv = NAN;
				continue;
			}
			double u = (x - x0) / (x1 - x0), v = (y - y0) / (y1 - y0);
			/* the segment from the last point, clipped to the box first
			   (Liang-Barsky), so that one from far outside is walked
			   where it is seen */
			double ta = 0, tb = 1, du = u - pu, dv = v - pv;
			bool line = !is_marker(s->style) && isfinite(pu);
			if (line && !clip_unit(pu, pv, du, dv, &ta, &tb))
				ta = 1, tb = 0;
			int m = !line ? 1 : tb > ta
				? (int)fmin(4 * STEPS, ceil((tb - ta) * hypot(du, dv) * STEPS)) : 0;
			for (int j = 1; j <= m; j++) {
				double a = ta + (tb - ta) * (double)j / m;
				double uu = pu + a * du, vv = pv + a * dv;
				if (!line)
					uu = u, vv = v;
				if (uu < 0 || uu > 1 || vv < 0 || vv > 1)
					continue;
				double wgt = is_marker(s->style) ? 4 : 1;
				for (int c = 0; c < LEGEND_PLACES; c++)
					count[c] += wgt * in_corner(uu, vv, lw, lh, c);
			}
			pu = u, pv = v;
		}
	}
	for (int i = 0; i < p->n_labels; i++) {
		double u = (axis_value(p->labels[i].x, p->xlog) - x0) / (x1 - x0);
		double v = (axis_value(p->labels[i].y, p->ylog) - y0) / (y1 - y0);
		if (!(u >= 0 && u <= 1 && v >= 0 && v <= 1))
			continue;
		for (int c = 0; c < LEGEND_PLACES; c++) /* a label's text runs right */
			count[c] += 20 * (in_corner(u, v, lw, lh, c) ||
					  in_corner(u + 0.1, v, lw, lh, c));
	}
}

/* The current viewport in normalised subpage coordinates (what plvpor
 * takes; plgvpd gives the page's) into v[4], and its size in mm. */
static void viewport_sub(double v[4], double *wmm, double *hmm)
{
	PLFLT d[4], s[4], mm[4], wx0, wx1, wy0, wy1;
	plgvpd(&d[0], &d[1], &d[2], &d[3]);
	plgvpw(&wx0, &wx1, &wy0, &wy1);
	plvpor(0, 1, 0, 1);
	plgvpd(&s[0], &s[1], &s[2], &s[3]);
	plgspa(&mm[0], &mm[1], &mm[2], &mm[3]);
	v[0] = (d[0] - s[0]) / (s[1] - s[0]), v[1] = (d[1] - s[0]) / (s[1] - s[0]);
	v[2] = (d[2] - s[2]) / (s[3] - s[2]), v[3] = (d[3] - s[2]) / (s[3] - s[2]);
	plvpor(v[0], v[1], v[2], v[3]);
	plwind(wx0, wx1, wy0, wy1);
	*wmm = (v[1] - v[0]) * (mm[1] - mm[0]);
	*hmm = (v[3] - v[2]) * (mm[3] - mm[2]);
}

/* The legend's size as fractions of the box (after plenv): its entries'
 * lines of text, its longest text and the line sample, in the current
 * character height, against the viewport's size in mm. */
static void legend_size(const plot_panel *p, double *lw, double *lh)
{
	int n = 0;
	size_t chars = 0;
	for (int k = 0; k < p->n; k++)
		if (p->s[k].label) {
			n++;
			chars = strlen(p->s[k].label) > chars ? strlen(p->s[k].label) : chars;
		}
	PLFLT ch_def, ch;
	double v[4], wmm, hmm;
	plgchr(&ch_def, &ch);
	viewport_sub(v, &wmm, &hmm);
	if (!(wmm > 0) || !(hmm > 0)) {
		*lw = 0.45, *lh = 0.4;
		return;
	}
	/* pllegend's: a line sample of 0.08 of the box, then the text after
	   an offset; 0.67 of the character height a character, measured on
	   its SVG boxes (a 49-character entry 0.57 of a 768-point box) */
	*lw = fmin(0.9, 0.08 + (3.0 + 0.67 * (double)chars) * ch / wmm + 0.02);
	*lh = fmin(0.9, (1.15 * ch * n + 1.2 * ch) / hmm + 0.05);
}

/* The place with the least drawn under the legend's box there
 * (corner_counts; a corner before a side's middle when they tie), or, when
 * outside is allowed and each has more than LEGEND_BUSY under it,
 * LEGEND_OUTSIDE (draw_figure makes room there). */
#define LEGEND_BUSY 3.0
#define LEGEND_MAX_ROOM 0.5 /* of the box's width, for a legend outside it */
static int emptiest_corner(const plot_panel *p, double x0, double x1,
			   double y0, double y1, bool outside)
{
	double count[LEGEND_PLACES], lw, lh;
	legend_size(p, &lw, &lh);
	corner_counts(p, x0, x1, y0, y1, lw, lh, count);
	int best = 0;
	for (int c = 1; c < LEGEND_PLACES; c++)
		if (count[c] < count[best])
			best = c;
	return outside && count[best] > LEGEND_BUSY ? LEGEND_OUTSIDE : best;
}

/* The cmap0 index of series k: its own colour, or by its place. */
static int series_color(const plot_panel *p, int k)
{
	int c = p->s[k].color;
	return 2 + (c >= 1 && c <= 8 ? c - 1 : k % 8);
}

/* The legend at place corner (emptiest_corner). */
static void draw_legend(const plot_panel *p, int corner)
{
	PLINT opt[PLOT_MAX_SERIES], colors[PLOT_MAX_SERIES], styles[PLOT_MAX_SERIES];
	PLINT sym_n[PLOT_MAX_SERIES];
	PLFLT widths[PLOT_MAX_SERIES], sym_scale[PLOT_MAX_SERIES];
	const char *text[PLOT_MAX_SERIES], *sym[PLOT_MAX_SERIES];
	int n = 0;
	for (int k = 0; k < p->n; k++) {
		if (!p->s[k].label)
			continue;
		opt[n] = is_marker(p->s[k].style) ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
		colors[n] = series_color(p, k);
		styles[n] = p->s[k].style == PLOT_DASHED ? 2 : 1;
		widths[n] = 1;
		sym_n[n] = 1;
		sym_scale[n] = p->s[k].style == PLOT_POINTS ? 1.6 : 1;
		sym[n] = marker_glyph(p->s[k].style);
		text[n++] = p->s[k].label;
	}
	if (!n)
		return;
	PLFLT w, h;
	plcol0(1);
	pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
		 corner == LEGEND_OUTSIDE ? PL_POSITION_RIGHT | PL_POSITION_OUTSIDE
		 : (corner < 2 ? PL_POSITION_TOP : corner < 4 ? PL_POSITION_BOTTOM : 0) |
		   (corner % 2 ? PL_POSITION_LEFT : PL_POSITION_RIGHT) | PL_POSITION_INSIDE,
		 corner == LEGEND_OUTSIDE ? 0.015 : 0.01,
		 corner == LEGEND_OUTSIDE || corner >= 4 ? 0 : 0.02,
		 0.08, 0, 1, 1, 0, 0, n, opt, 0.8, 0.7, 1.6, 0, colors, text, NULL,
		 NULL, NULL, NULL, colors, styles, widths, colors, sym_scale, sym_n, sym);
}

/* Each label a small dot with its text to the right of it. */
static void draw_labels(const plot_panel *p, double x0, double x1)
{
	if (!p->n_labels)
		return;
	PLFLT ch_def, ch_cur;
	plgchr(&ch_def, &ch_cur);
	plschr(0, ch_cur / ch_def * 0.8);
	plcol0(1);
	for (int i = 0; i < p->n_labels; i++) {
		const plot_label *l = &p->labels[i];
		PLFLT x = axis_value(l->x, p->xlog), y = axis_value(l->y, p->ylog);
		if (!isfinite(x) || !isfinite(y))
			continue;
		plpoin(1, &x, &y, 1);
		char t[72];
		bool right = x > x0 + 0.75 * (x1 - x0); /* text to the left of the dot */
		snprintf(t, sizeof t, right ? "%s " : " %s", l->text);
		plptex(x, y, 1, 0, right ? 1 : 0, t);
	}
	plschr(0, ch_cur / ch_def);
}

/* The viewport and window of a panel over *x0 ... *x1, *y0 ... *y1 in
 * the standard viewport (plenv's), narrowed by room (a fraction of its
 * width) on the right for an outside legend; equal: one unit as long on
 * both axes, the shorter range widened to fill the box, bias of the room
 * added below (or left of) it and the rest above (the caller's ranges are
 * what must show). */
static void panel_box(const plot_panel *p, double *x0, double *x1, double *y0,
		      double *y1, double room, double bias)
{
	plvsta();
	plwind(0, 1, 0, 1);
	double v[4], wmm, hmm;
	viewport_sub(v, &wmm, &hmm);
	double vx0 = v[0], vx1 = v[1] - room * (v[1] - v[0]), vy0 = v[2], vy1 = v[3];
	wmm *= 1 - room;
	if (p->equal) {
		double dx = *x1 - *x0, dy = *y1 - *y0;
		if (dx / wmm < dy / hmm) {
			double extra = dy / hmm * wmm - dx;
			*x0 -= bias * extra, *x1 += (1 - bias) * extra;
		} else {
			double extra = dx / wmm * hmm - dy;
			*y0 -= bias * extra, *y1 += (1 - bias) * extra;
		}
	}
	plvpor(vx0, vx1, vy0, vy1);
	plwind(*x0, *x1, *y0, *y1);
}

static void draw_title_lines(const char *title, double ch, double sx0, double sx1);

/* The title over the first panel, in two lines (split at the last ", "
 * or ": " that fits) when it is wider than the page. */
static void draw_title(const char *title)
{
	PLFLT ch_def, ch, sx0, sx1, sy0, sy1, wx0, wx1, wy0, wy1;
	double v[4], wmm, hmm;
	plgchr(&ch_def, &ch);
	plgspa(&sx0, &sx1, &sy0, &sy1);
	viewport_sub(v, &wmm, &hmm);
	plgvpw(&wx0, &wx1, &wy0, &wy1);
	plvpor(0.05, 0.95, v[2], v[3]); /* centred on the page, not the box */
	plwind(0, 1, 0, 1);
	draw_title_lines(title, ch, sx0, sx1);
	plvpor(v[0], v[1], v[2], v[3]);
	plwind(wx0, wx1, wy0, wy1);
}

static void draw_title_lines(const char *title, double ch, double sx0, double sx1)
{
	size_t fit = (size_t)(0.92 * (sx1 - sx0) / (0.6 * ch * 1.2));
	size_t len = strlen(title);
	if (len <= fit) {
		plmtex("t", 2.0, 0.5, 0.5, title);
		return;
	}
	size_t cut = 0;
	for (size_t i = 1; i + 1 < len && i <= fit; i++)
		if ((title[i] == ',' || title[i] == ':') && title[i + 1] == ' ')
			cut = i + 1;
	if (!cut)
		cut = fit < len ? fit : len;
	char a[1024], b[1024];
	snprintf(a, sizeof a, "%.*s", (int)cut, title);
	snprintf(b, sizeof b, "%s", title + cut + (title[cut] == ' '));
	plmtex("t", 3.3, 0.5, 0.5, a);
	plmtex("t", 1.7, 0.5, 0.5, b);
}

/* The ranges of panel p: its own, else the data's, padded. */
static void panel_ranges(const plot_panel *p, double r[4])
{
	range(p, 0, &r[0], &r[1]);
	range(p, 1, &r[2], &r[3]);
	if (p->ymin < p->ymax)
		r[2] = axis_value(p->ymin, p->ylog), r[3] = axis_value(p->ymax, p->ylog);
	if (p->xmin < p->xmax)
		r[0] = axis_value(p->xmin, p->xlog), r[1] = axis_value(p->xmax, p->xlog);
}

static void draw_figure(const plot_figure *fig, int columns)
{
	/* first where each legend goes: where one would hide part of every
	   corner of its box, every box is narrowed alike (their w axes stay
	   aligned) and that legend goes outside, on the right */
	int corner[PLOT_MAX_PANELS];
	double room = 0, bias[PLOT_MAX_PANELS];
	static const double biases[3] = { 0.5, 0.1, 0.9 }; /* centred, then the
							      room on one side */
	for (int i = 0; i < fig->n; i++) {
		const plot_panel *p = &fig->p[i];
		double r[4];
		pladv(i + 1);
		for (int b = 0; b < (p->equal ? 3 : 1); b++) {
			panel_ranges(p, r);
			bias[i] = biases[b];
			panel_box(p, &r[0], &r[1], &r[2], &r[3], 0, bias[i]);
			corner[i] = emptiest_corner(p, r[0], r[1], r[2], r[3], true);
			if (corner[i] != LEGEND_OUTSIDE)
				break;
		}
		if (corner[i] == LEGEND_OUTSIDE) {
			double lw, lh;
			legend_size(p, &lw, &lh);
			if (lw + 0.02 > LEGEND_MAX_ROOM) {
				/* a legend that wide would crush the box: inside, where
				   the least is under it */
				panel_ranges(p, r);
				panel_box(p, &r[0], &r[1], &r[2], &r[3], 0, bias[i]);
				corner[i] = emptiest_corner(p, r[0], r[1], r[2], r[3], false);
				continue;
			}
			bias[i] = 0.5;
			room = fmax(room, lw + 0.02);
		}
	}
	for (int i = 0; i < fig->n; i++) {
		const plot_panel *p = &fig->p[i];
		double r[4];
		panel_ranges(p, r);
		plcol0(1);
		pladv(i + 1);
		panel_box(p, &r[0], &r[1], &r[2], &r[3], room, bias[i]);
		if (corner[i] != LEGEND_OUTSIDE && room > 0) /* inside a narrower box */
			corner[i] = emptiest_corner(p, r[0], r[1], r[2], r[3], false);
		plbox(p->xlog ? "bclnst" : "bcnst", 0, 0, p->ylog ? "bclnstv" : "bcnstv", 0, 0);
		pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "", "");
		if (i == 0 && fig->title)
			draw_title(fig->title);
		for (int k = 0; k < p->n; k++)
			draw_series(p, &p->s[k], series_color(p, k), r[0], r[1], columns);
		draw_labels(p, r[0], r[1]);
		draw_legend(p, corner[i]);
	}
}

/* ---- the page and the file ------------------------------------------ */

static bool have_device(const char *dev)
{
	const char *menu_a[128], *names_a[128];
	const char **menu = menu_a, **names = names_a;
	int n = 128;
	plgDevs(&menu, &names, &n);
	for (int i = 0; i < n; i++)
		if (!strcmp(names[i], dev))
			return true;
	return false;
}

static void paper_colours(void)
{
	static const PLINT r[] = { 255, 0, 31, 214, 44, 148, 255, 23, 127, 140 };
	static const PLINT g[] = { 255, 0, 119, 39, 160, 103, 127, 190, 127, 86 };
	static const PLINT b[] = { 255, 0, 180, 40, 44, 189, 14, 207, 127, 75 };
	plscmap0(r, g, b, 10);
}

static int fail(char *msg, size_t n, const char *path, const char *why)
{
	snprintf(msg, n, "%s: cannot write the plot: %s", path, why);
	return -1;
}

/* What plot.c checks before it calls in (module.h). */
extern const fs_module_tag fs_module_interface;
const fs_module_tag fs_module_interface = PLOT_MODULE_TAG;

/* The module's one entry (plot.c's plot_write resolves it): fig drawn
 * by PLplot's device dev into the scratch file path (PLplot opens it by
 * name); plot.c then puts the bytes in place through the safe write. */
int fs_plot_render(const plot_figure *fig, const char *path, const char *dev,
		   char *msg, size_t n);

int fs_plot_render(const plot_figure *fig, const char *path, const char *dev,
		   char *msg, size_t n)
{
	if (!have_device(dev))
		return fail(msg, n, path, "this PLplot has no driver for it (install "
			    "plplot-driver-cairo for .png and .pdf)");
	plsstrm(0);
	plsdev(dev);
	plsfnam(path);
	plspage(0, 0, fig->width > 0 ? fig->width : DEFAULT_W,
		fig->height > 0 ? fig->height : DEFAULT_H, 0, 0);
	paper_colours();
	plssub(1, fig->n > 0 ? fig->n : 1);
	plinit();
	plschr(0, (fig->n > 2 ? 0.75 : 0.9) * (fig->font_scale > 0 ? fig->font_scale : 1));
	draw_figure(fig, fig->width > 0 ? fig->width : DEFAULT_W);
	plend();
	return 0;
}
