/*
 * plot_render.c - the PLplot half of plot.h, built as the module
 * fs-plot.so (module.h) so that only a command that draws loads PLplot:
 * one subpage a panel, plenv for the axes (log10 axes take log10 data, as
 * PLplot wants), pllab for the axis labels and the title, pllegend for the
 * legend, and a cmap0 made for paper (white page, black axes, eight
 * distinct series colours), drawn into a scratch file that plot.c puts in
 * place through the one safe write (safefile.h).
 */
#include "plot.h"
#include "module.h"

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

static bool has_points(const plot_panel *p)
{
	for (int k = 0; k < p->n; k++)
		if (p->s[k].style == PLOT_POINTS)
			return true;
	return false;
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
		if (s->style == PLOT_POINTS && m)
			plpoin((PLINT)m, x, y, 17);
		else if (m > 1)
			draw_run(x, y, m, x0, x1, columns);
		m = 0;
	}
	pllsty(1);
	free(x);
	free(y);
}

/* The corner of the plot (0 top right, 1 top left, 2 bottom right, 3
 * bottom left) with the fewest data points in its third of each axis: the
 * legend goes there, where it hides the least of the curves. */
static int emptiest_corner(const plot_panel *p, double x0, double x1,
			   double y0, double y1)
{
	size_t count[4] = {0, 0, 0, 0};
	for (int k = 0; k < p->n; k++) {
		const plot_series *s = &p->s[k];
		for (size_t i = 0; i < s->n; i++) {
			double x = axis_value(s->x[i * s->stride], p->xlog);
			double y = axis_value(s->y[i * s->stride], p->ylog);
			if (!isfinite(x) || !isfinite(y))
				continue;
			double u = (x - x0) / (x1 - x0), v = (y - y0) / (y1 - y0);
			bool right = u > 0.55, left = u < 0.45, top = v > 0.6, bottom = v < 0.4;
			count[0] += right && top;
			count[1] += left && top;
			count[2] += right && bottom;
			count[3] += left && bottom;
		}
	}
	int best = 0;
	for (int c = 1; c < 4; c++)
		if (count[c] < count[best])
			best = c;
	return best;
}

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
		opt[n] = p->s[k].style == PLOT_POINTS ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
		colors[n] = 2 + k % 8;
		styles[n] = p->s[k].style == PLOT_DASHED ? 2 : 1;
		widths[n] = 1;
		sym_n[n] = 1;
		sym_scale[n] = 1;
		sym[n] = "#(728)";
		text[n++] = p->s[k].label;
	}
	if (!n)
		return;
	PLFLT w, h;
	plcol0(1);
	pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
		 (corner < 2 ? PL_POSITION_TOP : PL_POSITION_BOTTOM) |
		 (corner % 2 ? PL_POSITION_LEFT : PL_POSITION_RIGHT) | PL_POSITION_INSIDE,
		 0.01, 0.02,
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
		char t[40];
		bool right = x > x0 + 0.75 * (x1 - x0); /* text to the left of the dot */
		snprintf(t, sizeof t, right ? "%s " : " %s", l->text);
		plptex(x, y, 1, 0, right ? 1 : 0, t);
	}
	plschr(0, ch_cur / ch_def);
}

static void draw_figure(const plot_figure *fig, int columns)
{
	for (int i = 0; i < fig->n; i++) {
		const plot_panel *p = &fig->p[i];
		double x0, x1, y0, y1;
		range(p, 0, &x0, &x1);
		range(p, 1, &y0, &y1);
		if (p->ymin < p->ymax)
			y0 = p->ymin, y1 = p->ymax;
		plcol0(1);
		plenv(x0, x1, y0, y1, 0, (p->xlog ? 10 : 0) + (p->ylog ? 20 : 0));
		pllab(p->xlabel ? p->xlabel : "", p->ylabel ? p->ylabel : "",
		      i == 0 && fig->title ? fig->title : "");
		for (int k = 0; k < p->n; k++)
			draw_series(p, &p->s[k], 2 + k % 8, x0, x1, columns);
		draw_labels(p, x0, x1);
		draw_legend(p, emptiest_corner(p, x0, x1, y0, y1));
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
