/*
 * cmd_modes.c - `flightstand modes`: the modes of the linearised stand with
 * its stabilizer, without it, and of the free-free vehicle in flight, with
 * the shift of each stand mode caused by the stabilizer and its distance
 * from the flight mode it simulates (Kroeger: a good stabilizer leaves the
 * free-free modes undistorted).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "analysis/modes.h"

/* |lambda| below this fraction of the largest is a rigid (neutral) mode */
#define RIGID_REL 1e-6

typedef struct {
	fs_mode_list stand, bare, flight;
	double *stab_hz, *stab_zeta, *flight_hz, *flight_zeta;
} modes_result;

static void print_list(const char *title, const fs_mode_list *l,
		       const double *d1, const double *d2)
{
	printf("%s\n", title);
	printf("  %10s %9s %12s %12s  %-11s%s\n", "f (Hz)", "zeta", "re (1/s)",
	       "im (rad/s)", "kind", d1 ? "  stab. shift  vs flight" : "");
	for (size_t i = 0; i < l->n; i++) {
		const fs_mode_info *m = &l->mode[i];
		if (isnan(m->zeta)) /* rigid: no damping ratio */
			printf("  %10.4f %9s %12.4f %12.4f  %-11s", m->freq_hz, "-",
			       m->re, m->im, fs_mode_kind_name(m->kind));
		else
			printf("  %10.4f %9.5f %12.4f %12.4f  %-11s", m->freq_hz,
			       m->zeta, m->re, m->im, fs_mode_kind_name(m->kind));
		if (d1 && isfinite(d1[i]))
			printf("  %+9.4f Hz", d1[i]);
		if (d1 && isfinite(d2[i]))
			printf("%s%+8.4f Hz", isfinite(d1[i]) ? "  " : "  " "            ", d2[i]);
		printf("\n");
	}
}

static void json_list(json_writer *w, const char *key, const fs_mode_list *l,
		      const double *sh, const double *sz, const double *fh)
{
	json_arr_open(w, key);
	for (size_t i = 0; i < l->n; i++) {
		const fs_mode_info *m = &l->mode[i];
		json_obj_open(w, NULL);
		json_num(w, "freq_hz", m->freq_hz);
		json_num(w, "zeta", m->zeta);
		json_num(w, "re", m->re);
		json_num(w, "im", m->im);
		json_str(w, "kind", fs_mode_kind_name(m->kind));
		json_int(w, "multiplicity", m->multiplicity);
		if (sh && isfinite(sh[i])) {
			json_num(w, "stabilizer_shift_hz", sh[i]);
			json_num(w, "stabilizer_shift_zeta", sz[i]);
		}
		if (fh && isfinite(fh[i]))
			json_num(w, "flight_shift_hz", fh[i]);
		json_obj_close(w);
	}
	json_arr_close(w);
}

/* A number for the CSV: %.17g (reads back bit for bit), empty when it is
 * not finite (a rigid mode's zeta, a shift that does not apply). */
static void csv_num(FILE *fp, double v)
{
	if (isfinite(v))
		fprintf(fp, "%.17g", v);
}

static void csv_list(FILE *fp, const char *system, const fs_mode_list *l,
		     const double *sh, const double *sz, const double *fh)
{
	for (size_t i = 0; i < l->n; i++) {
		const fs_mode_info *m = &l->mode[i];
		fprintf(fp, "%s,%zu,", system, i + 1);
		csv_num(fp, m->freq_hz);
		fputc(',', fp);
		csv_num(fp, m->zeta);
		fputc(',', fp);
		csv_num(fp, m->re);
		fputc(',', fp);
		csv_num(fp, m->im);
		fprintf(fp, ",%s,%d,", fs_mode_kind_name(m->kind), m->multiplicity);
		csv_num(fp, sh ? sh[i] : NAN);
		fputc(',', fp);
		csv_num(fp, sz ? sz[i] : NAN);
		fputc(',', fp);
		csv_num(fp, fh ? fh[i] : NAN);
		fputc('\n', fp);
	}
}

