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

#include "cli.h"
#include "json.h"
#include "loop.h"
#include "margins.h"
#include "rlocus.h"
#include "standloop.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define MAX_COEF 513      /* degree 512, loop.c's limit     */
#define NICHOLS_POINTS 200

static const char usage_margins[] =
	"flightstand margins (--num \"b_m ... b_0\" --den \"a_n ... a_0\" | "
	"--zpk \"z1,z2;p1,p2;k\" | --preset P [--set PATH=VALUE]... [--at T]) "
	"[--ts T [--zoh]] [--delay D] [--gain K] [--points N] [--json FILE]";
static const char usage_nichols[] =
	"flightstand nichols (--num ... --den ... | --zpk ...) [--ts T [--zoh]] "
	"[--delay D] [--gain K] [--points N] [--wmin W] [--wmax W] [--csv FILE] "
	"[--json FILE]";

#define MAX_SETS 64

typedef struct {
	const char *cmd, *num, *den, *zpk, *json, *csv, *preset;
	const char *sets[MAX_SETS];
	int n_sets;
	double ts, delay, gain, wmin, wmax, at;
	double crit_lo, crit_hi, delay_frac; /* --critical LO:HI, --delay-frac */
	double k_lo, k_hi;                   /* rlocus --gains LO:HI:N         */
	bool kroeger;                        /* --kroeger: eq. 8.2's |J H|     */
	int k_n;
	bool critical;
	bool have_ts, zoh;
	int points;
} loop_args;

static int bad(const loop_args *a, const char *opt, const char *msg)
{
	fprintf(stderr, "flightstand %s: %s%s%s\n", a->cmd, opt ? opt : "",
		opt ? ": " : "", msg);
	return CLI_BAD_INPUT;
}

/* ---- parsing ------------------------------------------------------- */

