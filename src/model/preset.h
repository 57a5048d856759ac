/*
 * preset.h - model and preset files (YAML, libfyaml) into an fs_config and
 * back out.  The fields themselves are the field table's (field.h): the
 * set, get, text, choices and paths calls below are its, kept here for
 * the front ends.
 *
 * Every problem is FS_ERR_INPUT with one line "file:line:col: field: what
 * was wrong; what would be right": unknown keys, missing fields, wrong types,
 * non-positive or non-finite masses and stiffnesses, links or stabilizers on
 * unknown masses, bad thrust tables.
 */
#ifndef FS_PRESET_H
#define FS_PRESET_H

#include <stdio.h>

#include "model/config.h"
#include "base/status.h"

/* Loads a preset (which names or inlines its model) into cfg and finishes
 * it (fs_preset_finish).  cfg is initialised first. */
fs_status fs_preset_load(const char *path, fs_config *cfg /* OUT */,
			 fs_error *err);

/* Loads a preset without finishing it, so that overrides can follow. */
fs_status fs_preset_parse(const char *path, fs_config *cfg /* OUT */,
			  fs_error *err);

/* Applies one "PATH=VALUE" override: any numeric, boolean or enum field by
 * its dotted path (reference.e, thrust.shape, stabilizer.attach, run.mode,
 * motor.link.k, vehicle.masses.M1.m, vehicle.links.M1-M2.k, ...).
 * "PATH=PATH2=VALUE" sets every path to the value, all or none (e.g.
 * thrust.rise=thrust.fall=0.01: one sweep axis for both edges).  Call
 * fs_preset_finish afterwards. */
fs_status fs_preset_set(fs_config *cfg, const char *assignment,
			fs_error *err);
/* As fs_preset_set, with messages naming `option` (e.g. "--param") in
 * place of "--set". */
fs_status fs_preset_set_opt(fs_config *cfg, const char *assignment,
			    const char *option, fs_error *err);

/* The current value of a numeric field by dotted path (as fs_preset_set
 * takes it); FS_ERR_INPUT naming the path when it is not a numeric field. */
fs_status fs_preset_get(const fs_config *cfg, const char *path,
			double *value /* OUT */, fs_error *err);

/* The names an enum or boolean field takes (NULL-terminated, the table
 * fs_preset_set parses), or NULL for another field. */
const char *const *fs_preset_choices(const char *path);

/* The text of a non-numeric field (enum, boolean, string, path, mass
 * name, whole number) into buf; false for a numeric or unknown path. */
bool fs_preset_text(const fs_config *cfg, const char *path, char *buf,
		    size_t n);

/* fs_config_finish (config.h): derives and validates, placing a message
 * where its field came from. */
fs_status fs_preset_finish(fs_config *cfg, fs_error *err);

/* Writes the preset src_path to dst_path (may be the same file) with the n
 * dotted paths set to values, keeping comments where libfyaml allows.  The
 * paths must be preset sections (thrust, stabilizer, reference, actuator,
 * sensors, run); a missing key or section is added.  Model fields live in
 * the model file and are refused (FS_ERR_INPUT). */
fs_status fs_preset_write_values(const char *src_path, const char *dst_path,
				 const char *const *paths, const double *values,
				 int n, fs_error *err);

/* Writes cfg as a complete preset with its model inline (YAML that
 * fs_preset_load reads back to the same configuration): units, vehicle,
 * motor, strut, thrust, stabilizer, reference, actuator, sensors, run,
 * checks, sweep.  Table thrust files are written as the path cfg holds.
 * The comments of the files cfg came from (cfg->path, and
 * cfg->model_path's under model) are kept: each beside the key it was on
 * or above (by the key's dotted path), or above the nearest enclosing key
 * the save writes as a line; a save of a saved file gives the same bytes.
 * The old file is kept as path~; FS_ERR_NOMEM, FS_ERR_IO as the safe write. */
fs_status fs_preset_save(const fs_config *cfg, const char *path, fs_error *err);

/* The text fs_preset_save writes, to fp (a memory stream: a live log keeps
 * it); FS_ERR_INPUT as fs_preset_save.  The caller checks fp's writes. */
fs_status fs_preset_write_stream(const fs_config *cfg, FILE *fp, fs_error *err);

/* Space-separated list of the paths fs_preset_set accepts (static). */
const char *fs_preset_paths(void);

#endif
