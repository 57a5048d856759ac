/*
 * plot.c - figures (plot.h): the figure's description and the choice of
 * format here; the drawing is PLplot's, in the module fs-plot.so
 * (plot_render.c), loaded by the first plot_write of the process.
 */
#include "plot.h"
#include "module.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

const char *plot_device(const char *path)
{
	const char *dot = strrchr(path, '.');
	if (!dot)
		return NULL;
	if (!strcasecmp(dot, ".svg"))
		return "svg";
	if (!strcasecmp(dot, ".png"))
		return "pngcairo";
	if (!strcasecmp(dot, ".pdf"))
		return "pdfcairo";
	return NULL;
}

void plot_add(plot_panel *p, const char *label, const double *x,
	      const double *y, size_t n, size_t stride, plot_style style)
{
	if (p->n >= PLOT_MAX_SERIES)
		return;
	p->s[p->n++] = (plot_series){ label, x, y, n, stride ? stride : 1, style };
}

typedef int (*render_fn)(const plot_figure *, const char *, const char *,
			 char *, size_t);

int plot_write(const plot_figure *fig, const char *path, char *msg, size_t n)
{
	static render_fn render;
	const char *dev = plot_device(path);
	if (!dev) {
		snprintf(msg, n, "%s: cannot write the plot: give a .svg, .png or "
			 ".pdf file name", path);
		return -1;
	}
	if (!render) {
		char why[1024];
		static const fs_module_tag want = PLOT_MODULE_TAG;
		void *p = fs_module_symbol("fs-plot.so", RTLD_NOW | RTLD_LOCAL, &want,
					   "fs_plot_render", why, sizeof why);
		if (!p) {
			snprintf(msg, n, "%s: cannot write the plot: %s", path, why);
			return -1;
		}
		/* POSIX: a data pointer from dlsym converts to a function's */
		memcpy(&render, &p, sizeof render);
	}
	return render(fig, path, dev, msg, n);
}
