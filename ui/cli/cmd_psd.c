/*
 * cmd_psd.c - `flightstand psd`: the vibration spectrum of any output
 * channel of a simulated firing (Welch PSD, band RMS, peaks); accelerations
 * in g^2/Hz.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "analysis/psd.h"
#include "sim/run.h"

#define MAX_BANDS 32
#define MAX_PEAKS 64

typedef struct {
	const char *preset, *channel, *csv, *json, *bands;
	int n_peaks;
	size_t segment;
	double overlap, from;
	fs_window win;
} psd_args;

extern const cli_cmd cli_cmd_psd;

static int usage_error(const char *what)
{
	return cli_usage_error(&cli_cmd_psd, what);
}

static int parse_opt(psd_args *a, const char *o, const char *v)
{
	char *end;
	if (!strcmp(o, "--window")) {
		if (!fs_window_parse(v, &a->win))
			return usage_error("--window: one of hann, rect, hamming, blackman");
	} else if (!strcmp(o, "--segment")) {
		long n = strtol(v, &end, 10);
		if (*end || n < 8)
			return usage_error("--segment: a whole number of samples >= 8");
		a->segment = (size_t)n;
	} else if (!strcmp(o, "--overlap")) {
		a->overlap = strtod(v, &end);
		if (*end || !(a->overlap >= 0 && a->overlap < 1))
			return usage_error("--overlap: a fraction in [0, 1)");
	} else if (!strcmp(o, "--from")) {
		a->from = strtod(v, &end);
		if (*end || !(a->from >= 0))
			return usage_error("--from: a time >= 0 s");
	} else if (!strcmp(o, "--peaks")) {
		long n = strtol(v, &end, 10);
		if (*end || n < 0 || n > MAX_PEAKS)
			return usage_error("--peaks: 0 to 64");
		a->n_peaks = (int)n;
	} else {
		char msg[160];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", o);
		return usage_error(msg);
	}
	return CLI_OK;
}

static int opt_cb(void *ud, const char *o, const char *v)
{
	return parse_opt(ud, o, v);
}

static const cli_opt psd_options[] = {
	{ .name = "--channel", .type = CLI_T_STRING, .flags = CLI_F_REQUIRED,
	  .target = CLI_AT(psd_args, channel, const char *), .arg = "NAME",
	  .help = "the output channel (t, T, F, T_ind, x0, x_m, xdd_m, ...)" },
	CLI_CALLBACK("--window", "W", opt_cb, "hann (default), rect, hamming or blackman"),
	CLI_CALLBACK("--segment", "N", opt_cb, "samples per Welch segment (default: "
		     "about 8 segments)"),
	CLI_CALLBACK("--overlap", "F", opt_cb, "segment overlap, a fraction in [0, 1) "
		     "(default 0.5)"),
	CLI_CALLBACK("--from", "T", opt_cb, "skip the samples before T s"),
	CLI_STRING("--bands", psd_args, bands, "LO:HI,...", "band RMS in these bands, "
		   "Hz (default: decades)"),
	CLI_CALLBACK("--peaks", "K", opt_cb, "list the K highest peaks (default 5)"),
	CLI_END
};

static int parse(int argc, char **argv, const cli_common *co, psd_args *a)
{
	memset(a, 0, sizeof *a);
	a->csv = co->csv;
	a->json = co->json;
	a->overlap = 0.5;
	a->n_peaks = 5;
	a->win = FS_WIN_HANN;
	cli_list ops;
	int rc = cli_parse(&cli_cmd_psd, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return usage_error("more than one PRESET");
	a->preset = ops.n ? ops.v[0] : NULL;
	return a->preset && a->channel ? CLI_OK : usage_error("give PRESET and --channel");
}

/* "lo:hi,lo:hi" into bands; defaults are decades up to Nyquist. */
static int parse_bands(const char *text, double nyq, double (*b)[2], int *n)
{
	*n = 0;
	if (!text) {
		double lo = 0;
		for (double hi = 10; lo < nyq && *n < MAX_BANDS; hi *= 10) {
			b[*n][0] = lo;
			b[(*n)++][1] = fmin(hi, nyq);
			lo = hi;
		}
		return CLI_OK;
	}
	const char *p = text;
	while (*p && *n < MAX_BANDS) {
		char *e1, *e2;
		b[*n][0] = strtod(p, &e1);
		if (*e1 != ':')
			return usage_error("--bands: expected LO:HI[,LO:HI...] in Hz");
		b[*n][1] = strtod(e1 + 1, &e2);
		if (e2 == e1 + 1 || (*e2 && *e2 != ',') || !(b[*n][1] > b[*n][0]))
			return usage_error("--bands: expected LO:HI[,LO:HI...] with LO < HI");
		(*n)++;
		p = *e2 ? e2 + 1 : e2;
	}
	return CLI_OK;
}

