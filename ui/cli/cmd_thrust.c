/*
 * cmd_thrust.c - `flightstand thrust CURVE [--units SYSTEM] [--check]
 * [--json FILE]`: the figures of a thrust curve (total impulse, burn time
 * above 5 % of peak, peak and average thrust, thrust.h's) in a unit system
 * (a file is converted to it: RASP .eng is in N and kg), and, with --check,
 * every problem in the file with its line (lint.h).  Exit 1 when --check
 * finds an error.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "files/lint.h"
#include "model/preset.h"

/* The curve's figures in its units; the file's own alongside. */
static void print_figures(const fs_thrust *th, fs_units u)
{
	const fs_thrust_source *src = fs_thrust_source_of(th);
	const char *F = fs_units_name(u, "force"), *I = fs_units_name(u, "force*s");
	double imp = fs_thrust_total_impulse(th), burn = fs_thrust_burn_time(th);
	double peak = fs_thrust_peak(th);
	char fi[64] = "", fp[64] = "";
	if (src && src->file_force[0] && src->factor != 1) {
		snprintf(fi, sizeof fi, " (%.5g %s*s in the file)", imp / src->factor,
			 src->file_force);
		snprintf(fp, sizeof fp, " (%.5g %s)", peak / src->factor,
			 src->file_force);
	} else if (src && !src->file_force[0])
		snprintf(fi, sizeof fi, " (the file does not say its units: "
			 "taken as %s)", F);
	printf("  total impulse   %12.5g %s%s\n", imp, I, fi);
	printf("  burn time       %12.5g s (thrust above %g %% of peak)\n", burn,
	       100 * FS_BURN_FRACTION);
	printf("  peak thrust     %12.5g %s%s\n", peak, F, fp);
	printf("  average thrust  %12.5g %s (impulse / burn time)\n",
	       burn > 0 ? imp / burn : 0, F);
	if (src && src->format == FS_FORMAT_ENG)
		printf("  propellant      %12.5g %s (%g kg), motor %g kg\n",
		       src->prop_mass, fs_units_name(u, "mass"),
		       src->eng.prop_mass_kg, src->eng.total_mass_kg);
}

static void json_figures(json_writer *w, const fs_thrust *th, fs_units u)
{
	const fs_thrust_source *src = fs_thrust_source_of(th);
	double imp = fs_thrust_total_impulse(th), burn = fs_thrust_burn_time(th);
	json_num(w, "total_impulse", imp);
	json_num(w, "burn_time", burn);
	json_num(w, "peak", fs_thrust_peak(th));
	json_num(w, "average", burn > 0 ? imp / burn : 0);
	json_str(w, "units", fs_units_system_name(u));
	json_str(w, "force_unit", fs_units_name(u, "force"));
	json_str(w, "impulse_unit", fs_units_name(u, "force*s"));
	if (src) {
		json_str(w, "file_force_unit", src->file_force);
		json_num(w, "file_to_model_factor", src->factor);
	}
	if (src && src->format == FS_FORMAT_ENG) {
		json_num(w, "propellant_mass", src->prop_mass);
		json_num(w, "total_mass", src->total_mass);
	}
}

static const char *col_text(int col)
{
	static char b[16];
	snprintf(b, sizeof b, "%d:", col);
	return b;
}

typedef struct {
	const char *motor;
	bool check;
	fs_units units;
} thrust_args;

static int units_cb(void *ud, const char *o, const char *v)
{
	(void)o;
	if (fs_units_system_parse(v, &((thrust_args *)ud)->units))
		return CLI_OK;
	fprintf(stderr, "flightstand thrust: --units: unknown system '%s' (expected "
		"lbf-in-s or N-m-s)\n", v);
	return CLI_BAD_INPUT;
}

static const cli_opt thrust_options[] = {
	CLI_STRING("--motor", thrust_args, motor, "NAME", "the motor of a "
		   "multi-motor .eng file"),
	CLI_CALLBACK("--units", "lbf-in-s|N-m-s", units_cb, "the unit system of the "
		     "figures (default lbf-in-s; a preset: its model's)"),
	CLI_FLAG("--check", thrust_args, check, "list every problem in the file with "
		 "its line (exit 1 on an error)"),
	CLI_END
};

