/*
 * curve.c - the thrust curve of `thrust`, `tsti` and the like: a CSV or
 * RASP .eng file (format.h's one sniff; read and converted to a unit
 * system by thrust.h's one loader) or the thrust of a .yaml preset (in
 * its model's units).
 */
#include <stdlib.h>

#include "cli/cli.h"
#include "model/preset.h"

fs_status cli_load_curve(const char *path, const char *motor, fs_interp interp,
			 const cli_common *co, fs_units *units, fs_thrust **th,
			 fs_error *err)
{
	fs_format f;
	fs_status s = fs_format_require(path, 1, "CURVE", &f, err);
	if (s)
		return s;
	if (co && co->sets.n && f != FS_FORMAT_YAML)
		return fs_error_set(err, FS_ERR_INPUT, "--set %s: needs a PRESET.yaml, "
				    "not a curve file (%s)", co->sets.v[0], path);
	if (f == FS_FORMAT_YAML) {
		fs_config *cfg = malloc(sizeof *cfg);
		s = cfg ? cli_load_preset(path, co, cfg, err)
			: fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		if (!s) { /* the preset's own interpolation */
			*units = cfg->model.units;
			s = fs_thrust_create(&cfg->thrust, th, err);
		}
		free(cfg);
		return s;
	}
	fs_thrust_file_opts o;
	fs_thrust_file_opts_default(&o);
	o.motor = motor;
	o.interp = interp;
	o.system = *units;
	o.g = *units == FS_UNITS_N_M_S ? FS_G_M_PER_S2 : FS_G_IN_PER_S2;
	return fs_thrust_load_file(path, &o, th, NULL, err);
}