typedef struct {
	const char *name, *unit;
	double scale; /* to the reported unit (1/g for accelerations) */
	bool in_g;
} chan_info;

static int report(const psd_args *a, const chan_info *ci, const fs_psd *p,
		   double (*b)[2], int nb, const double *pf, const double *pv,
		   size_t np, double rms)
{
	const char *u = ci->in_g ? "g" : ci->unit;
	if (!((a->csv && !strcmp(a->csv, "-")) || (a->json && !strcmp(a->json, "-")))) {
		static const char *const wn[] = {"Hann", "rectangular", "Hamming", "Blackman"};
		printf("%s: Welch PSD of %s, %zu segments, df = %.4g Hz, %s window\n",
		       a->preset, ci->name, p->segments, p->df, wn[a->win]);
		printf("  RMS (all bands)        %12.5g %s\n", rms, u);
		for (int i = 0; i < nb; i++)
			printf("  RMS %8.1f-%-8.1f Hz %12.5g %s\n", b[i][0], b[i][1],
			       fs_psd_band_rms(p, b[i][0], b[i][1]), u);
		for (size_t i = 0; i < np; i++)
			printf("  peak %10.3f Hz  %12.5g %s^2/Hz\n", pf[i], pv[i], u);
	}
	FILE *fp;
	if (a->csv && !(fp = cli_open_out(a->csv)))
		return CLI_FAILURE;
	if (a->csv) {
		fprintf(fp, "freq_hz,psd\n");
		for (size_t k = 0; k < p->n; k++)
			fprintf(fp, "%.9g,%.9g\n", p->freq[k], p->psd[k]);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (a->json && !(fp = cli_open_out(a->json)))
		return CLI_FAILURE;
	if (a->json) {
		json_writer w;
		json_begin(&w, fp);
		json_obj_open(&w, NULL);
		json_str(&w, "channel", ci->name);
		char unit[48];
		snprintf(unit, sizeof unit, "%s^2/Hz", u); /* the channel's own */
		json_str(&w, "unit", unit);
		json_str(&w, "rms_unit", u);
		json_num(&w, "df", p->df);
		json_int(&w, "segments", (long)p->segments);
		json_num(&w, "rms", rms);
		json_arr_open(&w, "bands");
		for (int i = 0; i < nb; i++) {
			json_obj_open(&w, NULL);
			json_num(&w, "lo_hz", b[i][0]);
			json_num(&w, "hi_hz", b[i][1]);
			json_num(&w, "rms", fs_psd_band_rms(p, b[i][0], b[i][1]));
			json_obj_close(&w);
		}
		json_arr_close(&w);
		json_arr_open(&w, "peaks");
		for (size_t i = 0; i < np; i++) {
			json_obj_open(&w, NULL);
			json_num(&w, "freq_hz", pf[i]);
			json_num(&w, "psd", pv[i]);
			json_obj_close(&w);
		}
		json_arr_close(&w);
		json_obj_close(&w);
		json_end(&w);
		return cli_close_out(fp);
	}
	return CLI_OK;
}

/* The spectrum against frequency, both on log axes (a decade a mode
 * group, as vibration spectra are read), the peaks marked with their
 * frequencies; titled with the run mode and the resolution. */
static int plot(const cli_common *co, const fs_config *cfg, const chan_info *ci,
		const fs_psd *p, const double *pf, const double *pv, size_t np)
{
	if (!co->plot)
		return CLI_OK;
	char title[FS_PATH_MAX + 128], ylab[64], lab[64];
	snprintf(title, sizeof title, "%s (%s mode): Welch PSD of %s, df = %.4g Hz",
		 cfg->name[0] ? cfg->name : cfg->path, fs_mode_name(cfg->run.mode),
		 ci->name, p->n > 1 ? p->freq[1] - p->freq[0] : 0.0);
	snprintf(ylab, sizeof ylab, "PSD of %s [%s^2/Hz]", ci->name,
		 ci->in_g ? "g" : ci->unit);
	snprintf(lab, sizeof lab, "%s (Welch)", ci->name);
	plot_figure fig = { .title = title, .n = 1 };
	fig.p[0] = (plot_panel){ .xlabel = "f [Hz]", .ylabel = ylab, .xlog = true,
				 .ylog = true };
	plot_add(&fig.p[0], lab, p->freq, p->psd, p->n, 1, PLOT_LINE);
	if (np)
		plot_add(&fig.p[0], "spectral peaks", pf, pv, np, 1, PLOT_CIRCLES);
	for (size_t i = 0; i < np; i++) {
		char t[32];
		snprintf(t, sizeof t, "%.4g Hz", pf[i]);
		plot_add_label(&fig.p[0], pf[i], pv[i], t);
	}
	return cli_plot(co, &fig);
}

/* Copies channel ci->name from t >= from out of the trace, scaled. */
static fs_status extract(const fs_run *r, const psd_args *a, chan_info *ci,
			 const fs_config *cfg, double **x, size_t *n, fs_error *err)
{
	const fs_system *sys = fs_run_system(r);
	int j = fs_system_channel_index(sys, a->channel);
	if (j < 0)
		return fs_error_set(err, FS_ERR_INPUT, "--channel %s: no such channel "
				    "(t, T, F, T_ind, x0, x_m, xdd_m, x_<mass>, x_s, xdd_r, ...)",
				    a->channel);
	ci->name = a->channel;
	ci->unit = fs_system_channel_unit(sys, j);
	ci->in_g = strstr(ci->unit, "/s^2") != NULL;
	ci->scale = ci->in_g ? 1.0 / cfg->model.g : 1.0;
	const fs_trace *tr = fs_run_trace(r);
	*x = malloc(sizeof(double) * tr->n_samples);
	if (!*x)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	*n = 0;
	for (size_t i = 0; i < tr->n_samples; i++) {
		const double *row = tr->data + i * (size_t)tr->n_ch;
		if (row[0] >= a->from)
			(*x)[(*n)++] = row[j] * ci->scale;
	}
	return FS_OK;
}

static int cmd_psd(int argc, char **argv, const cli_common *co)
{
	psd_args a;
	int rc = parse(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_run *r = NULL;
	double *x = NULL;
	size_t n = 0;
	chan_info ci = {0};
	fs_psd p = {0};
	fs_status s = cfg ? cli_load_preset(a.preset, co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_run_create(cfg, cfg->run.mode, &r, &err);
	if (!s)
		s = fs_run_all(r, NULL, &err);
	if (!s)
		s = extract(r, &a, &ci, cfg, &x, &n, &err);
	if (!s) {
		size_t seg = a.segment;
		if (!seg) /* a power of two giving about 8 segments */
			for (seg = 8; seg * 16 <= n; seg *= 2)
				;
		s = fs_psd_welch(x, n, cfg->run.output_rate_hz, seg, a.overlap, a.win, &p, &err);
	}
	if (!s) {
		double bands[MAX_BANDS][2], pf[MAX_PEAKS], pv[MAX_PEAKS];
		int nb;
		rc = parse_bands(a.bands, cfg->run.output_rate_hz / 2, bands, &nb);
		size_t np = fs_psd_peaks(&p, (size_t)a.n_peaks, pf, pv);
		if (!rc)
			rc = report(&a, &ci, &p, bands, nb, pf, pv, np,
			       fs_psd_band_rms(&p, 0, cfg->run.output_rate_hz));
		if (!rc)
			rc = plot(co, cfg, &ci, &p, pf, pv, np);
	} else {
		rc = cli_fail(s, err.msg);
	}
	fs_psd_clear(&p);
	free(x);
	fs_run_free(&r);
	free(cfg);
	return rc;
}

const cli_cmd cli_cmd_psd = {
	"psd", cmd_psd, "PRESET",
	"vibration spectrum (Welch PSD, band RMS, peaks) of a channel",
	psd_options, CLI_O_SET | CLI_O_MODE | CLI_O_INTEGRATOR | CLI_O_CSV | CLI_O_JSON |
	CLI_O_PLOT, CLI_C_USAGE_IN_ERRORS
};
