/*
 * cmd_identify.c - `flightstand identify PRESET --backend sim|udp:HOST:PORT`:
 * know the rig before firing (src/live/identify.h): a small chirp at hold
 * behind the interlocks, then K_om, the servo's omega_n and zeta and the
 * transport delay, each with its 95 % interval, written into the preset
 * (fs_preset_write_values, the safe write) unless --dry-run; --out FILE
 * writes the updated preset there instead.  Exit 0 identified, 2 bad
 * input, 3 the rig or a fit failed, 4 an interlock tripped.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli/cli.h"
#include "live/identify.h"
#include "cli/json.h"
#include "model/preset.h"
#include "live/rig.h"

typedef struct {
	const cli_common *co;
	const char *preset, *backend, *out, *json, *bind;
	double rate, duration;
	bool dry_run;
	cli_list rig_set;
} id_args;

extern const cli_cmd cli_cmd_identify;

static int bad(const char *opt, const char *what)
{
	char msg[512];
	snprintf(msg, sizeof msg, "%s: %s", opt, what);
	return cli_usage_error(&cli_cmd_identify, msg);
}

static int rig_set_cb(void *a, const char *opt, const char *v)
{
	cli_list *l = &((id_args *)a)->rig_set;
	if (l->n >= CLI_MAX_LIST)
		return bad(opt, "given too many times");
	l->v[l->n++] = v;
	return CLI_OK;
}

static const cli_opt id_options[] = {
	{ .name = "--backend", .type = CLI_T_STRING, .flags = CLI_F_REQUIRED,
	  .target = CLI_AT(id_args, backend, const char *),
	  .arg = "sim|udp:HOST:PORT", .help = "the rig: the simulated stand or a "
	  "rig on the wire protocol with an LVDT (docs/live-protocol.md) (required)" },
	CLI_STRING("--bind", id_args, bind, "ADDR", "udp: the local address to "
		   "bind (default 127.0.0.1)"),
	CLI_NUMBER("--rate", id_args, rate, "HZ", 0, 1e6, CLI_F_LO_OPEN,
		   "expected a rate in (0, 1e6] Hz", "loop rate (default: live.rate)"),
	CLI_NUMBER("--duration", id_args, duration, "S", 0, 60, CLI_F_LO_OPEN,
		   "expected a time in (0, 60] s", "the chirp's length (default 1 s)"),
	{ .name = "--rig-set", .type = CLI_T_CALLBACK, .cb = rig_set_cb,
	  .flags = CLI_F_REPEAT, .arg = "PATH=VALUE", .help = "sim: the rig's own "
	  "true value of a preset field (e.g. strut.k=7.8e5; repeatable)" },
	CLI_STRING("--out", id_args, out, "FILE", "write the updated preset to "
		   "FILE (default: into PRESET itself)"),
	CLI_FLAG("--dry-run", id_args, dry_run, "print the estimates, write nothing"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, id_args *a)
{
	memset(a, 0, sizeof *a);
	a->co = co;
	a->json = co->json;
	cli_list ops;
	int rc = cli_parse(&cli_cmd_identify, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return bad(ops.v[1], "unexpected argument");
	a->preset = ops.n ? ops.v[0] : NULL;
	if (!a->preset)
		return bad("PRESET", "missing");
	if (a->out && a->dry_run)
		return bad("--out", "give one of --out and --dry-run");
	return CLI_OK;
}

static int rig_spec(const id_args *a, char *buf, size_t n)
{
	fs_rig_spec spec;
	fs_error err;
	fs_error_clear(&err);
	if (fs_rig_from_spec(a->backend, &spec, &err))
		return cli_fail(FS_ERR_INPUT, err.msg);
	if (!(spec.backend->flags & FS_RIG_FAULTS) && !(spec.backend->flags & FS_RIG_OPTIONS))
		return bad("--backend", "identify drives a rig: sim or udp:HOST:PORT");
	if (a->bind && !(spec.backend->flags & FS_RIG_OPTIONS))
		return bad("--bind", "only with --backend udp:HOST:PORT");
	if (a->rig_set.n && !(spec.backend->flags & FS_RIG_FAULTS))
		return bad("--rig-set", "only with --backend sim (the rig modelled in process)");
	if (a->bind && fs_rig_spec_option(&spec, "bind", a->bind, &err))
		return cli_fail(FS_ERR_INPUT, err.msg);
	fs_rig_spec_text(&spec, buf, n);
	return CLI_OK;
}

static void write_json(FILE *fp, const fs_config *c, const id_args *a,
		       const fs_identify_result *r, const char *wrote)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", c->path);
	json_str(&w, "backend", a->backend);
	json_num(&w, "rate_hz", r->rate_hz);
	json_int(&w, "samples", r->samples);
	json_num(&w, "amplitude", r->amplitude);
	json_num(&w, "f_lo_hz", r->f_lo_hz);
	json_num(&w, "f_hi_hz", r->f_hi_hz);
	json_num(&w, "kom", r->kom);
	json_num(&w, "kom_ci95", r->kom_ci);
	json_bool(&w, "servo", r->have_servo);
	if (r->have_servo) {
		json_num(&w, "bandwidth_hz", r->wn_hz);
		json_num(&w, "bandwidth_ci95", r->wn_ci_hz);
		json_num(&w, "zeta", r->zeta);
		json_num(&w, "zeta_ci95", r->zeta_ci);
		json_int(&w, "delay_samples", r->delay);
		json_num(&w, "delay_contrast", r->delay_contrast);
	}
	json_str(&w, "written", wrote);
	json_obj_close(&w);
	json_end(&w);
}

static int run(const id_args *a, fs_config *cfg)
{
	char spec[FS_RIG_SPEC_MAX + 64];
	int rc = rig_spec(a, spec, sizeof spec);
	if (rc)
		return rc;
	fs_error err;
	fs_error_clear(&err);
	fs_config *rig = a->rig_set.n ? malloc(sizeof *rig) : NULL;
	if (a->rig_set.n && !rig)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	if (rig && fs_rig_config(cfg, a->rig_set.v, a->rig_set.n, rig, &err)) {
		free(rig);
		return cli_fail(FS_ERR_INPUT, err.msg);
	}
	fs_identify_opts o = {spec, rig, a->rate, a->duration};
	fs_identify_result r;
	fs_status s = fs_identify_run(cfg, &o, &r, &err);
	free(rig);
	if (s == FS_ERR_RANGE && r.trip) {
		fprintf(stderr, "flightstand identify: %s\n", err.msg);
		return CLI_TRIPPED;
	}
	if (s)
		return cli_fail(s, err.msg);
	bool quiet = a->json && !strcmp(a->json, "-");
	const char *fu = cfg->model.units == FS_UNITS_N_M_S ? "N/m" : "lbf/in";
	if (!quiet) {
		printf("%s: identified on %s at %g Hz (a chirp of %.3g %s, %.3g to %.3g Hz, "
		       "%ld samples, at hold)\n", cfg->path, a->backend, r.rate_hz,
		       r.amplitude, cfg->model.units == FS_UNITS_N_M_S ? "m" : "in",
		       r.f_lo_hz, r.f_hi_hz, r.samples);
		printf("  K_om        %-12.7g +- %-10.3g %s (95 %%)   preset %.7g\n",
		       r.kom, r.kom_ci, fu, cfg->live.kom > 0 ? cfg->live.kom : cfg->model.kom);
		if (r.have_servo) {
			bool so = cfg->actuator.kind == FS_ACT_SECOND_ORDER;
			printf("  omega_n     %-12.7g +- %-10.3g Hz (95 %%)", r.wn_hz, r.wn_ci_hz);
			so ? printf("       preset %.7g\n", cfg->actuator.bandwidth_hz)
			   : printf("       preset: ideal actuator\n");
			printf("  zeta        %-12.7g +- %-10.3g (95 %%)", r.zeta, r.zeta_ci);
			so ? printf("          preset %.7g\n", cfg->actuator.zeta) : printf("\n");
			printf("  delay       %ld samples (the next best fits %.3g times "
			       "worse)   preset %ld\n", r.delay, r.delay_contrast,
			       cfg->live.delay_samples);
		} else {
			printf("  the rig sends no actuator position (LVDT): the servo "
			       "and delay are not identified\n");
		}
	}
	const char *paths[5] = {"live.identified", "live.kom", "actuator.bandwidth",
				"actuator.zeta", "live.delay_samples"};
	double vals[5] = {(double)time(NULL), r.kom, r.wn_hz, r.zeta, (double)r.delay};
	int n = r.have_servo ? 5 : 2;
	const char *dst = a->out ? a->out : a->preset;
	char wrote[512] = "";
	if (!a->dry_run) {
		if ((s = fs_preset_write_values(a->preset, dst, paths, vals, n, &err)))
			return cli_fail(s, err.msg);
		snprintf(wrote, sizeof wrote, "%s", dst);
		if (!quiet)
			printf("  wrote %s, live.identified (now)%s into %s\n", n == 5 ?
			       "live.kom, actuator.bandwidth, actuator.zeta, live.delay_samples"
			       : "live.kom",
			       r.have_servo && cfg->actuator.kind != FS_ACT_SECOND_ORDER
			       ? " (set actuator.kind: second_order to use the servo)" : "",
			       dst);
	}
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, cfg, a, &r, wrote);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return CLI_OK;
}

static int cmd_identify(int argc, char **argv, const cli_common *co)
{
	id_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_config *cfg = malloc(sizeof *cfg);
	if (!cfg)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	fs_error err;
	fs_error_clear(&err);
	fs_status s = cli_load_preset(a.preset, co, cfg, &err);
	rc = s ? cli_fail(s, err.msg) : run(&a, cfg);
	free(cfg);
	return rc;
}

const cli_cmd cli_cmd_identify = {
	"identify", cmd_identify, "PRESET {--backend} [{--bind}] [{--rate}] "
	"[{--duration}] [{--rig-set}]... [{--out} | {--dry-run}] [{--json}] [{--set}]...",
	"identify the rig at hold: K_om, the servo and the delay (exit 4: tripped)",
	id_options, CLI_O_SET | CLI_O_JSON, CLI_C_USAGE_IN_ERRORS
};