static int parse_number(const loop_args *a, const char *opt, const char *v,
			double *dst)
{
	char *end;
	*dst = strtod(v, &end);
	if (end == v || *end || !isfinite(*dst)) {
		fprintf(stderr, "flightstand %s: %s: expected a finite number, got "
			"'%s'\n", a->cmd, opt, v);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}


/* One complex entry of --zpk: "x", "yj", "x+yj", "x-j" (i also accepted). */
static bool parse_complex(const char *s, size_t len, double *re, double *im)
{
	char buf[128];
	if (len == 0 || len >= sizeof buf)
		return false;
	memcpy(buf, s, len);
	buf[len] = 0;
	char *e;
	double v = strtod(buf, &e);
	*re = 0, *im = 0;
	if (e == buf) { /* "j", "-j" */
		if ((buf[0] == '+' || buf[0] == '-') && (buf[1] == 'j' || buf[1] == 'i'))
			*im = buf[0] == '-' ? -1 : 1, e = buf + 2;
		else if (buf[0] == 'j' || buf[0] == 'i')
			*im = 1, e = buf + 1;
		else
			return false;
	} else if (*e == 'j' || *e == 'i') {
		*im = v, e++;
	} else if (*e == '+' || *e == '-') {
		*re = v;
		char *e2;
		double w = strtod(e, &e2);
		if (e2 == e + 1 || e2 == e) /* sign only: "1-j" */
			w = *e == '-' ? -1 : 1, e2 = e + 1;
		if (*e2 != 'j' && *e2 != 'i')
			return false;
		*im = w, e = e2 + 1;
	} else {
		*re = v;
	}
	return *e == 0 && isfinite(*re) && isfinite(*im);
}

/* A comma- or space-separated list of complex entries into pairs. */
static int parse_roots(const loop_args *a, const char *what, const char *s,
		       size_t len, double *v, int *n_out)
{
	int n = 0;
	size_t i = 0;
	while (i < len) {
		i += strspn(s + i, " \t,");
		if (i >= len)
			break;
		size_t t = strcspn(s + i, " \t,;");
		if (t > len - i)
			t = len - i;
		if (n == MAX_COEF) {
			fprintf(stderr, "flightstand %s: --zpk: more than %d %s\n",
				a->cmd, MAX_COEF, what);
			return CLI_BAD_INPUT;
		}
		if (!parse_complex(s + i, t, &v[2 * n], &v[2 * n + 1])) {
			fprintf(stderr, "flightstand %s: --zpk: %s entry %d '%.*s' is "
				"not a number; give re or re+imj, e.g. -1+2j\n",
				a->cmd, what, n + 1, (int)t, s + i);
			return CLI_BAD_INPUT;
		}
		n++;
		i += t;
	}
	*n_out = n;
	return CLI_OK;
}

static int build_zpk(const loop_args *a, fs_loop **l)
{
	const char *s1 = strchr(a->zpk, ';');
	const char *s2 = s1 ? strchr(s1 + 1, ';') : NULL;
	if (!s1 || !s2 || strchr(s2 + 1, ';'))
		return bad(a, "--zpk", "expected \"zeros;poles;gain\", e.g. "
			   "\";-1,-2+1j,-2-1j;10\" (empty zero list allowed)");
	static double z[2 * MAX_COEF], p[2 * MAX_COEF];
	int nz, np, rc = parse_roots(a, "zero", a->zpk, (size_t)(s1 - a->zpk), z,
				     &nz);
	if (!rc)
		rc = parse_roots(a, "pole", s1 + 1, (size_t)(s2 - s1 - 1), p, &np);
	double k;
	if (!rc)
		rc = parse_number(a, "--zpk (gain)", s2 + 1 + strspn(s2 + 1, " "), &k);
	if (rc)
		return rc;
	fs_error err;
	if (fs_loop_create_zpk(z, nz, p, np, k, l, &err))
		return bad(a, "--zpk", err.msg);
	return CLI_OK;
}

static int build_tf(const loop_args *a, fs_loop **l)
{
	static double num[MAX_COEF], den[MAX_COEF];
	int nn, nd;
	int rc = cli_parse_poly(a->cmd, "--num", a->num, num, MAX_COEF, 1, &nn);
	if (!rc)
		rc = cli_parse_poly(a->cmd, "--den", a->den, den, MAX_COEF, 1, &nd);
	if (rc)
		return rc;
	fs_error err;
	if (fs_loop_create_tf(num, nn, den, nd, l, &err))
		return bad(a, "--num/--den", err.msg);
	return CLI_OK;
}

/* The stand's own loop broken at the actuator command (standloop.h). */
static int build_preset(const loop_args *a, fs_loop **l)
{
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, a->sets, a->n_sets, NULL, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_standloop_create(cfg, a->at, l, &err);
	free(cfg);
	return s ? cli_fail(s, err.msg) : CLI_OK;
}

/* The loop of the arguments, sampled, delayed and scaled. */
static int build_loop(const loop_args *a, fs_loop **l)
{
	int rc = a->preset ? build_preset(a, l) : a->zpk ? build_zpk(a, l) : build_tf(a, l);
	if (rc)
		return rc;
	fs_error err;
	const char *opt = NULL;
	if (a->have_ts && fs_loop_set_sampling(*l, a->ts, a->zoh, &err))
		opt = "--ts";
	else if (fs_loop_set_delay(*l, a->delay, &err))
		opt = "--delay";
	else if (fs_loop_set_gain(*l, a->gain, &err))
		opt = "--gain";
	if (opt) {
		fs_loop_free(l);
		return err.status == FS_ERR_INPUT || err.status == FS_ERR_RANGE
			       ? bad(a, opt, err.msg)
			       : cli_fail(err.status, err.msg);
	}
	return CLI_OK;
}

static int option(loop_args *a, int argc, char **argv, int *i)
{
	const char *o = argv[*i];
	static const char *const takes[] = { "--num", "--den", "--zpk", "--ts",
		"--delay", "--gain", "--points", "--json", "--csv", "--wmin",
		"--wmax", "--preset", "--set", "--at", "--critical", "--delay-frac",
		"--gains" };
	bool value = false;
	for (size_t k = 0; k < sizeof takes / sizeof takes[0]; k++)
		value = value || !strcmp(o, takes[k]);
	if (value && *i + 1 >= argc)
		return bad(a, o, "needs a value");
	const char *v = value ? argv[++*i] : NULL;
	bool nichols = !strcmp(a->cmd, "nichols");
	if (!strcmp(o, "--num"))
		a->num = v;
	else if (!strcmp(o, "--den"))
		a->den = v;
	else if (!strcmp(o, "--zpk"))
		a->zpk = v;
	else if (!strcmp(o, "--preset"))
		a->preset = v;
	else if (!strcmp(a->cmd, "rlocus") && !strcmp(o, "--gains")) {
		char *e1, *e2, *e3;
		a->k_lo = strtod(v, &e1);
		a->k_hi = *e1 == ':' ? strtod(e1 + 1, &e2) : 0;
		long n = *e1 == ':' && *e2 == ':' ? strtol(e2 + 1, &e3, 10) : 0;
		if (!n || *e3 || n < 2 || n > 100000 || !(a->k_lo > 0) || !(a->k_hi > a->k_lo))
			return bad(a, o, "expected LO:HI:N with 0 < LO < HI, 2 <= N <= 100000");
		a->k_n = (int)n;
	} else if (!strcmp(a->cmd, "rlocus") && !strcmp(o, "--csv"))
		a->csv = v;
	else if (!strcmp(o, "--kroeger"))
		a->kroeger = true;
	else if (!strcmp(o, "--delay-frac"))
		return parse_number(a, o, v, &a->delay_frac);
	else if (!strcmp(o, "--critical")) {
		char *end;
		a->crit_lo = strtod(v, &end);
		a->critical = *end == ':' && (a->crit_hi = strtod(end + 1, &end), !*end) &&
			      a->crit_lo > 0 && a->crit_hi > a->crit_lo;
		if (!a->critical)
			return bad(a, o, "expected LO:HI sample periods in s, 0 < LO < HI");
	}
	else if (!strcmp(o, "--set") && a->n_sets < MAX_SETS)
		a->sets[a->n_sets++] = v;
	else if (!strcmp(o, "--at"))
		return parse_number(a, o, v, &a->at);
	else if (!strcmp(o, "--json"))
		a->json = v;
	else if (!strcmp(o, "--zoh"))
		a->zoh = true;
	else if (!strcmp(o, "--ts"))
		return a->have_ts = true, parse_number(a, o, v, &a->ts);
	else if (!strcmp(o, "--delay"))
		return parse_number(a, o, v, &a->delay);
	else if (!strcmp(o, "--gain"))
		return parse_number(a, o, v, &a->gain);
	else if (!strcmp(o, "--points")) {
		char *end;
		long n = strtol(v, &end, 10);
		if (end == v || *end || n < 2 || n > 10000000)
			return bad(a, o, "expected a whole number of points, 2 ... "
				   "1e7");
		a->points = (int)n;
	} else if (nichols && !strcmp(o, "--csv"))
		a->csv = v;
	else if (nichols && !strcmp(o, "--wmin"))
		return parse_number(a, o, v, &a->wmin);
	else if (nichols && !strcmp(o, "--wmax"))
		return parse_number(a, o, v, &a->wmax);
	else {
		fprintf(stderr, "flightstand %s: unexpected argument '%s' (usage: "
			"%s)\n", a->cmd, o, nichols ? usage_nichols : usage_margins);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}

static int parse_args(int argc, char **argv, loop_args *a)
{
	*a = (loop_args){ .cmd = argv[0], .gain = 1.0 };
	for (int i = 1; i < argc; i++) {
		int rc = option(a, argc, argv, &i);
		if (rc)
			return rc;
	}
	if ((a->zpk != NULL) + (a->num || a->den) + (a->preset != NULL) != 1)
		return bad(a, NULL, "give one of --num and --den, --zpk "
			   "\"zeros;poles;gain\", or --preset P");
	if (!a->zpk && !a->preset && (!a->num || !a->den))
		return bad(a, a->num ? "--den" : "--num", "missing (--num and "
			   "--den go together)");
	if (a->zoh && !a->have_ts && !a->critical)
		return bad(a, "--zoh", "needs --ts T (the sample period)");
	if (a->have_ts && !(a->ts > 0))
		return bad(a, "--ts", "the sample period must be > 0 s");
	if (a->delay < 0)
		return bad(a, "--delay", "the transport lag must be >= 0 s");
	if (a->wmin < 0 || a->wmax < 0 || (a->wmin > 0 && a->wmax > 0 &&
					   a->wmax <= a->wmin))
		return bad(a, "--wmin/--wmax", "give 0 < wmin < wmax (rad/s)");
	return CLI_OK;
}

/* ---- margins ------------------------------------------------------- */

static void print_loop(const fs_loop *l)
{
	if (fs_loop_is_sampled(l))
		printf("open loop: sampled, T = %g s (Nyquist %.6g rad/s)",
		       fs_loop_sample_period(l), M_PI / fs_loop_sample_period(l));
	else
		printf("open loop: continuous");
	if (fs_loop_delay(l) > 0)
		printf(", transport lag %g s", fs_loop_delay(l));
	printf("\n");
}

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
	if (isfinite(m->delay_margin_s) && sampled)
		printf("delay margin: %.6g s (%.4g samples)\n", m->delay_margin_s,
		       m->delay_margin_samples);
	else if (isfinite(m->delay_margin_s))
		printf("delay margin: %.6g s\n", m->delay_margin_s);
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
}

static void write_margins_json(FILE *fp, const fs_loop *l, const fs_margins *m)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_bool(&w, "sampled", fs_loop_is_sampled(l));
	json_num(&w, "ts", fs_loop_is_sampled(l) ? fs_loop_sample_period(l) : NAN);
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
	json_obj_close(&w);
	json_end(&w);
}

