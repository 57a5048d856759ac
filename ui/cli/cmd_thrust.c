/*
 * cmd_thrust.c - `flightstand thrust CURVE [--check] [--json FILE]`: the
 * figures of a thrust curve (total impulse, burn time above 5 % of peak,
 * peak and average thrust) and, with --check, every problem in the file
 * with its line (lint.h).  Exit 1 when --check finds an error.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "json.h"
#include "lint.h"
#include "preset.h"

#define BURN_FRACTION 0.05

static bool is_eng(const char *p)
{
	size_t l = strlen(p);
	return l > 4 && !strcasecmp(p + l - 4, ".eng");
}

static bool is_yaml(const char *p)
{
	size_t l = strlen(p);
	return (l > 5 && !strcasecmp(p + l - 5, ".yaml")) ||
	       (l > 4 && !strcasecmp(p + l - 4, ".yml"));
}

static fs_status load_curve(const char *path, const char *motor,
			    const cli_common *co, fs_thrust **th, fs_error *err)
{
	if (is_yaml(path)) {
		fs_config *cfg = malloc(sizeof *cfg);
		fs_status s = cfg ? cli_load_preset(path, co, cfg, err)
				  : fs_error_set(err, FS_ERR_NOMEM, "out of memory");
		if (!s)
			s = fs_thrust_create(&cfg->thrust, th, err);
		free(cfg);
		return s;
	}
	if (co->n_sets)
		return fs_error_set(err, FS_ERR_INPUT, "--set %s: needs a PRESET.yaml, "
				    "not a curve file (%s)", co->sets[0], path);
	if (is_eng(path))
		return fs_thrust_load_eng(path, motor, FS_INTERP_LINEAR, th, NULL, err);
	return fs_thrust_load_csv(path, FS_INTERP_LINEAR, th, err);
}

static void figures(const fs_thrust *th, double *impulse, double *burn,
		    double *peak, double *avg)
{
	*impulse = fs_thrust_total_impulse(th);
	*burn = fs_lint_burn_time(th, BURN_FRACTION);
	*peak = fs_thrust_peak(th);
	*avg = *burn > 0 ? *impulse / *burn : 0;
}

static int cmd_thrust(int argc, char **argv, const cli_common *co)
{
	const char *path = NULL, *json = co->json, *motor = NULL;
	bool check = false;
	for (int i = 1; i < argc; i++) {
		if (!strcmp(argv[i], "--check"))
			check = true;
		else if (!strcmp(argv[i], "--motor") && i + 1 < argc)
			motor = argv[++i];
		else if (argv[i][0] != '-' && !path)
			path = argv[i];
		else {
			fprintf(stderr, "flightstand thrust: unexpected argument '%s' "
				"(usage: flightstand thrust CURVE.csv|CURVE.eng|PRESET.yaml "
				"[--motor NAME] [--check] [--json FILE])\n", argv[i]);
			return CLI_BAD_INPUT;
		}
	}
	if (!path) {
		fprintf(stderr, "flightstand thrust: missing CURVE file\n");
		return CLI_BAD_INPUT;
	}
	fs_error err;
	fs_lint_report rep;
	bool lint = check && !is_yaml(path);
	if (lint && fs_lint_file(path, &rep, &err))
		return cli_fail(err.status, err.msg);
	fs_thrust *th = NULL;
	fs_status s = load_curve(path, motor, co, &th, &err);
	bool quiet = json && !strcmp(json, "-");
	if (lint && !quiet) {
		for (size_t i = 0; i < rep.n; i++)
			printf("%s:%d: %s: %s\n", path, rep.f[i].line,
			       rep.f[i].error ? "error" : "warning", rep.f[i].msg);
		printf("%s: %d error%s, %d warning%s\n", path, rep.errors,
		       rep.errors == 1 ? "" : "s", rep.warnings, rep.warnings == 1 ? "" : "s");
	}
	if (s && !lint) {
		return cli_fail(s, err.msg);
	}
	double imp = 0, burn = 0, peak = 0, avg = 0;
	if (!s)
		figures(th, &imp, &burn, &peak, &avg);
	if (!s && !quiet) {
		printf("  total impulse   %12.5g force*s\n", imp);
		printf("  burn time       %12.5g s (thrust above %g %% of peak)\n", burn,
		       100 * BURN_FRACTION);
		printf("  peak thrust     %12.5g\n", peak);
		printf("  average thrust  %12.5g (impulse / burn time)\n", avg);
	}
	if (json) {
		FILE *fp = cli_open_out(json);
		if (fp) {
			json_writer w;
			json_begin(&w, fp);
			json_obj_open(&w, NULL);
			json_str(&w, "file", path);
			if (!s) {
				json_num(&w, "total_impulse", imp);
				json_num(&w, "burn_time", burn);
				json_num(&w, "peak", peak);
				json_num(&w, "average", avg);
			}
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
			cli_close_out(fp);
		}
	}
	fs_thrust_free(&th);
	return lint && rep.errors ? CLI_CHECK_FAIL : CLI_OK;
}

static const cli_opt thrust_options[] = {
	{ "--motor", "NAME", "the motor of a multi-motor .eng file" },
	{ "--check", NULL, "list every problem in the file with its line (exit 1 on an error)" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_thrust = {
	"thrust", cmd_thrust,
	"CURVE.csv|CURVE.eng|PRESET.yaml [--set PATH=VALUE]... [--motor NAME] "
	"[--check] [--json FILE]",
	"impulse, burn time, peak, average; --check lists every problem",
	thrust_options, CLI_O_SET | CLI_O_JSON
};