/* Every mode of the three systems, one row each. */
static int write_csv(const char *path, const modes_result *r)
{
	FILE *fp = cli_open_out(path);
	if (!fp)
		return CLI_FAILURE;
	fputs("system,mode,freq_hz,zeta,re,im,kind,multiplicity,"
	      "stabilizer_shift_hz,stabilizer_shift_zeta,flight_shift_hz\n", fp);
	csv_list(fp, "stand", &r->stand, r->stab_hz, r->stab_zeta, r->flight_hz);
	csv_list(fp, "stand_no_stabilizer", &r->bare, NULL, NULL, NULL);
	csv_list(fp, "flight", &r->flight, NULL, NULL, NULL);
	return cli_close_out(fp);
}

static fs_status compute(fs_config *cfg, double t, modes_result *r, fs_error *err)
{
	fs_status s = fs_modes_compute(cfg, FS_MODE_STAND, t, RIGID_REL, &r->stand, err);
	bool had = cfg->stabilizer.enabled;
	cfg->stabilizer.enabled = false;
	if (!s)
		s = fs_modes_compute(cfg, FS_MODE_STAND, t, RIGID_REL, &r->bare, err);
	cfg->stabilizer.enabled = had;
	if (!s)
		s = fs_modes_compute(cfg, FS_MODE_FLIGHT, t, RIGID_REL, &r->flight, err);
	if (s)
		return s;
	size_t n = r->stand.n;
	r->stab_hz = malloc(4 * n * sizeof(double));
	if (!r->stab_hz)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	r->stab_zeta = r->stab_hz + n;
	r->flight_hz = r->stab_zeta + n;
	r->flight_zeta = r->flight_hz + n;
	/* shifts are "stand with stabilizer" minus the other system */
	fs_modes_shift(&r->stand, &r->bare, r->stab_hz, r->stab_zeta);
	fs_modes_shift(&r->stand, &r->flight, r->flight_hz, r->flight_zeta);
	for (size_t i = 0; i < 4 * n; i++)
		r->stab_hz[i] = -r->stab_hz[i];
	return FS_OK;
}

static int report(const char *json, const char *csv, const fs_config *cfg,
		  double t, const modes_result *r)
{
	if ((!json || strcmp(json, "-")) && (!csv || strcmp(csv, "-"))) {
		printf("%s: modes at t = %g s (motor mass as then)\n",
		       cfg->name[0] ? cfg->name : cfg->path, t);
		print_list("stand, with stabilizer", &r->stand, r->stab_hz, r->flight_hz);
		print_list("stand, stabilizer off", &r->bare, NULL, NULL);
		print_list("flight, free-free", &r->flight, NULL, NULL);
	}
	if (csv && write_csv(csv, r))
		return CLI_FAILURE;
	if (!json)
		return CLI_OK;
	FILE *fp = cli_open_out(json);
	if (!fp)
		return CLI_FAILURE;
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", cfg->path);
	json_num(&w, "t", t);
	json_list(&w, "modes", &r->stand, r->stab_hz, r->stab_zeta, r->flight_hz);
	json_list(&w, "stand_no_stabilizer", &r->bare, NULL, NULL, NULL);
	json_list(&w, "flight", &r->flight, NULL, NULL, NULL);
	json_obj_close(&w);
	json_end(&w);
	return cli_close_out(fp);
}

/* The modes as a chart of damping ratio against natural frequency (both
 * on log axes): the stand with and without its stabilizer and the
 * free-free vehicle, so that a stand mode sitting on its flight mode
 * shows as a cross on a dot; the stand's oscillatory modes labelled. */