/* Margins of l as a table on stdout (unless json is "-") and as JSON into
 * json (NULL: none), over a grid of n_points (0: the default 2000).
 * Returns a CLI exit code. */
int margins_report(fs_loop *l, const char *json, int n_points)
{
	fs_margins_opts o;
	fs_margins_opts_default(&o);
	if (n_points > 0)
		o.n_points = n_points;
	fs_margins m;
	fs_error err;
	fs_status s = fs_margins_compute(l, &o, &m, &err);
	if (s)
		return cli_fail(s, err.msg);
	if (!json || strcmp(json, "-"))
		print_margins(l, &m);
	int rc = CLI_OK;
	if (json) {
		FILE *fp = cli_open_out(json);
		if (fp) {
			write_margins_json(fp, l, &m);
			cli_close_out(fp);
		} else {
			rc = CLI_FAILURE;
		}
	}
	fs_margins_clear(&m);
	return rc;
}

/* The longest stable sample period of the stand's loop, confirmed by time
 * simulations of the sampled loop either side of it. */
static int critical_report(const loop_args *a)
{
	if (!a->preset)
		return bad(a, "--critical", "needs --preset P (the stand's own loop)");
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	double tc = 0, g_lo = 0, g_hi = 0;
	fs_status s = cfg ? cli_load_preset(a->preset, a->sets, a->n_sets, NULL, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s)
		s = fs_standloop_critical_period(cfg, a->zoh, a->delay_frac, a->crit_lo,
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
	bool to_stdout = a->json && !strcmp(a->json, "-");
	if (!to_stdout) {
		printf("stand loop sampled %s a hold, lag %.3g T\n",
		       a->zoh ? "with" : "without", a->delay_frac);
		printf("  longest stable sample period  %.6g s (%.1f Hz): from the "
		       "closed-loop poles\n", tc, 1 / tc);
		printf("  time simulation, T = 0.8 T_c:  late/early |x0| = %.3g (%s)\n",
		       g_lo, g_lo < 1 ? "decays" : "does not decay");
		printf("  time simulation, T = 1.25 T_c: late/early |x0| = %.3g (%s)\n",
		       g_hi, g_hi > 1 ? "grows" : "does not grow");
	}
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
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
		cli_close_out(fp);
	}
	return g_lo < 1 && g_hi > 1 ? CLI_OK : CLI_CHECK_FAIL;
}

