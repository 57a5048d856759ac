/*
 * tour.h - a guided walk through the seed's results (docs/tour.md): one
 * YAML file of steps, each a preset (with optional overrides), the seed
 * figure it reproduces, its caption, the screen and keys that show it and
 * what to look at.  The TUI walks it (`flightstand tour`, `?t`), the CLI
 * lists it (`tour --list`) and prints a step as a handout.  A teacher adds
 * a step by adding an entry to the file; no C changes.
 */
#ifndef FS_TOUR_H
#define FS_TOUR_H

#include <stddef.h>

#include "files/curvefile.h" /* FS_PATH_MAX */
#include "base/status.h"

#define FS_TOUR_FILE_MAX (1u << 20) /* bytes                             */
#define FS_TOUR_MAX_STEPS 64
#define FS_TOUR_MAX_SETS 16

typedef struct {
	char figure[64];          /* "Figure 7-15", "eq. 8.2", ...         */
	char title[160];          /* a short name of the step               */
	char caption[512];        /* the seed's caption, as quoted          */
	char preset[FS_PATH_MAX]; /* resolved against the tour file's dir   */
	char preset_as_written[FS_PATH_MAX];
	char screen[32];          /* the screen to show (a tab's name)      */
	char keys[256];           /* which keys show it                     */
	char look[1024];          /* what to look at                        */
	char cli[512];            /* the same result from the CLI ("": none) */
	char sets[FS_TOUR_MAX_SETS][192]; /* "PATH=VALUE", applied in order */
	int n_sets;
	int line, col;            /* where the step starts in the file       */
	int set_line[FS_TOUR_MAX_SETS]; /* where each set is                 */
} fs_tour_step;

typedef struct {
	char path[FS_PATH_MAX];
	char title[160];
	fs_tour_step *steps;
	int n;
} fs_tour;

/* Reads the tour at path into *t (OUT; fs_tour_clear frees it).  screens,
 * when not NULL, is the NULL-terminated list of screen names a step's
 * `screen` may take.  A syntax error, an unknown or missing key, a value of
 * the wrong kind, a preset that is not there or a screen not in the list
 * is FS_ERR_INPUT with "FILE:LINE:COL: steps[N].KEY: what would be right". */
fs_status fs_tour_load(const char *path, const char *const *screens,
		       fs_tour *t, fs_error *err);

void fs_tour_clear(fs_tour *t);

#endif
