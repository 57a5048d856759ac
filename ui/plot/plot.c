/*
 * plot.c - figures (plot.h): the figure's description and the choice of
 * format here; the drawing is PLplot's, in the module fs-plot.so
 * (plot_render.c), loaded by the first plot_write of the process.  PLplot
 * opens its output by name, so it draws into a scratch file and the bytes
 * reach the target through the one safe write (safefile.h).
 */
#include "plot/plot.h"
#include "module/module.h"
#include "base/safefile.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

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
	p->s[p->n++] = (plot_series){ label, x, y, n, stride ? stride : 1, style, 0 };
}

void plot_add_label(plot_panel *p, double x, double y, const char *text)
{
	if (p->n_labels >= PLOT_MAX_LABELS)
		return;
	plot_label *l = &p->labels[p->n_labels++];
	l->x = x;
	l->y = y;
	snprintf(l->text, sizeof l->text, "%s", text);
}

typedef int (*render_fn)(const plot_figure *, const char *, const char *,
			 char *, size_t);

/* The whole of a (binary) file into a malloc'd *data of *len bytes; -1
 * on a failed open, read or allocation. */
static int slurp(const char *path, char **data, size_t *len)
{
	*data = NULL;
	*len = 0;
	FILE *f = fopen(path, "rb");
	if (!f)
		return -1;
	size_t cap = 0;
	int rc = 0;
	for (;;) {
		if (*len == cap) {
			char *p = realloc(*data, cap = cap ? 2 * cap : 1 << 16);
			if (!p) {
				rc = -1;
				break;
			}
			*data = p;
		}
		size_t got = fread(*data + *len, 1, cap - *len, f);
		*len += got;
		if (got == 0)
			break;
	}
	if (ferror(f))
		rc = -1;
	fclose(f);
	return rc;
}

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
	const char *dir = getenv("TMPDIR");
	char tmp[4096];
	snprintf(tmp, sizeof tmp, "%s/flightstand-plot.XXXXXX", dir && *dir ? dir : "/tmp");
	int fd = mkstemp(tmp);
	if (fd < 0) {
		snprintf(msg, n, "%s: cannot write the plot: no scratch file in %s", path,
			 dir && *dir ? dir : "/tmp");
		return -1;
	}
	close(fd);
	int rc = render(fig, tmp, dev, msg, n);
	if (!rc) {
		char *data = NULL;
		size_t len = 0;
		fs_error err;
		fs_error_clear(&err);
		fs_status s = slurp(tmp, &data, &len)
			? fs_error_set(&err, FS_ERR_IO, "%s: cannot write: cannot read "
				       "PLplot's output", path) : FS_OK;
		if (!s && len == 0)
			s = fs_error_set(&err, FS_ERR_IO, "%s: cannot write: PLplot wrote "
					 "nothing", path);
		if (!s)
			s = fs_safefile_write(path, data, len, &err);
		if (s) {
			/* "PATH: cannot write: REASON" as the plot's message */
			const char *why = strstr(err.msg, ": cannot write: ");
			snprintf(msg, n, "%s: cannot write the plot: %s", path,
				 why ? why + 16 : err.msg);
			rc = -1;
		}
		free(data);
	}
	unlink(tmp);
	return rc;
}