static int modes_plot(const cli_common *co, const fs_config *cfg, double t,
		      const modes_result *r)
{
	if (!co->plot)
		return CLI_OK;
	const fs_mode_list *l[3] = { &r->flight, &r->bare, &r->stand };
	static const char *const names[3] = { "flight, free-free",
		"stand, stabilizer off", "stand, with stabilizer" };
	static const plot_style st[3] = { PLOT_POINTS, PLOT_CIRCLES, PLOT_CROSSES };
	size_t n = r->stand.n + r->bare.n + r->flight.n;
	double *v = malloc(2 * (n ? n : 1) * sizeof *v);
	if (!v)
		return cli_fail(FS_ERR_NOMEM, "modes: out of memory");
	char title[FS_PATH_MAX + 64];
	snprintf(title, sizeof title, "%s: modes at t = %g s",
		 cfg->name[0] ? cfg->name : cfg->path, t);
	plot_figure fig = { .title = title, .n = 1 };
	plot_panel *p = &fig.p[0];
	*p = (plot_panel){ .xlabel = "natural frequency f [Hz]",
			   .ylabel = "damping ratio zeta [1]", .xlog = true, .ylog = true };
	size_t at = 0;
	for (int k = 0; k < 3; k++) {
		double *f = v + at, *z = v + n + at;
		for (size_t i = 0; i < l[k]->n; i++) {
			f[i] = l[k]->mode[i].freq_hz;
			z[i] = l[k]->mode[i].zeta; /* NaN for a rigid mode: left out */
		}
		plot_add(p, names[k], f, z, l[k]->n, 1, st[k]);
		at += l[k]->n;
	}
	for (size_t i = 0; i < r->stand.n; i++) {
		const fs_mode_info *m = &r->stand.mode[i];
		char t2[32];
		snprintf(t2, sizeof t2, "%.4g Hz", m->freq_hz);
		if (m->kind == FS_MODE_KIND_OSCILLATORY && m->freq_hz > 0 && m->zeta > 0)
			plot_add_label(p, m->freq_hz, m->zeta, t2);
	}
	int rc = cli_plot(co, &fig);
	free(v);
	return rc;
}

typedef struct {
	double at; /* --at: the time of the burn, s */
} modes_args;

static const cli_opt modes_options[] = {
	CLI_NUMBER("--at", modes_args, at, "T", 0, HUGE_VAL, 0, "expected a time "
		   ">= 0 s", "the motor mass at time T s of the burn (default 0)"),
	CLI_END
};

extern const cli_cmd cli_cmd_modes;

static int cmd_modes(int argc, char **argv, const cli_common *co)
{
	const char *preset = NULL, *json = co->json;
	modes_args a = { 0 };
	cli_list ops;
	int prc = cli_parse(&cli_cmd_modes, argc, argv, &a, &ops);
	if (prc)
		return prc;
	if (ops.n > 1) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[1]);
		return cli_usage_error(&cli_cmd_modes, msg);
	}
	if (json && co->csv && !strcmp(json, "-") && !strcmp(co->csv, "-"))
		return cli_usage_error(&cli_cmd_modes, "--csv and --json cannot both "
				       "be '-'");
	preset = ops.n ? ops.v[0] : NULL;
	double t = a.at;
	if (!preset) {
		fprintf(stderr, "flightstand modes: missing PRESET file\n");
		return CLI_BAD_INPUT;
	}
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	modes_result r = {0};
	fs_status s = cfg ? cli_load_preset(preset, co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = compute(cfg, t, &r, &err);
	int rc = s ? cli_fail(s, err.msg) : report(json, co->csv, cfg, t, &r);
	if (!rc)
		rc = modes_plot(co, cfg, t, &r);
	fs_modes_clear(&r.stand);
	fs_modes_clear(&r.bare);
	fs_modes_clear(&r.flight);
	free(r.stab_hz);
	free(cfg);
	return rc;
}

const cli_cmd cli_cmd_modes = {
	"modes", cmd_modes, "PRESET [{--set}]... [{--at}] [{--csv}] [{--json}]",
	"eigenvalues of the stand (with and without stabilizer) and of the "
	"free-free vehicle in flight",
	modes_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT,
	CLI_C_USAGE_IN_ERRORS
};