/* Eq. 8.2 as Kroeger states it: |J H| over frequency, and its largest. */
static int kroeger_report(const loop_args *a)
{
	if (!a->preset)
		return bad(a, "--kroeger", "needs --preset P");
	enum { N = 400 };
	double w[N], ai[N], ag[N], ah[N], ajh[N];
	for (int k = 0; k < N; k++)
		w[k] = pow(10, -1 + 6.0 * k / (N - 1)); /* 0.1 .. 1e5 rad/s */
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, a->sets, a->n_sets, NULL, cfg, &err)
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

int cmd_margins(int argc, char **argv)
{
	loop_args a;
	fs_loop *l = NULL;
	int rc = parse_args(argc, argv, &a);
	if (!rc && a.critical)
		return critical_report(&a);
	if (!rc && a.kroeger)
		return kroeger_report(&a);
	if (!rc)
		rc = build_loop(&a, &l);
	if (rc)
		return rc;
	rc = margins_report(l, a.json, a.points);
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
		cli_close_out(fp);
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
		cli_close_out(fp);
	}
	return CLI_OK;
}

/* Nichols locus of l over w_lo ... w_hi (0: the range margins scans). */
static int nichols_report(fs_loop *l, double w_lo, double w_hi, int n,
			  const char *csv, const char *json)
{
	fs_error err;
	if (!(w_lo > 0) || !(w_hi > 0)) {
		fs_margins m;
		fs_status s = fs_margins_compute(l, NULL, &m, &err);
		if (s)
			return cli_fail(s, err.msg);
		if (!(w_lo > 0))
			w_lo = m.w_lo_rad_s;
		if (!(w_hi > 0))
			w_hi = m.w_hi_rad_s;
		fs_margins_clear(&m);
	}
	double *w = malloc(3 * (size_t)n * sizeof *w);
	if (!w)
		return cli_fail(FS_ERR_NOMEM, "nichols: out of memory");
	fs_status s = fs_margins_nichols(l, w_lo, w_hi, n, w, w + n, w + 2 * n,
					 &err);
	int rc = s ? cli_fail(s, err.msg)
		   : write_nichols(csv, json, w, w + n, w + 2 * n, n);
	free(w);
	return rc;
}

