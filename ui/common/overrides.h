/*
 * overrides.h - "a preset with its overrides", loaded in one place for
 * every front end: the CLI's commands and the TUI read a preset file,
 * apply the --set assignments in order, then --mode and --integrator,
 * and finish it (preset.h), with the same messages.
 */
#ifndef FS_UI_OVERRIDES_H
#define FS_UI_OVERRIDES_H

#include "model/config.h"
#include "base/status.h"

typedef struct {
	const char *const *sets; /* "PATH=VALUE", applied in order          */
	int n_sets;
	const char *mode;        /* stand|flight|analog; NULL: the preset's */
	const char *integrator;  /* discrete|cvode; NULL: the preset's      */
} fs_overrides;

/* Loads the preset at path into *cfg (OUT), applies ov (NULL: none) and
 * finishes it.  A bad file, field or value is FS_ERR_INPUT with the
 * message naming it (file:line:col, the --set path, "--mode X: ...",
 * "--integrator: ..."). */
fs_status fs_overrides_load(const char *path, const fs_overrides *ov,
			    fs_config *cfg, fs_error *err);

#endif
