/*
 * cmd_fidelity.c - `flightstand fidelity`: the stand and the flight run of a
 * preset compared channel by channel and per elastic mode, beside the
 * ratio the theory predicts (docs/fidelity.md).  Every number comes from
 * fs_fidelity_compute (fidelity.h).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "engines/fidelity.h"
#include "cli/json.h"

typedef struct {
	const char *preset;
} fid_args;

extern const cli_cmd cli_cmd_fidelity;

static int usage_error(const char *what)
{
	return cli_usage_error(&cli_cmd_fidelity, what);
}

static void print_report(const fs_config *c, const fs_fidelity *f)
{
	printf("%s: stand against flight, elastic parts (docs/fidelity.md)\n",
	       c->name[0] ? c->name : c->path);
	printf("  compensation %s, e = %g, f = %g, M^_m error %+g %%, M_m/M_v = %.5f\n",
	       fs_compensation_names[f->compensation], f->e, f->f,
	       100 * f->mass_error, f->mm_over_mv);
	printf("  predicted ratio 1 + e (M_m - L^)/(M_v + L^) = %.5f at ignition, "
	       "%.5f at burnout\n", f->predicted_ratio, f->predicted_ratio_end);
	printf("  %-12s %-7s %11s %11s %8s %8s %8s %8s %9s\n", "channel", "unit",
	       "stand pk", "flight pk", "r peak", "r p-p", "r rms", "nrmse", "lag (ms)");
	for (int i = 0; i < f->n_channels; i++) {
		const fs_fidelity_channel *h = &f->ch[i];
		printf("  %-12s %-7s %11.5g %11.5g %8.5f %8.5f %8.5f %8.5f %9.4f\n",
		       h->name, h->unit, h->stand_peak, h->flight_peak, h->ratio_peak,
		       h->ratio_pp, h->ratio_rms, h->nrmse, 1e3 * h->lag_s);
	}
	printf("  %-4s %12s %12s %10s %10s %10s\n", "mode", "flight (Hz)",
	       "stand (Hz)", "zeta fl.", "zeta st.", "amp ratio");
	for (int k = 0; k < f->n_modes; k++) {
		const fs_fidelity_mode *m = &f->mode[k];
		printf("  %-4d %12.4f %12.4f %10.5f %10.5f %10.5f\n", k + 1,
		       m->freq_flight_hz, m->freq_stand_hz, m->zeta_flight,
		       m->zeta_stand, m->amplitude_ratio);
	}
}

static void write_json(FILE *fp, const fs_config *c, const fs_fidelity *f)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "preset", c->path);
	json_str(&w, "compensation", fs_compensation_names[f->compensation]);
	json_num(&w, "e", f->e);
	json_num(&w, "f", f->f);
	json_num(&w, "mass_error", f->mass_error);
	json_num(&w, "mm_over_mv", f->mm_over_mv);
	json_num(&w, "predicted_ratio", f->predicted_ratio);
	json_num(&w, "predicted_ratio_end", f->predicted_ratio_end);
	json_arr_open(&w, "channels");
	for (int i = 0; i < f->n_channels; i++) {
		const fs_fidelity_channel *h = &f->ch[i];
		json_obj_open(&w, NULL);
		json_str(&w, "name", h->name);
		json_str(&w, "unit", h->unit);
		json_num(&w, "stand_peak", h->stand_peak);
		json_num(&w, "flight_peak", h->flight_peak);
		json_num(&w, "stand_pp", h->stand_pp);
		json_num(&w, "flight_pp", h->flight_pp);
		json_num(&w, "stand_rms", h->stand_rms);
		json_num(&w, "flight_rms", h->flight_rms);
		json_num(&w, "ratio_peak", h->ratio_peak);
		json_num(&w, "ratio_pp", h->ratio_pp);
		json_num(&w, "ratio_rms", h->ratio_rms);
		json_num(&w, "nrmse", h->nrmse);
		json_num(&w, "lag_s", h->lag_s);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "modes");
	for (int k = 0; k < f->n_modes; k++) {
		const fs_fidelity_mode *m = &f->mode[k];
		json_obj_open(&w, NULL);
		json_num(&w, "freq_flight_hz", m->freq_flight_hz);
		json_num(&w, "freq_stand_hz", m->freq_stand_hz);
		json_num(&w, "zeta_flight", m->zeta_flight);
		json_num(&w, "zeta_stand", m->zeta_stand);
		json_num(&w, "freq_shape_hz", m->freq_shape_hz);
		json_num(&w, "amp_flight", m->amp_flight);
		json_num(&w, "amp_stand", m->amp_stand);
		json_num(&w, "amplitude_ratio", m->amplitude_ratio);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_num(&w, "wall_ms", f->wall_ms);
	json_obj_close(&w);
	json_end(&w);
}

/* The stand over flight, mode by mode (the modal amplitude ratio against
 * the flight frequency) and channel by channel (the ratios of peak, peak
 * to peak and RMS, each channel named at its marks), beside the predicted
 * ratio at ignition and at burnout (docs/fidelity.md §2). */
