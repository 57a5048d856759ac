/*
 * lint.h - thrust-curve lint: every problem a real RASP .eng or CSV file has
 * (header fields, duplicate or decreasing times, missing zero end,
 * propellant mass above total mass, negative thrust, unreadable numbers),
 * each with its line, where the loader (thrust.h) stops at the first.  Both
 * read the file with the one parser of curvefile.h.  The curve's figures
 * (total impulse, burn time, peak) are thrust.h's.
 */
#ifndef FS_LINT_H
#define FS_LINT_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"

#define FS_LINT_MAX 256

typedef struct {
	int line;               /* 1-based; 0 for the whole file          */
	int col;                /* 1-based; 0 for the whole line          */
	bool error;             /* false: a warning                       */
	char msg[200];
} fs_lint_finding;

typedef struct {
	size_t n;
	fs_lint_finding f[FS_LINT_MAX];
	int motors;             /* RASP: motors in the file               */
	int errors, warnings;
} fs_lint_report;

/* Lints path (CSV or .eng by extension, format.h; another extension is
 * FS_ERR_INPUT).  FS_ERR_IO if unreadable; otherwise FS_OK with the
 * findings in out (which may hold errors). */
fs_status fs_lint_file(const char *path, fs_lint_report *out /* OUT */,
		       fs_error *err);

#endif
