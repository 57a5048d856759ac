/*
 * plot.h - figures for reports, drawn with PLplot (Debian libplplot-dev):
 * one or more panels stacked over a shared page, each with axes, axis
 * labels with units, linear or log scales and a legend, the figure titled
 * with the preset's name.  The file's extension picks the format: .svg
 * (PLplot's svg driver: text stays <text> elements), .png and .pdf (the
 * cairo drivers).  The CLI's --plot and the TUI's plot key share it.
 *
 * The file reaches its target through the one safe write (safefile.h), so
 * a failed plot never leaves half a file.
 */
#ifndef FS_PLOT_H
#define FS_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#define PLOT_MAX_SERIES 8
#define PLOT_MAX_PANELS 6
#define PLOT_MAX_LABELS 24

/* A line, a dashed line, or markers at the points: filled dots, crosses
 * (poles, as MATLAB's pzmap and rlocus draw them) or open circles (zeros). */
typedef enum { PLOT_LINE = 0, PLOT_DASHED, PLOT_POINTS, PLOT_CROSSES,
	       PLOT_CIRCLES } plot_style;

/* n points (x[i * stride], y[i * stride]); non-finite points are skipped. */
typedef struct {
	const char *label; /* legend entry (NULL: none)                       */
	const double *x, *y;
	size_t n, stride;  /* stride 0 means 1                                */
	plot_style style;
	int color;         /* 0: by its place in the panel; 1 ... 8: the
			      colour of the series at that place (an
			      arrowhead in its curve's colour)        */
} plot_series;

/* A text at a data point (a frequency on a locus), drawn beside a dot. */
typedef struct {
	double x, y;
	char text[64];
} plot_label;

typedef struct {
	const char *xlabel, *ylabel; /* with units, e.g. "t [s]", "x0 [in]" */
	bool xlog, ylog;             /* log10 axes (points <= 0 skipped)     */
	plot_series s[PLOT_MAX_SERIES];
	int n;
	plot_label labels[PLOT_MAX_LABELS];
	int n_labels;
	double ymin, ymax;           /* ymin < ymax: the y axis's range, in
					data units (the curves clipped to
					it); else the data's                */
	double xmin, xmax;           /* the same for the x axis             */
	bool equal;                  /* one unit is as long on both axes (a
					Nyquist plot, a pole map)           */
} plot_panel;

typedef struct {
	const char *title;   /* over the first panel                         */
	int width, height;   /* page size, pixels (points for SVG/PDF); 0: 900x700 */
	double font_scale;   /* every text's size times this (0: 1)          */
	plot_panel p[PLOT_MAX_PANELS];
	int n;
} plot_figure;

/* The format of path's extension: "svg", "pngcairo" or "pdfcairo" (the
 * PLplot device), or NULL when it is none of .svg, .png, .pdf. */
const char *plot_device(const char *path);

/* Draws fig into path.  Returns 0, or -1 with a one-line reason in msg
 * (naming path); the target is then unchanged. */
int plot_write(const plot_figure *fig, const char *path, char *msg, size_t n);

/* The interface of the module fs-plot.so (plot_render.c): its version,
 * to be raised when plot_figure or the render call change. */
#define PLOT_MODULE_ABI 4 /* 2: it draws into a scratch file; 3: labels,
			     font_scale; 4: x range, equal axes, markers */
#define PLOT_MODULE_TAG {PLOT_MODULE_ABI, (unsigned)sizeof(plot_figure), \
			 (unsigned)sizeof(plot_series)}

/* Adds a series to panel p (ignored past PLOT_MAX_SERIES). */
void plot_add(plot_panel *p, const char *label, const double *x,
	      const double *y, size_t n, size_t stride, plot_style style);

/* Adds a text label at (x, y) of panel p (ignored past PLOT_MAX_LABELS). */
void plot_add_label(plot_panel *p, double x, double y, const char *text);

#endif