static int fidelity_plot(const cli_common *co, const fs_config *cfg,
			 const fs_fidelity *f)
{
	if (!co->plot)
		return CLI_OK;
	enum { N = 4 + FS_MAX_MASSES };
	static double mf[FS_MAX_MASSES], mr[FS_MAX_MASSES], cx[N], rp[N], rpp[N],
		rr[N], px[2][2], py[2][2], qx[2][2];
	int nm = f->n_modes < FS_MAX_MASSES ? f->n_modes : FS_MAX_MASSES;
	int nc = f->n_channels < N ? f->n_channels : N;
	double flo = INFINITY, fhi = 0;
	for (int i = 0; i < nm; i++) {
		mf[i] = f->mode[i].freq_flight_hz;
		mr[i] = f->mode[i].amplitude_ratio;
		if (mf[i] > 0)
			flo = fmin(flo, mf[i]), fhi = fmax(fhi, mf[i]);
	}
	for (int i = 0; i < nc; i++) {
		cx[i] = i + 1;
		rp[i] = f->ch[i].ratio_peak;
		rpp[i] = f->ch[i].ratio_pp;
		rr[i] = f->ch[i].ratio_rms;
	}
	if (!(fhi > 0))
		flo = 1, fhi = 10;
	double pr[2] = { f->predicted_ratio, f->predicted_ratio_end };
	for (int k = 0; k < 2; k++) {
		px[k][0] = flo - 0.08 * (fhi - flo), px[k][1] = fhi + 0.08 * (fhi - flo);
		qx[k][0] = 0.5, qx[k][1] = nc + 0.5;
		py[k][0] = py[k][1] = pr[k];
	}
	char title[FS_PATH_MAX + 64], l0[80], l1[80];
	snprintf(title, sizeof title, "%s: stand against flight (compensation %s)",
		 cfg->name[0] ? cfg->name : cfg->path,
		 fs_compensation_names[f->compensation]);
	snprintf(l0, sizeof l0, "predicted at ignition, %.5f", pr[0]);
	snprintf(l1, sizeof l1, "predicted at burnout, %.5f", pr[1]);
	plot_figure fig = { .title = title, .n = 2 };
	plot_panel *a = &fig.p[0], *b = &fig.p[1];
	*a = (plot_panel){ .xlabel = "elastic mode, flight frequency f [Hz]",
			   .ylabel = "stand / flight, modal amplitude [1]",
			   .xmin = flo - 0.08 * (fhi - flo), .xmax = fhi + 0.08 * (fhi - flo) };
	*b = (plot_panel){ .xlabel = "channel (named at its marks), elastic part",
			   .ylabel = "stand / flight [1]", .xmin = 0.5, .xmax = nc + 0.5 };
	plot_add(a, "modal amplitude ratio", mf, mr, (size_t)nm, 1, PLOT_CROSSES);
	plot_add(a, l0, px[0], py[0], 2, 1, PLOT_DASHED);
	plot_add(a, l1, px[1], py[1], 2, 1, PLOT_DASHED);
	plot_add(b, "peak", cx, rp, (size_t)nc, 1, PLOT_CROSSES);
	plot_add(b, "peak to peak", cx, rpp, (size_t)nc, 1, PLOT_CIRCLES);
	plot_add(b, "RMS", cx, rr, (size_t)nc, 1, PLOT_POINTS);
	plot_add(b, l0, qx[0], py[0], 2, 1, PLOT_DASHED);
	b->s[b->n - 1].color = 2; /* the colours of the upper panel's */
	plot_add(b, l1, qx[1], py[1], 2, 1, PLOT_DASHED);
	b->s[b->n - 1].color = 3;
	for (int i = 0; i < nc; i++)
		plot_add_label(b, cx[i], fmax(rp[i], fmax(rpp[i], rr[i])), f->ch[i].name);
	for (int i = 0; i < nm; i++) {
		char t[32];
		snprintf(t, sizeof t, "%.4g Hz", mf[i]);
		plot_add_label(a, mf[i], mr[i], t);
	}
	return cli_plot(co, &fig);
}

static int cmd_fidelity(int argc, char **argv, const cli_common *co)
{
	fid_args a = {0};
	cli_list ops;
	int rc = cli_parse(&cli_cmd_fidelity, argc, argv, &a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return usage_error("more than one PRESET");
	a.preset = ops.n ? ops.v[0] : NULL;
	if (!a.preset)
		return usage_error("missing PRESET file");
	fs_config *cfg = malloc(sizeof *cfg);
	fs_fidelity *f = malloc(sizeof *f);
	fs_error err;
	fs_error_clear(&err);
	fs_status s = cfg && f ? cli_load_preset(a.preset, co, cfg, &err)
			      : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	volatile int *cancel = s ? NULL : cli_sigint_arm();
	if (!s)
		s = fs_fidelity_compute(cfg, cancel, f, &err);
	if (cancel)
		cli_sigint_disarm();
	if (s) {
		rc = cli_fail(s, err.msg);
	} else {
		const char *json = co->json;
		if (!json || strcmp(json, "-"))
			print_report(cfg, f);
		FILE *fp = json ? cli_open_out(json) : NULL;
		if (json && !fp)
			rc = CLI_FAILURE;
		else if (fp) {
			write_json(fp, cfg, f);
			rc = cli_close_out(fp);
		}
		if (!rc)
			rc = fidelity_plot(co, cfg, f);
	}
	free(f);
	free(cfg);
	return rc;
}

static const cli_opt fidelity_options[] = { CLI_END };

const cli_cmd cli_cmd_fidelity = {
	"fidelity", cmd_fidelity, "PRESET",
	"the stand against flight per channel and elastic mode, beside the "
	"predicted ratio (docs/fidelity.md)",
	fidelity_options, CLI_O_SET | CLI_O_JSON | CLI_O_PLOT, CLI_C_USAGE_IN_ERRORS
};