int cmd_nichols(int argc, char **argv)
{
	loop_args a;
	fs_loop *l = NULL;
	int rc = parse_args(argc, argv, &a);
	if (!rc)
		rc = build_loop(&a, &l);
	if (rc)
		return rc;
	if (a.csv && a.json && !strcmp(a.csv, "-") && !strcmp(a.json, "-")) {
		fs_loop_free(&l);
		return bad(&a, "--csv/--json", "only one of them can be '-'");
	}
	rc = nichols_report(l, a.wmin, a.wmax,
			    a.points ? a.points : NICHOLS_POINTS, a.csv, a.json);
	fs_loop_free(&l);
	return rc;
}

/* ---- root locus ------------------------------------------------------ */

static void rlocus_text(const fs_rlocus *r)
{
	printf("root locus in the %s plane, %zu gains from %g to %g, %zu poles\n",
	       r->sampled ? "z" : "s", r->n_gains, r->gains[0],
	       r->gains[r->n_gains - 1], r->n_poles);
	printf("unstable poles: %d at the lowest gain, %d at the highest\n",
	       r->unstable[0], r->unstable[r->n_gains - 1]);
	for (size_t i = 0; i < r->n_cross; i++)
		printf("  gain %-12.6g a branch crosses %s at %.6g rad/s\n",
		       r->cross[i].gain,
		       r->cross[i].into_unstable ? "into instability" : "back to stability",
		       r->cross[i].freq);
	if (!r->n_cross)
		printf("  no branch crosses the stability boundary in this range\n");
}

static void rlocus_csv(FILE *fp, const fs_rlocus *r)
{
	fprintf(fp, "gain,pole,re,im\n");
	for (size_t g = 0; g < r->n_gains; g++)
		for (size_t i = 0; i < r->n_poles; i++)
			fprintf(fp, "%.10g,%zu,%.10g,%.10g\n", r->gains[g], i,
				r->re[g * r->n_poles + i], r->im[g * r->n_poles + i]);
}

static void rlocus_json(FILE *fp, const fs_rlocus *r)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "plane", r->sampled ? "z" : "s");
	json_arr_open(&w, "crossings");
	for (size_t i = 0; i < r->n_cross; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "gain", r->cross[i].gain);
		json_num(&w, "freq", r->cross[i].freq);
		json_bool(&w, "into_unstable", r->cross[i].into_unstable);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "points");
	for (size_t g = 0; g < r->n_gains; g++) {
		json_obj_open(&w, NULL);
		json_num(&w, "gain", r->gains[g]);
		json_int(&w, "unstable", r->unstable[g]);
		json_arr_open(&w, "poles");
		for (size_t i = 0; i < r->n_poles; i++) {
			json_obj_open(&w, NULL);
			json_num(&w, "re", r->re[g * r->n_poles + i]);
			json_num(&w, "im", r->im[g * r->n_poles + i]);
			json_obj_close(&w);
		}
		json_arr_close(&w);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

int cmd_rlocus(int argc, char **argv)
{
	loop_args a;
	fs_loop *l = NULL;
	int rc = parse_args(argc, argv, &a);
	if (!rc && !a.k_n)
		rc = bad(&a, "--gains", "missing: give LO:HI:N");
	if (!rc)
		rc = build_loop(&a, &l);
	if (rc)
		return rc;
	fs_rlocus r;
	fs_error err;
	fs_status s = fs_rlocus_compute(l, a.k_lo, a.k_hi, (size_t)a.k_n, 1e-6, &r, &err);
	fs_loop_free(&l);
	if (s)
		return cli_fail(s, err.msg);
	bool quiet = (a.json && !strcmp(a.json, "-")) || (a.csv && !strcmp(a.csv, "-"));
	if (!quiet)
		rlocus_text(&r);
	FILE *fp;
	if (a.csv && (fp = cli_open_out(a.csv))) {
		rlocus_csv(fp, &r);
		cli_close_out(fp);
	}
	if (a.json && (fp = cli_open_out(a.json))) {
		rlocus_json(fp, &r);
		cli_close_out(fp);
	}
	fs_rlocus_free(&r);
	return CLI_OK;
}
