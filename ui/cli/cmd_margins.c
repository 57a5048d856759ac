/*
 * cmd_margins.c - `flightstand margins` and `flightstand nichols`: the open
 * loop of a transfer function (num/den or zeros, poles and gain), optionally
 * sampled with or without a zero-order hold and with a transport lag, and
 * every gain and phase crossing, the margins and the closed-loop verdict,
 * or its Nichols locus (SADSAP, seed 001 §3.2).  Every number comes from
 * loop.h and margins.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "cli/cli_loop.h"
#include "cli/loopfig.h"
#include "analysis/margins.h"
#include "analysis/sampledloop.h"
#include "analysis/standloop.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define NICHOLS_POINTS 200

/* ---- margins ------------------------------------------------------- */

static void print_loop(const fs_loop *l)
{
	if (fs_loop_is_sampled(l))
		printf("open loop: sampled, T = %g s, hold %s (Nyquist %.6g rad/s)",
		       fs_loop_sample_period(l), fs_hold_name(fs_loop_hold(l)),
		       M_PI / fs_loop_sample_period(l));
	else
		printf("open loop: continuous");
	if (fs_loop_delay(l) > 0)
		printf(", transport lag %g s", fs_loop_delay(l));
	printf("\n");
}

/* The longest and the shortest period below --ts at which the loop is
 * unstable (cli_loop_band), 0 if none: a loop stable by aliasing. */
static double band_tu, band_lo;

static void print_margins(const fs_loop *l, const fs_margins *m)
{
	bool sampled = fs_loop_is_sampled(l);
	print_loop(l);
	printf("scanned %.6g ... %.6g rad/s (%zu responses)\n", m->w_lo_rad_s,
	       m->w_hi_rad_s, m->n_evaluated);
	printf("gain margins at the phase crossovers (phase = -180 deg): %zu\n",
	       m->n_gm);
	if (m->n_gm)
		printf("  %14s %14s %10s\n", "w [rad/s]", "GM [ratio]", "GM [dB]");
	for (size_t i = 0; i < m->n_gm; i++)
		printf("  %14.7g %14.7g %10.4f\n", m->gm[i].w_rad_s, m->gm[i].ratio,
		       m->gm[i].db);
	printf("phase margins at the gain crossovers (|L| = 1): %zu\n", m->n_pm);
	if (m->n_pm)
		printf("  %14s %10s %14s%s\n", "w [rad/s]", "PM [deg]",
		       "delay [s]", sampled ? "  delay [samples]" : "");
	for (size_t i = 0; i < m->n_pm; i++) {
		printf("  %14.7g %10.4f %14.6g", m->pm[i].w_rad_s, m->pm[i].deg,
		       m->pm[i].delay_s);
		if (sampled)
			printf("  %15.5g", m->pm[i].delay_s / fs_loop_sample_period(l));
		printf("\n");
	}
	if (m->n_gm)
		printf("smallest gain margin: %.4f dB (x %.6g) at %.6g rad/s\n",
		       m->gm_db, m->gm_ratio, m->gm_w_rad_s);
	else
		printf("smallest gain margin: none (no phase crossover)\n");
	if (m->n_pm)
		printf("smallest phase margin: %.4f deg at %.6g rad/s\n", m->pm_deg,
		       m->pm_w_rad_s);
	else
		printf("smallest phase margin: none (no gain crossover)\n");
	if (isfinite(m->delay_margin_s) && fs_loop_delay(l) > 0)
		printf("delay margin: %.6g s more than the %g s lag given (%.6g s in "
		       "all)\n", m->delay_margin_s, fs_loop_delay(l),
		       m->delay_margin_s + fs_loop_delay(l));
	else if (isfinite(m->delay_margin_s) && sampled)
		printf("delay margin: %.6g s (%.4g samples)\n", m->delay_margin_s,
		       m->delay_margin_samples);
	else if (isfinite(m->delay_margin_s))
		printf("delay margin: %.6g s\n", m->delay_margin_s);
	else if (isnan(m->delay_margin_s))
		printf("delay margin: none (the closed loop is unstable)\n");
	else
		printf("delay margin: infinite\n");
	printf("closed loop: %s (%s", m->closed_loop_stable ? "stable" : "UNSTABLE",
	       m->stability_from_poles ? "closed-loop poles" : "Nyquist count");
	if (!m->closed_loop_stable)
		printf(", %d pole%s %s", m->closed_loop_unstable_poles,
		       m->closed_loop_unstable_poles == 1 ? "" : "s",
		       sampled ? "on or outside the unit circle"
			       : "in the closed right half plane");
	printf(")\n");
	if (m->open_loop_unstable)
		printf("open loop: unstable, %d pole%s %s\n",
		       m->open_loop_unstable_poles,
		       m->open_loop_unstable_poles == 1 ? "" : "s",
		       sampled ? "outside the unit circle"
			       : "in the right half plane");
	if (m->note[0])
		printf("note: %s\n", m->note);
	if (band_tu > 0)
		printf("note: stable at T = %g s only past a band of unstable shorter "
		       "periods (unstable at T = %.4g s): the loop's modes fall between "
		       "the samples, and these margins hang on their exact frequencies; "
		       "%s %.4g s\n", fs_loop_sample_period(l), band_tu, fs_loop_delay(l) > 0
		       ? "shorten the lag, or sample faster: unstable down to at least"
		       : "sample faster than", band_lo);
}