extern const cli_cmd cli_cmd_thrust;

static int cmd_thrust(int argc, char **argv, const cli_common *co)
{
	const char *path = NULL, *json = co->json;
	thrust_args a = { .units = FS_UNITS_LBF_IN_S };
	cli_list ops;
	int prc = cli_parse(&cli_cmd_thrust, argc, argv, &a, &ops);
	if (prc)
		return prc;
	if (ops.n > 1) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[1]);
		return cli_usage_error(&cli_cmd_thrust, msg);
	}
	path = ops.n ? ops.v[0] : NULL;
	const char *motor = a.motor;
	bool check = a.check;
	fs_units units = a.units;
	if (!path) {
		fprintf(stderr, "flightstand thrust: missing CURVE file\n");
		return CLI_BAD_INPUT;
	}
	fs_error err;
	fs_lint_report rep;
	bool lint = check && fs_format_sniff(path) != FS_FORMAT_YAML;
	if (lint && fs_lint_file(path, &rep, &err))
		return cli_fail(err.status, err.msg);
	fs_thrust *th = NULL;
	fs_status s = cli_load_curve(path, motor, FS_INTERP_LINEAR, co, &units,
				     &th, &err);
	bool quiet = json && !strcmp(json, "-");
	if (lint && !quiet) {
		for (size_t i = 0; i < rep.n; i++)
			printf("%s:%d:%s %s: %s\n", path, rep.f[i].line,
			       rep.f[i].col ? col_text(rep.f[i].col) : "",
			       rep.f[i].error ? "error" : "warning", rep.f[i].msg);
		printf("%s: %d error%s, %d warning%s\n", path, rep.errors,
		       rep.errors == 1 ? "" : "s", rep.warnings, rep.warnings == 1 ? "" : "s");
	}
	if (s && !lint) {
		return cli_fail(s, err.msg);
	}
	/* lint found nothing but the curve does not load (its impulse
	   overflows, docs/robustness.md): that is a problem --check must report */
	if (s && lint && !rep.errors) {
		if (!quiet)
			printf("%s\nerror: the curve does not load\n", err.msg);
		rep.errors = 1;
	}
	if (!s && !quiet)
		print_figures(th, units);
	if (json) {
		FILE *fp = cli_open_out(json);
		if (fp) {
			json_writer w;
			json_begin(&w, fp);
			json_obj_open(&w, NULL);
			json_str(&w, "file", path);
			if (!s)
				json_figures(&w, th, units);
			if (lint) {
				json_arr_open(&w, "findings");
				for (size_t i = 0; i < rep.n; i++) {
					json_obj_open(&w, NULL);
					json_int(&w, "line", rep.f[i].line);
					json_str(&w, "severity", rep.f[i].error ? "error" : "warning");
					json_str(&w, "message", rep.f[i].msg);
					json_obj_close(&w);
				}
				json_arr_close(&w);
				json_int(&w, "errors", rep.errors);
				json_int(&w, "warnings", rep.warnings);
			}
			json_obj_close(&w);
			json_end(&w);
			if (cli_close_out(fp)) {
				fs_thrust_free(&th);
				return CLI_FAILURE;
			}
		} else {
			fs_thrust_free(&th);
			return CLI_FAILURE;
		}
	}
	fs_thrust_free(&th);
	return lint && rep.errors ? CLI_CHECK_FAIL : CLI_OK;
}

const cli_cmd cli_cmd_thrust = {
	"thrust", cmd_thrust,
	"CURVE.csv|CURVE.eng|PRESET.yaml [{--set}]... [{--motor}] [{--units}] [{--check}] [{--json}]",
	"impulse, burn time, peak, average; --check lists every problem",
	thrust_options, CLI_O_SET | CLI_O_JSON, 0
};
