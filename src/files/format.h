/*
 * format.h - the file formats flightstand reads, one table: the name, the
 * extensions that select it, and what it holds.  Every reader and every
 * front end sniffs a path with fs_format_sniff, so that `thrust`, `tsti`,
 * `thrust --check`, a preset's thrust.file and the TUI agree on what a
 * file is, and an unknown extension is refused the same way everywhere.
 */
#ifndef FS_FORMAT_H
#define FS_FORMAT_H

#include <stddef.h>

#include "base/status.h"

typedef enum {
	FS_FORMAT_UNKNOWN = -1,
	FS_FORMAT_CSV,  /* thrust table "time,thrust", optional header   */
	FS_FORMAT_ENG,  /* RASP .eng motors (thrustcurve.org): s, N, kg  */
	FS_FORMAT_YAML, /* a preset (its thrust section)                  */
	FS_FORMAT_COUNT
} fs_format;

typedef struct {
	fs_format id;
	const char *name;        /* "csv", "eng", "yaml"                  */
	const char *exts[3];     /* lower-case, with the dot; NULL-ended  */
	const char *what;        /* for help and messages                 */
	int is_curve;            /* a thrust-curve file (not a preset)    */
	int named_motors;        /* holds named motors with their masses  */
	const char *force_unit;  /* the unit its specification fixes for
				    thrust (NULL: the file declares it)   */
} fs_format_info;

/* The format of path by its extension (case-insensitive);
 * FS_FORMAT_UNKNOWN when none matches. */
fs_format fs_format_sniff(const char *path);

/* The table row of f, or NULL. */
const fs_format_info *fs_format_get(fs_format f);

/* Sniffs path and accepts only curve files (CSV, .eng), or also presets
 * when allow_preset; otherwise FS_ERR_INPUT naming path, `field` (e.g.
 * "thrust.file", "CURVE") and the extensions that would be right. */
fs_status fs_format_require(const char *path, int allow_preset,
			    const char *field, fs_format *out /* OUT */,
			    fs_error *err);

#endif