static void write_margins_json(FILE *fp, const fs_loop *l, const fs_margins *m)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_bool(&w, "sampled", fs_loop_is_sampled(l));
	json_num(&w, "ts", fs_loop_is_sampled(l) ? fs_loop_sample_period(l) : NAN);
	json_str(&w, "hold", fs_loop_is_sampled(l) ? fs_hold_name(fs_loop_hold(l)) : "");
	json_num(&w, "delay", fs_loop_delay(l));
	json_arr_open(&w, "gain_margins");
	for (size_t i = 0; i < m->n_gm; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "freq", m->gm[i].w_rad_s);
		json_num(&w, "ratio", m->gm[i].ratio);
		json_num(&w, "db", m->gm[i].db);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "phase_margins");
	for (size_t i = 0; i < m->n_pm; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "freq", m->pm[i].w_rad_s);
		json_num(&w, "deg", m->pm[i].deg);
		json_num(&w, "delay", m->pm[i].delay_s);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_num(&w, "gm_db", m->gm_db);
	json_num(&w, "gm_ratio", m->gm_ratio);
	json_num(&w, "gm_freq", m->gm_w_rad_s);
	json_num(&w, "pm_deg", m->pm_deg);
	json_num(&w, "pm_freq", m->pm_w_rad_s);
	json_num(&w, "delay_margin", m->delay_margin_s);
	json_num(&w, "delay_margin_samples", m->delay_margin_samples);
	json_bool(&w, "closed_loop_stable", m->closed_loop_stable);
	json_str(&w, "stability_from", m->stability_from_poles ? "poles"
							       : "nyquist");
	json_int(&w, "closed_loop_unstable_poles", m->closed_loop_unstable_poles);
	json_bool(&w, "open_loop_unstable", m->open_loop_unstable);
	json_int(&w, "open_loop_unstable_poles", m->open_loop_unstable_poles);
	json_str(&w, "note", m->note);
	json_num(&w, "unstable_shorter_ts", band_tu > 0 ? band_tu : NAN);
	json_obj_close(&w);
	json_end(&w);
}

/* --max-memory of the command being run: the frequency grid memory
 * allowed (MB; 0 = the core's default). */
static double max_memory_mb;

static void grid_opts(fs_margins_opts *o)
{
	fs_margins_opts_default(o);
	if (max_memory_mb > 0)
		o->max_memory_mb = max_memory_mb;
}

/* Margins of l as a table on stdout (unless json is "-") and as JSON into
 * json (NULL: none), over a grid of n_points (0: the default 2000).
 * Returns a CLI exit code. */
