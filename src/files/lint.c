/*
 * lint.c - thrust-curve lint (lint.h): the findings of curvefile.c's
 * parser, which keeps going after a problem, so that one run lists them
 * all.  The loader (thrust.c) reads files with the same parser and stops
 * at the first error, so the two can never disagree on what a file says.
 */
#include "files/lint.h"

#include <stdio.h>

#include <stdlib.h>
#include <string.h>

#include "files/curvefile.h"

fs_status fs_lint_file(const char *path, fs_lint_report *r, fs_error *err)
{
	memset(r, 0, sizeof *r);
	fs_format fmt;
	fs_status st = fs_format_require(path, 0, "thrust file", &fmt, err);
	if (st)
		return st;
	fs_curvefile *cf = malloc(sizeof *cf);
	if (!cf)
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	st = fs_curvefile_read(path, fmt, cf, err);
	if (!st) {
		for (size_t i = 0; i < cf->n_findings && r->n < FS_LINT_MAX; i++) {
			const fs_curve_finding *f = &cf->finding[i];
			fs_lint_finding *o = &r->f[r->n++];
			o->line = (int)f->line;
			o->col = f->col;
			o->error = f->error;
			snprintf(o->msg, sizeof o->msg, "%s", f->msg);
		}
		r->errors = cf->errors;
		r->warnings = cf->warnings;
		const fs_format_info *fi = fs_format_get(fmt);
		r->motors = fi && fi->named_motors ? cf->n_motors : 0;
	}
	fs_curvefile_clear(cf);
	free(cf);
	return st;
}
