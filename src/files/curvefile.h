/*
 * curvefile.h - the one parser of thrust-curve files, shared by the loader
 * (thrust.c, which stops at the first error) and the lint (lint.c, which
 * lists them all): CSV tables of "time,thrust" rows (optional header line
 * that may declare units, '#' comments, ',' ';' or blank separators) and
 * RASP .eng files (';' comments, 7-field motor header "name diameter_mm
 * length_mm delays prop_mass_kg total_mass_kg manufacturer", "time thrust"
 * points in s and N with an implicit (0, 0) start and a zero-thrust last
 * point, several motors per file).
 *
 * The parser keeps going after a problem: every problem is a finding with
 * its line and column, and only the points that passed every check are
 * kept, in the file's own units.
 */
#ifndef FS_CURVEFILE_H
#define FS_CURVEFILE_H

#include <stdbool.h>
#include <stddef.h>

#include "files/format.h"
#include "base/status.h"

#define FS_PATH_MAX 1024 /* a file name                                   */
#define FS_NAME_MAX 64   /* a motor's, mass's or metric's name            */

#define FS_CURVE_MAX_FINDINGS 256
#define FS_CURVE_UNIT_MAX 16

/* Header of a RASP .eng motor (units as in the file: mm, kg, N, s). */
typedef struct {
	char name[FS_NAME_MAX];
	double diameter_mm, length_mm;
	char delays[FS_NAME_MAX];
	double prop_mass_kg, total_mass_kg;
	char manufacturer[FS_NAME_MAX];
} fs_eng_info;

typedef struct {
	long line;       /* 1-based; 0 for the whole file              */
	int col;         /* 1-based; 0 when the whole line             */
	bool error;      /* false: a warning                           */
	char msg[200];
} fs_curve_finding;

typedef struct {
	fs_eng_info info;   /* .eng header (zero for CSV)                 */
	bool header_ok;     /* .eng: all 7 fields parsed and consistent   */
	long header_line, last_line;
	size_t n, cap;
	double *t, *f;      /* points in the file's units (s, N for .eng) */
} fs_curve_motor;

typedef struct {
	fs_format format;
	int n_motors, cap_motors;
	fs_curve_motor *motor;       /* CSV: exactly one, unnamed           */
	/* CSV header's declared units ("" when it declares none)          */
	char time_unit[FS_CURVE_UNIT_MAX], thrust_unit[FS_CURVE_UNIT_MAX];
	long header_line;            /* CSV header line, 0 when none        */
	size_t n_findings;           /* kept, at most FS_CURVE_MAX_FINDINGS */
	fs_curve_finding finding[FS_CURVE_MAX_FINDINGS];
	int errors, warnings;        /* all of them, kept or not            */
	long lines;
} fs_curvefile;

/* Parses path as format (a curve format of format.h: its reader in
 * curvefile.c's table) into *out.  FS_OK with the file's problems among
 * out's findings; FS_ERR_IO when the file cannot be read, FS_ERR_NOMEM,
 * FS_ERR_INPUT for a format that is not a curve.
 * Release with fs_curvefile_clear in every case. */
fs_status fs_curvefile_read(const char *path, fs_format format,
			    fs_curvefile *out /* OUT */, fs_error *err);

/* The first error among the findings, or NULL. */
const fs_curve_finding *fs_curvefile_first_error(const fs_curvefile *cf);

/* Releases what the value owns and zeroes it (a value the caller holds takes
 * T *; handles are freed with T ** and set NULL). */
void fs_curvefile_clear(fs_curvefile *cf);

#endif