int margins_report(fs_loop *l, const char *json, int n_points)
{
	fs_margins_opts o;
	grid_opts(&o);
	if (n_points > 0)
		o.n_points = n_points;
	fs_margins m;
	fs_error err;
	fs_status s = fs_margins_compute(l, &o, &m, &err);
	if (s)
		return cli_fail(s, err.msg);
	if (!m.closed_loop_stable)
		band_tu = 0; /* only a stable loop can be stable by aliasing */
	if (!json || strcmp(json, "-"))
		print_margins(l, &m);
	int rc = CLI_OK;
	if (json) {
		FILE *fp = cli_open_out(json);
		if (fp) {
			write_margins_json(fp, l, &m);
			rc = cli_close_out(fp) ? CLI_FAILURE : rc;
		} else {
			rc = CLI_FAILURE;
		}
	}
	fs_margins_clear(&m);
	return rc;
}

/* The longest stable sample period of the stand's loop, confirmed by time
 * simulations of the sampled loop either side of it. */
static int critical_report(const cli_loop_args *a)
{
	if (!a->preset)
		return cli_loop_bad(a, "--critical", "needs --preset P (the stand's own loop)");
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	double tc = 0, g_lo = 0, g_hi = 0;
	fs_status s = cfg ? cli_load_preset(a->preset, a->co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_standloop_critical_period(cfg, a->hold, a->delay_frac, a->crit_lo,
						 a->crit_hi, 1e-4, &tc, &err);
	if (!s)
		s = fs_standloop_simulate(cfg, 0.8 * tc, a->delay_frac * 0.8 * tc, 4000,
					  &g_lo, &err);
	if (!s)
		s = fs_standloop_simulate(cfg, 1.25 * tc, a->delay_frac * 1.25 * tc, 4000,
					  &g_hi, &err);
	free(cfg);
	if (s)
		return cli_fail(s, err.msg);
	bool to_stdout = a->co->json && !strcmp(a->co->json, "-");
	if (!to_stdout) {
		printf("stand loop sampled with hold %s, lag %.3g T\n",
		       fs_hold_name(a->hold), a->delay_frac);
		printf("  longest stable sample period  %.6g s (%.1f Hz): from the "
		       "closed-loop poles\n", tc, 1 / tc);
		printf("  time simulation, T = 0.8 T_c:  late/early |x0| = %.3g (%s)\n",
		       g_lo, g_lo < 1 ? "decays" : "does not decay");
		printf("  time simulation, T = 1.25 T_c: late/early |x0| = %.3g (%s)\n",
		       g_hi, g_hi > 1 ? "grows" : "does not grow");
	}
	if (a->co->json) {
		FILE *fp = cli_open_out(a->co->json);
		if (!fp)
			return CLI_FAILURE;
		json_writer w;
		json_begin(&w, fp);
		json_obj_open(&w, NULL);
		json_num(&w, "critical_ts", tc);
		json_num(&w, "critical_rate_hz", 1 / tc);
		json_num(&w, "growth_below", g_lo);
		json_num(&w, "growth_above", g_hi);
		json_bool(&w, "confirmed", g_lo < 1 && g_hi > 1);
		json_obj_close(&w);
		json_end(&w);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return g_lo < 1 && g_hi > 1 ? CLI_OK : CLI_CHECK_FAIL;
}

/* The loop as the live computer closes it (sampledloop.h): at live.rate
 * (or --ts) and live.delay_samples, its spectral radius and dominant pole,
 * the arming verdict, and with --critical LO:HI its critical period. */
static int live_report(const cli_loop_args *a)
{
	if (!a->preset)
		return cli_loop_bad(a, "--live", "needs --preset P");
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_sampledloop r;
	double tc = NAN;
	bool ok = false;
	char why[512] = "";
	fs_status s = cfg ? cli_load_preset(a->preset, a->co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	double h = a->have_ts ? a->ts : cfg ? 1 / cfg->live.rate_hz : 0;
	if (!s)
		s = fs_sampledloop_arming(cfg, a->preset, h, cfg->live.delay_samples, &r,
					  &ok, why, sizeof why, &err);
	fs_sampledloop_margin mg = {0, 0, -1};
	if (!s && ok)
		s = fs_sampledloop_margins(cfg, h, cfg->live.delay_samples, &mg, &err);
	fs_status sc = FS_OK;
	if (!s && a->critical) {
		sc = fs_sampledloop_critical(cfg, cfg->live.delay_samples, a->crit_lo,
					     a->crit_hi, 1e-5, &tc, &err);
		if (sc && sc != FS_ERR_RANGE)
			s = sc;
	}
	free(cfg);
	if (s)
		return cli_fail(s, err.msg);
	bool to_stdout = a->co->json && !strcmp(a->co->json, "-");
	if (!to_stdout) {
		printf("live loop: %s computer, T = %g s (%g Hz), delay %ld samples, "
		       "%d states\n", fs_live_computer_names[r.computer], r.h, 1 / r.h,
		       r.delay, r.dim);
		printf("  spectral radius   %.9f (worst at motor mass %.5g)\n", r.rho, r.mass);
		printf("  dominant pole     %.5g %+.5g i rad/s (%.5g Hz, growth %.4g /s)\n",
		       r.pole_re, r.pole_im, r.pole_im / (2 * M_PI), r.growth_per_s);
		printf("  %s\n", ok ? "stable: arming allowed" : why);
		if (ok && mg.gain_up < FS_SAMPLEDLOOP_GAIN_MAX)
			printf("  gain margin up    x %.5g (%+.3f dB)\n", mg.gain_up,
			       20 * log10(mg.gain_up));
		else if (ok)
			printf("  gain margin up    none up to x %g\n", FS_SAMPLEDLOOP_GAIN_MAX);
		if (ok && mg.gain_down > 1 / FS_SAMPLEDLOOP_GAIN_MAX)
			printf("  gain margin down  x %.5g (%+.3f dB)\n", mg.gain_down,
			       20 * log10(mg.gain_down));
		else if (ok)
			printf("  gain margin down  none down to x %g\n", 1 / FS_SAMPLEDLOOP_GAIN_MAX);
		if (ok && mg.delay_margin > 0)
			printf("  delay margin      %ld samples unknown to the computer make "
			       "it unstable\n", mg.delay_margin);
		else if (ok)
			printf("  delay margin      over %d samples\n", FS_SAMPLEDLOOP_DELAY_MAX);
		if (a->critical && !sc)
			printf("  critical period   %.6g s (%.1f Hz): from the sampled "
			       "loop's eigenvalues\n", tc, 1 / tc);
		else if (a->critical)
			printf("  critical period   none in %g ... %g s (%s there)\n",
			       a->crit_lo, a->crit_hi, tc == a->crit_lo ? "unstable" : "stable");
	}
	if (a->co->json) {
		FILE *fp = cli_open_out(a->co->json);
		if (!fp)
			return CLI_FAILURE;
		json_writer w;
		json_begin(&w, fp);
		json_obj_open(&w, NULL);
		json_str(&w, "computer", fs_live_computer_names[r.computer]);
		json_num(&w, "ts", r.h);
		json_int(&w, "delay_samples", r.delay);
		json_num(&w, "spectral_radius", r.rho);
		json_num(&w, "growth_per_s", r.growth_per_s);
		json_num(&w, "dominant_pole_re", r.pole_re);
		json_num(&w, "dominant_pole_im", r.pole_im);
		json_num(&w, "worst_mass", r.mass);
		json_bool(&w, "stable", r.stable);
		if (ok) {
			json_num(&w, "gain_margin_up", mg.gain_up);
			json_num(&w, "gain_margin_down", mg.gain_down);
			json_num(&w, "gm_up_db", 20 * log10(mg.gain_up));
			json_num(&w, "gm_down_db", 20 * log10(mg.gain_down));
			json_int(&w, "delay_margin_samples", mg.delay_margin);
		}
		if (!ok)
			json_str(&w, "refusal", why);
		if (a->critical && !sc) {
			json_num(&w, "critical_ts", tc);
			json_num(&w, "critical_rate_hz", 1 / tc);
		}
		json_obj_close(&w);
		json_end(&w);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return ok ? CLI_OK : CLI_CHECK_FAIL;
}

/* Eq. 8.2 as Kroeger states it: |J H| over frequency, and its largest. */
static int kroeger_report(const cli_loop_args *a)
{
	if (!a->preset)
		return cli_loop_bad(a, "--kroeger", "needs --preset P");
	enum { N = 400 };
	double w[N], ai[N], ag[N], ah[N], ajh[N];
	for (int k = 0; k < N; k++)
		w[k] = pow(10, -1 + 6.0 * k / (N - 1)); /* 0.1 .. 1e5 rad/s */
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, a->co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_standloop_kroeger(cfg, a->at, w, N, ai, ag, ah, ajh, &err);
	free(cfg);
	if (s)
		return cli_fail(s, err.msg);
	int worst = 0;
	for (int k = 1; k < N; k++)
		if (ajh[k] > ajh[worst])
			worst = k;
	printf("eq. 8.2, J H = K H I G / (K I G + 1), 0.1 .. 1e5 rad/s:\n");
	printf("  largest |J H| = %.5g at %.5g rad/s (%.4g Hz); %s\n", ajh[worst],
	       w[worst], w[worst] / (2 * M_PI),
	       ajh[worst] < 1 ? "below unity everywhere" : "reaches unity: Kroeger's "
	       "criterion fails there");
	printf("  there |I| = %.4g in/lbf, |G| = %.4g, |H| = %.4g\n", ai[worst],
	       ag[worst], ah[worst]);
	return CLI_OK;
}

/* margins --plot: the Bode diagram with the margins marked, as MATLAB's
 * margin(sys) draws it (loopfig.h; the same figure as bode --plot). */
static int margins_plot(const cli_loop_args *a, fs_loop *l)
{
	fs_margins_opts o;
	grid_opts(&o);
	if (a->points > 0)
		o.n_points = a->points;
	fs_margins m;
	fs_error err;
	fs_status s = fs_margins_compute(l, &o, &m, &err);
	if (s)
		return cli_fail(s, err.msg);
	loopfig_response r;
	int rc = loopfig_response_get(l, &o, m.w_lo_rad_s, m.w_hi_rad_s, 0.5, 1.0, 0,
				      0, &r);
	char subject[768];
	loopfig_subject(a, subject, sizeof subject);
	if (!rc)
		rc = loopfig_bode(a->co, subject, &m, &r);
	free(r.w);
	fs_margins_clear(&m);
	return rc;
}

static int cmd_margins(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l = NULL;
	int rc = cli_loop_parse(argc, argv, co, &a);
	if (!rc && a.live)
		return live_report(&a);
	if (!rc && a.critical)
		return critical_report(&a);
	if (!rc && a.kroeger)
		return kroeger_report(&a);
	if (!rc)
		rc = cli_loop_build(&a, &l);
	if (rc)
		return rc;
	max_memory_mb = a.max_memory_mb;
	band_tu = cli_loop_band(&a, &band_lo);
	rc = margins_report(l, co->json, a.points);
	if (!rc && co->plot)
		rc = margins_plot(&a, l);
	fs_loop_free(&l);
	return rc;
}

/* ---- nichols ------------------------------------------------------- */

static int write_nichols(const char *csv, const char *json, const double *w,
			 const double *g, const double *ph, int n)
{
	bool text = (!json || strcmp(json, "-")) && (!csv || strcmp(csv, "-"));
	if (text && !csv) {
		printf("%14s %12s %14s\n", "w [rad/s]", "gain [dB]", "phase [deg]");
		for (int i = 0; i < n; i++)
			printf("%14.7g %12.5f %14.5f\n", w[i], g[i], ph[i]);
	}
	if (csv) {
		FILE *fp = cli_open_out(csv);
		if (!fp)
			return CLI_FAILURE;
		fprintf(fp, "w_rad_s,gain_db,phase_deg\n");
		for (int i = 0; i < n; i++)
			fprintf(fp, "%.12g,%.12g,%.12g\n", w[i], g[i], ph[i]);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (json) {
		FILE *fp = cli_open_out(json);
		if (!fp)
			return CLI_FAILURE;
		json_writer jw;
		json_begin(&jw, fp);
		json_obj_open(&jw, NULL);
		const char *keys[3] = { "w_rad_s", "gain_db", "phase_deg" };
		const double *cols[3] = { w, g, ph };
		for (int c = 0; c < 3; c++) {
			json_arr_open(&jw, keys[c]);
			for (int i = 0; i < n; i++)
				json_num(&jw, NULL, cols[c][i]);
			json_arr_close(&jw);
		}
		json_obj_close(&jw);
		json_end(&jw);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return CLI_OK;
}

/* The figure's locus is refined until no step is over these (a mode with
 * zeta = 0.009 is drawn smooth, not as a polygon), in at most so many
 * points. */
#define NICHOLS_PLOT_DB 0.5
#define NICHOLS_PLOT_DEG 1.0
#define NICHOLS_PLOT_MAX 40000

/* The locus's point at frequency wl (rad/s), interpolated in log w; false
 * outside w[0] ... w[n-1]. */
static bool locus_at(const double *w, const double *g, const double *ph, size_t n,
		     double wl, double *x, double *y)
{
	for (size_t k = 0; k + 1 < n; k++)
		if (w[k] <= wl && wl <= w[k + 1]) {
			double u = (log(wl) - log(w[k])) / (log(w[k + 1]) - log(w[k]));
			*x = ph[k] + u * (ph[k + 1] - ph[k]);
			*y = g[k] + u * (g[k + 1] - g[k]);
			return isfinite(*x) && isfinite(*y);
		}
	return false;
}

/* The gain range of the figure: the locus's, but at most NICHOLS_PLOT_UP
 * dB over 0 dB (a mode of near-zero damping peaks hundreds of dB high and
 * would flatten the rest; its label gives its peak). */
#define NICHOLS_PLOT_UP 60.0
#define NICHOLS_PLOT_DOWN 120.0

/* Adds a label unless one is within 5 % of the axes' spans of it. */
static void add_apart(plot_panel *p, double x, double y, const char *t,
		      double xspan, double yspan)
{
	for (int i = 0; i < p->n_labels; i++)
		if (hypot((p->labels[i].x - x) / xspan, (p->labels[i].y - y) / yspan) < 0.05)
			return;
	plot_add_label(p, x, y, t);
}

/* Frequency labels: the resonant peaks of the gain (the lightly damped
 * modes, the highest four) first, then 1-2-5 steps in Hz (decades alone
 * over a wide range), none on top of another. */
static void nichols_labels(plot_panel *p, const double *w, const double *g,
			   const double *ph, size_t n, double xspan)
{
	double yspan = p->ymax > p->ymin ? p->ymax - p->ymin : 1;
	size_t peak[4];
	int np = 0;
	for (size_t i = 1; i + 1 < n; i++) {
		if (!(g[i] > g[i - 1] && g[i] >= g[i + 1]))
			continue;
		if (np == 4 && g[peak[3]] >= g[i])
			continue;
		int at = np < 4 ? np++ : 3;
		peak[at] = i;
		for (int k = at; k > 0 && g[peak[k]] > g[peak[k - 1]]; k--) {
			size_t t = peak[k];
			peak[k] = peak[k - 1];
			peak[k - 1] = t;
		}
	}
	for (int k = 0; k < np; k++) {
		char t[32];
		double y = g[peak[k]];
		if (y > p->ymax)
			snprintf(t, sizeof t, "%.3g Hz, %.0f dB", w[peak[k]] / (2 * M_PI), y);
		else
			snprintf(t, sizeof t, "%.3g Hz", w[peak[k]] / (2 * M_PI));
		add_apart(p, ph[peak[k]], fmin(y, p->ymax - 0.03 * yspan), t, xspan, yspan);
	}
	double f_lo = w[0] / (2 * M_PI), f_hi = w[n - 1] / (2 * M_PI);
	bool wide = f_hi / f_lo > 1e4;
	static const double steps[3] = {1, 2, 5};
	for (double dec = pow(10, floor(log10(f_lo))); dec <= f_hi; dec *= 10)
		for (int k = 0; k < (wide ? 1 : 3); k++) {
			double f = dec * steps[k], x, y;
			char t[32];
			snprintf(t, sizeof t, "%g Hz", f);
			if (f >= f_lo && f <= f_hi && locus_at(w, g, ph, n, 2 * M_PI * f, &x, &y) &&
			    y >= p->ymin && y <= p->ymax)
				add_apart(p, x, y, t, xspan, yspan);
		}
}

/* The locus as a Nichols chart: open-loop gain against phase, with the
 * critical point and frequency labels. */
static int nichols_plot(const cli_common *co, const char *subject, const double *w,
			const double *g, const double *ph, size_t n)
{
	if (!co->plot)
		return CLI_OK;
	char title[1024];
	snprintf(title, sizeof title, "%s: Nichols chart", subject);
	plot_figure fig = { .title = title, .n = 1 };
	fig.p[0] = (plot_panel){ .xlabel = "open-loop phase [deg]",
				 .ylabel = "open-loop gain [dB]" };
	plot_add(&fig.p[0], "L(jw)", ph, g, n, 1, PLOT_LINE);
	/* the critical point on the locus's own branch: -180 deg + k 360 */
	double lo = INFINITY, hi = -INFINITY, glo = INFINITY, ghi = -INFINITY;
	for (size_t i = 0; i < n; i++)
		if (isfinite(ph[i]) && isfinite(g[i])) {
			lo = fmin(lo, ph[i]), hi = fmax(hi, ph[i]);
			glo = fmin(glo, g[i]), ghi = fmax(ghi, g[i]);
		}
	if (isfinite(glo)) {
		glo = fmax(fmin(glo, -6), -NICHOLS_PLOT_DOWN);
		ghi = fmin(fmax(ghi, 6), NICHOLS_PLOT_UP);
		fig.p[0].ymin = glo - 0.05 * (ghi - glo);
		fig.p[0].ymax = ghi + 0.05 * (ghi - glo);
	}
	double c = -180;
	if (isfinite(lo)) {
		double mid = 0.5 * (lo + hi);
		c = -180 + 360 * round((mid + 180) / 360);
		if (c < lo - 180 || c > hi + 180)
			c = -180;
	}
	double cx[1] = { c }, cy[1] = { 0 };
	char cl[64];
	snprintf(cl, sizeof cl, "critical point (%g deg, 0 dB)", c);
	plot_add(&fig.p[0], cl, cx, cy, 1, 1, PLOT_POINTS);
	nichols_labels(&fig.p[0], w, g, ph, n, isfinite(lo) && hi > lo ? 1.1 * (hi - lo) : 360);
	return cli_plot(co, &fig);
}

/* Nichols locus of l over w_lo ... w_hi (0: the range margins scans). */
static int nichols_report(fs_loop *l, double w_lo, double w_hi, int n,
			  bool adaptive, const char *csv, const char *json,
			  const cli_common *co, const char *subject)
{
	fs_error err;
	fs_margins_opts o;
	grid_opts(&o);
	if (!(w_lo > 0) || !(w_hi > 0)) {
		fs_margins m;
		fs_status s = fs_margins_compute(l, &o, &m, &err);
		if (s)
			return cli_fail(s, err.msg);
		if (!(w_lo > 0))
			w_lo = m.w_lo_rad_s;
		if (!(w_hi > 0))
			w_hi = m.w_hi_rad_s;
		fs_margins_clear(&m);
	}
	if (adaptive || co->plot) {
		/* the figure's points: the n base points refined where the locus
		   turns fast (--adaptive prints these instead of the n) */
		double *w, *g, *ph;
		size_t m;
		fs_status s = fs_margins_nichols_adaptive(l, &o, w_lo, w_hi, n,
							  NICHOLS_PLOT_DB, NICHOLS_PLOT_DEG,
							  NICHOLS_PLOT_MAX, &w, &g, &ph, &m, &err);
		if (s)
			return cli_fail(s, err.msg);
		int rc = adaptive ? write_nichols(csv, json, w, g, ph, (int)m) : CLI_OK;
		if (!rc)
			rc = nichols_plot(co, subject, w, g, ph, m);
		free(w);
		if (rc || adaptive)
			return rc;
	}
	double *w = malloc(3 * (size_t)n * sizeof *w);
	if (!w)
		return cli_fail(FS_ERR_NOMEM, "nichols: out of memory");
	fs_status s = fs_margins_nichols_opts(l, &o, w_lo, w_hi, n, w, w + n,
					      w + 2 * n, &err);
	int rc = s ? cli_fail(s, err.msg)
		   : write_nichols(csv, json, w, w + n, w + 2 * n, n);
	free(w);
	return rc;
}

static int cmd_nichols(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l = NULL;
	int rc = cli_loop_parse(argc, argv, co, &a);
	if (!rc)
		rc = cli_loop_build(&a, &l);
	if (rc)
		return rc;
	if (co->csv && co->json && !strcmp(co->csv, "-") && !strcmp(co->json, "-")) {
		fs_loop_free(&l);
		return cli_loop_bad(&a, "--csv/--json", "only one of them can be '-'");
	}
	max_memory_mb = a.max_memory_mb;
	char subject[768] = "";
	if (co->plot)
		loopfig_subject(&a, subject, sizeof subject);
	rc = nichols_report(l, a.wmin, a.wmax,
			    a.points ? a.points : NICHOLS_POINTS, a.adaptive, co->csv,
			    co->json, co, subject);
	fs_loop_free(&l);
	return rc;
}


/* ---- the table rows (commands.c) ------------------------------------- */

static const cli_opt margins_options[] = {
	CLI_LOOP_OPTIONS,
	CLI_INT("--points", cli_loop_args, points, "N", 2, 10000000, 0,
		"expected a whole number of points, 2 ... 1e7",
		"frequencies scanned (default 2000)"),
	CLI_CALLBACK("--critical", "LO:HI", cli_loop_critical, "with --preset: the "
		     "longest stable sample period in LO ... HI s, confirmed by time "
		     "simulations"),
	CLI_NUMBER("--delay-frac", cli_loop_args, delay_frac, "F", 0, 0, 0, NULL,
		   "with --critical: a lag of F sample periods"),
	CLI_FLAG("--kroeger", cli_loop_args, kroeger, "with --preset: eq. 8.2's "
		 "|J H| over 0.1 ... 1e5 rad/s"),
	CLI_FLAG("--live", cli_loop_args, live, "with --preset: the exact sampled loop "
		 "of the live computer (live.computer, live.rate or --ts, "
		 "live.delay_samples)"),
	CLI_END
};

const cli_cmd cli_cmd_margins = {
	"margins", cmd_margins, CLI_LOOP_SYNOPSIS,
	"every gain/phase crossing, margins, closed-loop stability",
	margins_options, CLI_O_SET | CLI_O_JSON | CLI_O_PLOT, 0
};

static const cli_opt nichols_options[] = {
	CLI_LOOP_OPTIONS,
	CLI_INT("--points", cli_loop_args, points, "N", 2, 10000000, 0,
		"expected a whole number of points, 2 ... 1e7",
		"points on the locus (default 200)"),
	CLI_NUMBER("--wmin", cli_loop_args, wmin, "W", 0, 0, 0, NULL,
		   "lowest frequency, rad/s (default: the margins scan)"),
	CLI_NUMBER("--wmax", cli_loop_args, wmax, "W", 0, 0, 0, NULL,
		   "highest frequency, rad/s"),
	CLI_FLAG("--adaptive", cli_loop_args, adaptive, "print the figure's locus: "
		 "the N points refined until no step is over 0.5 dB or 1 deg"),
	CLI_END
};

const cli_cmd cli_cmd_nichols = {
	"nichols", cmd_nichols, CLI_LOOP_SYNOPSIS,
	"Nichols locus (gain, phase) of an open loop",
	nichols_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};
