/*
 * overrides.c - the one loader of a preset with its command-line
 * overrides (overrides.h), for the CLI and the TUI.
 */
#include <stdio.h>

#include "common/overrides.h"
#include "model/preset.h"

fs_status fs_overrides_load(const char *path, const fs_overrides *ov,
			    fs_config *cfg, fs_error *err)
{
	fs_status s = fs_preset_parse(path, cfg, err);
	for (int i = 0; !s && ov && i < ov->n_sets; i++)
		s = fs_preset_set(cfg, ov->sets[i], err);
	if (!s && ov && ov->mode && !fs_mode_parse(ov->mode, &cfg->run.mode))
		s = fs_error_set(err, FS_ERR_INPUT, "--mode %s: expected stand, "
				 "flight or analog", ov->mode);
	if (!s && ov && ov->integrator) {
		char set[64];
		snprintf(set, sizeof set, "run.integrator=%s", ov->integrator);
		if ((s = fs_preset_set(cfg, set, err))) {
			char msg[sizeof err->msg];
			snprintf(msg, sizeof msg, "%s", err->msg);
			s = fs_error_set(err, s, "--integrator: %s", msg);
		}
	}
	return s ? s : fs_preset_finish(cfg, err);
}
