/*
 * cmd_tsti.c - `flightstand tsti`: the Thrust Spectral Transient Intensity
 * of a thrust curve (Kroeger Chapter X, eq. 10.5, Appendix C) over a grid of
 * stand natural frequencies, its 1.1-1.9 band beside Kroeger's estimate
 * (eq. 10.13), and the error budget of eq. 8.5 with the lowest frequency
 * that meets a target.  Every number comes from tsti.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "model/preset.h"
#include "model/thrust.h"
#include "analysis/tsti.h"

#define TWO_PI 6.28318530717958647692
#define MAX_POINTS 100000

extern const cli_cmd cli_cmd_tsti;

typedef struct {
	const char *curve, *csv, *json, *motor;
	fs_units units;          /* of the curve (lbf-in-s, or the preset's) */
	double impulse, burn_s;  /* the curve's total impulse, burn time     */
	const cli_common *co;
	double zeta, rated;
	double lo, hi; /* grid, Hz */
	int n;
	bool log, explicit_log, have_grid;
	fs_interp interp;
	bool budget, have_target;
	fs_tsti_budget b;
	double target;
} tsti_args;

typedef struct {
	size_t n;
	double *wn, *y, *tp;
	fs_tsti_cross band_r[2];
	double band_wn[2]; /* 1.9 (lo) and 1.1 (hi) crossings, rad/s */
	fs_tsti_eq_10_13 k;
	fs_tsti_cross min_r;
	double min_wn;
} tsti_result;

static int bad(const char *opt, const char *msg, const char *val)
{
	fprintf(stderr, "flightstand tsti: %s: %s%s%s\n", opt, msg,
		val ? " " : "", val ? val : "");
	return CLI_BAD_INPUT;
}

static int parse_num(const char *opt, const char *v, double *dst)
{
	char *end;
	*dst = strtod(v, &end);
	if (end == v || *end || !isfinite(*dst))
		return bad(opt, "expected a finite number, got", v);
	return CLI_OK;
}

static int parse_grid(const char *opt, const char *v, double scale,
		      tsti_args *a)
{
	char *e1, *e2, *e3;
	double lo = strtod(v, &e1), hi = NAN;
	long n = 0;
	if (*e1 == ':' && e1 != v) {
		hi = strtod(e1 + 1, &e2);
		if (*e2 == ':' && e2 != e1 + 1)
			n = strtol(e2 + 1, &e3, 10);
		if (n && *e3)
			n = 0;
	}
	if (!(n >= 1 && n <= MAX_POINTS && isfinite(lo) && isfinite(hi) &&
	      lo > 0 && hi >= lo && (n == 1 || hi > lo)))
		return bad(opt, "expected START:STOP:N with 0 < START < STOP and "
			   "1 <= N <= 100000 (START = STOP when N = 1), got", v);
	if (a->have_grid)
		return bad(opt, "give one grid, --fn or --wn", NULL);
	a->lo = lo * scale;
	a->hi = hi * scale;
	a->n = (int)n;
	a->have_grid = true;
	return CLI_OK;
}

/* One "key=value" of --budget: the key's index (0..4) into *seen's bits. */
static int budget_term(const char *item, tsti_args *a, int *seen)
{
	static const char *const keys[5] = { "ef", "ea", "em", "mu", "target" };
	double *dst[5] = { &a->b.eps_f, &a->b.eps_a, &a->b.eps_m, &a->b.mu,
			   &a->target };
	const char *eq = strchr(item, '=');
	for (int k = 0; eq && k < 5; k++) {
		if (strncmp(item, keys[k], (size_t)(eq - item)) ||
		    strlen(keys[k]) != (size_t)(eq - item))
			continue;
		char *end;
		*dst[k] = strtod(eq + 1, &end);
		if (end == eq + 1 || *end || !isfinite(*dst[k]) || *dst[k] < 0)
			return bad("--budget", "expected a finite number >= 0 in",
				   item);
		*seen |= 1 << k;
		return CLI_OK;
	}
	return bad("--budget", "unknown term (ef, ea, em, mu, target):", item);
}

static int parse_budget(const char *v, tsti_args *a)
{
	char buf[512];
	if (strlen(v) >= sizeof buf)
		return bad("--budget", "value too long", NULL);
	strcpy(buf, v);
	int seen = 0;
	for (char *save, *t = strtok_r(buf, ",", &save); t;
	     t = strtok_r(NULL, ",", &save)) {
		int r = budget_term(t, a, &seen);
		if (r)
			return r;
	}
	if ((seen & 15) != 15)
		return bad("--budget", "needs ef=, ea=, em= and mu= (target= "
			   "optional), got", v);
	a->budget = true;
	a->have_target = seen & 16;
	return CLI_OK;
}

static int parse_option(void *ud, const char *o, const char *v)
{
	tsti_args *a = ud;
	if (!strcmp(o, "--log")) {
		a->log = a->explicit_log = true;
		return CLI_OK;
	}
	if (!strcmp(o, "--zeta")) {
		int rc = parse_num(o, v, &a->zeta);
		return rc ? rc : a->zeta < 0 ? bad(o, "must be >= 0, got", v) : 0;
	}
	if (!strcmp(o, "--rated")) {
		int rc = parse_num(o, v, &a->rated);
		return rc ? rc : a->rated <= 0 ? bad(o, "must be > 0, got", v) : 0;
	}
	if (!strcmp(o, "--fn"))
		return parse_grid(o, v, 1.0, a);
	if (!strcmp(o, "--wn"))
		return parse_grid(o, v, 1 / TWO_PI, a);
	if (!strcmp(o, "--budget"))
		return parse_budget(v, a);
	if (!strcmp(o, "--interp")) {
		/* the names of thrust.interp, from the core's one table */
		const char *const *names = fs_preset_choices("thrust.interp");
		for (int i = 0; names && names[i]; i++)
			if (!strcmp(v, names[i]))
				return a->interp = (fs_interp)i, CLI_OK;
		return bad(o, "expected linear or steffen, got", v);
	}
	return CLI_FAILURE;
}

static const cli_opt tsti_options[] = {
	CLI_CALLBACK("--zeta", "Z", parse_option, "the stand's damping ratio (default 0)"),
	CLI_CALLBACK("--fn", "START:STOP:N", parse_option, "natural frequencies, Hz "
		     "(default 1:1000:200, log)"),
	CLI_CALLBACK("--wn", "START:STOP:N", parse_option, "natural frequencies, rad/s"),
	CLI_CALLBACK("--log", NULL, parse_option, "space an explicit grid "
		     "logarithmically"),
	CLI_CALLBACK("--rated", "T", parse_option, "the rated thrust the intensity is "
		     "divided by (default: peak)"),
	CLI_CALLBACK("--interp", "linear|steffen", parse_option, "interpolation of the "
		     "curve (default linear)"),
	CLI_STRING("--motor", tsti_args, motor, "NAME", "the motor of a multi-motor "
		   ".eng file"),
	CLI_CALLBACK("--budget", "ef=E,ea=E,em=E,mu=M[,target=E]", parse_option,
		     "the error budget of eq. 8.5 and the lowest frequency meeting target"),
	CLI_END
};

static int parse_args(int argc, char **argv, const cli_common *co,
		      tsti_args *a)
{
	*a = (tsti_args){ .lo = 1, .hi = 1000, .n = 200, .log = true,
			  .interp = FS_INTERP_LINEAR, .co = co, .csv = co->csv,
			  .json = co->json };
	cli_list ops;
	int rc = cli_parse(&cli_cmd_tsti, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return bad(ops.v[1], "a second curve; give one CURVE", NULL);
	a->curve = ops.n ? ops.v[0] : NULL;
	if (!a->curve) {
		char syn[2048];
		cli_synopsis(&cli_cmd_tsti, syn, sizeof syn);
		fprintf(stderr, "flightstand tsti: CURVE: missing; flightstand tsti %s\n", syn);
		return CLI_BAD_INPUT;
	}
	if (a->have_grid && !a->explicit_log)
		a->log = false; /* an explicit grid is linear unless --log */
	if (a->have_target && !a->budget)
		return bad("--budget", "target needs the budget terms", NULL);
	return CLI_OK;
}

/* ---- loading ------------------------------------------------------------ */

/* The curve in lbf-in-s (a file is converted: .eng is in N), or a
 * preset's in its model's units. */
static fs_status load_curve(tsti_args *a, fs_thrust **th, fs_error *err)
{
	a->units = FS_UNITS_LBF_IN_S;
	fs_status s = cli_load_curve(a->curve, a->motor, a->interp, a->co,
				     &a->units, th, err);
	a->impulse = s ? NAN : fs_thrust_total_impulse(*th);
	a->burn_s = s ? NAN : fs_thrust_burn_time(*th);
	return s;
}

/* ---- computing -------------------------------------------------------------- */

static double grid_hz(const tsti_args *a, size_t i)
{
	if (a->n == 1)
		return a->lo;
	double u = (double)i / (a->n - 1);
	return a->log ? a->lo * pow(a->hi / a->lo, u) : a->lo + (a->hi - a->lo) * u;
}

static fs_status compute(fs_tsti *ts, const tsti_args *a, tsti_result *r,
			 fs_error *err)
{
	r->n = (size_t)a->n;
	for (size_t i = 0; i < r->n; i++) {
		r->wn[i] = TWO_PI * grid_hz(a, i);
		fs_status s = fs_tsti_eval(ts, r->wn[i], &r->y[i], &r->tp[i], err);
		if (s)
			return s;
	}
	const double level[2] = { FS_TSTI_BAND_LO_LEVEL, FS_TSTI_BAND_HI_LEVEL };
	for (int k = 0; k < 2; k++) {
		fs_status s = fs_tsti_crossing(ts, r->wn, r->y, r->n, level[k],
					       &r->band_r[k], &r->band_wn[k], err);
		if (s)
			return s;
		if (r->band_r[k] != FS_TSTI_CROSS_FOUND)
			r->band_wn[k] = NAN;
	}
	fs_tsti_kroeger_band(ts, &r->k);
	r->min_wn = NAN;
	if (a->have_target)
		return fs_tsti_min_wn(ts, r->wn, r->y, r->n, &a->b, a->target,
				      &r->min_r, &r->min_wn, err);
	return FS_OK;
}

/* ---- output ------------------------------------------------------------------- */

/* A band edge as text: the frequency, or why there is none (never a
 * bare "nan"). */
static const char *edge_text(fs_tsti_cross c, double wn, double level,
			     char *buf, size_t n)
{
	if (c == FS_TSTI_CROSS_FOUND)
		snprintf(buf, n, "%.6g", wn / TWO_PI);
	else if (c == FS_TSTI_CROSS_ABOVE)
		snprintf(buf, n, "(TSTI above %g already at the grid's top)", level);
	else
		snprintf(buf, n, "(TSTI never reaches %g on the grid)", level);
	return buf;
}

static void print_table(const tsti_args *a, const fs_tsti *ts,
			const tsti_result *r)
{
	const char *F = fs_units_name(a->units, "force");
	printf("TSTI of %s: zeta = %g, T_rated = %g %s (peak %g %s)\n", a->curve,
	       a->zeta, fs_tsti_rated(ts), F, fs_tsti_peak(ts), F);
	printf("total impulse %.5g %s, burn time %.5g s (above %g %% of peak)\n",
	       a->impulse, fs_units_name(a->units, "force*s"), a->burn_s,
	       100 * FS_BURN_FRACTION);
	printf("%14s %12s %14s%s\n", "fn_hz", "tsti", "t_peak_s",
	       a->budget ? "        eps_max" : "");
	for (size_t i = 0; i < r->n; i++) {
		printf("%14.6g %12.8f %14.8g", r->wn[i] / TWO_PI, r->y[i], r->tp[i]);
		if (a->budget)
			printf(" %14.6g", fs_tsti_eps_max(&a->b, r->y[i]));
		putchar('\n');
	}
	char e0[64], e1[64];
	printf("band (TSTI %g -> %g, from the top down): %s .. %s Hz\n",
	       FS_TSTI_BAND_LO_LEVEL, FS_TSTI_BAND_HI_LEVEL,
	       edge_text(r->band_r[0], r->band_wn[0], FS_TSTI_BAND_LO_LEVEL, e0,
			 sizeof e0),
	       edge_text(r->band_r[1], r->band_wn[1], FS_TSTI_BAND_HI_LEVEL, e1,
			 sizeof e1));
	printf("eq. 10.13: tau = T_max / (dT/dt)_max = %.6g s: %.6g .. %.6g Hz\n",
	       r->k.tau_s, r->k.lo_hz, r->k.hi_hz);
	if (a->have_target) {
		printf("eq. 8.5: eps_max <= %g needs TSTI <= %.6g: ", a->target,
		       fs_tsti_allowed(&a->b, a->target));
		if (r->min_r == FS_TSTI_CROSS_ABOVE)
			printf("not met even at %.6g Hz\n", r->wn[r->n - 1] / TWO_PI);
		else
			printf("fn >= %.6g Hz%s\n", r->min_wn / TWO_PI,
			       r->min_r == FS_TSTI_CROSS_BELOW
				       ? " (the whole grid passes)" : "");
	}
}

static void write_json(FILE *fp, const tsti_args *a, const fs_tsti *ts,
		       const tsti_result *r)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "curve", a->curve);
	json_num(&w, "zeta", a->zeta);
	json_num(&w, "t_rated", fs_tsti_rated(ts));
	json_num(&w, "total_impulse", a->impulse);
	json_num(&w, "burn_time", a->burn_s);
	json_str(&w, "force_unit", fs_units_name(a->units, "force"));
	json_str(&w, "impulse_unit", fs_units_name(a->units, "force*s"));
	json_arr_open(&w, "points");
	for (size_t i = 0; i < r->n; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "fn_hz", r->wn[i] / TWO_PI);
		json_num(&w, "tsti", r->y[i]);
		json_num(&w, "t_peak", r->tp[i]);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_open(&w, "band");
	json_num(&w, "lo_hz", r->band_wn[0] / TWO_PI);
	json_num(&w, "hi_hz", r->band_wn[1] / TWO_PI);
	json_num(&w, "lo_level", FS_TSTI_BAND_LO_LEVEL);
	json_num(&w, "hi_level", FS_TSTI_BAND_HI_LEVEL);
	json_obj_close(&w);
	json_obj_open(&w, "eq_10_13");
	json_num(&w, "tau_s", r->k.tau_s);
	json_num(&w, "dtdt_max", r->k.dtdt_max);
	json_num(&w, "lo_hz", r->k.lo_hz);
	json_num(&w, "hi_hz", r->k.hi_hz);
	json_obj_close(&w);
	if (a->budget) {
		json_obj_open(&w, "budget");
		json_num(&w, "eps_f", a->b.eps_f);
		json_num(&w, "eps_a", a->b.eps_a);
		json_num(&w, "eps_m", a->b.eps_m);
		json_num(&w, "mu", a->b.mu);
		json_arr_open(&w, "points");
		for (size_t i = 0; i < r->n; i++) {
			json_obj_open(&w, NULL);
			json_num(&w, "fn_hz", r->wn[i] / TWO_PI);
			json_num(&w, "eps_max", fs_tsti_eps_max(&a->b, r->y[i]));
			json_obj_close(&w);
		}
		json_arr_close(&w);
		if (a->have_target) {
			json_num(&w, "target", a->target);
			json_num(&w, "tsti_allowed", fs_tsti_allowed(&a->b, a->target));
		}
		json_num(&w, "min_fn_hz", r->min_wn / TWO_PI);
		json_obj_close(&w);
	}
	json_obj_close(&w);
	json_end(&w);
}

static void write_csv(FILE *fp, const tsti_args *a, const tsti_result *r)
{
	fprintf(fp, "fn_hz,tsti,t_peak%s\n", a->budget ? ",eps_max" : "");
	for (size_t i = 0; i < r->n; i++) {
		fprintf(fp, "%.17g,%.17g,%.17g", r->wn[i] / TWO_PI, r->y[i], r->tp[i]);
		if (a->budget)
			fprintf(fp, ",%.17g", fs_tsti_eps_max(&a->b, r->y[i]));
		fputc('\n', fp);
	}
}

/* TSTI against the stand's natural frequency, with the band levels. */
static int plot(const tsti_args *a, const tsti_result *r)
{
	if (!a->co->plot)
		return CLI_OK;
	double *fn = malloc(sizeof *fn * (r->n ? r->n : 1));
	if (!fn)
		return cli_fail(FS_ERR_NOMEM, "tsti: out of memory");
	for (size_t i = 0; i < r->n; i++)
		fn[i] = r->wn[i] / TWO_PI;
	char title[FS_PATH_MAX + 64];
	snprintf(title, sizeof title, "TSTI of %s, zeta = %g", a->curve, a->zeta);
	plot_figure fig = { .title = title, .n = 1 };
	fig.p[0] = (plot_panel){ .xlabel = "stand natural frequency f_n [Hz]",
				 .ylabel = "TSTI (peak response / rated thrust)",
				 .xlog = a->log };
	plot_add(&fig.p[0], "TSTI", fn, r->y, r->n, 1, PLOT_LINE);
	double lx[2] = { fn[0], fn[r->n ? r->n - 1 : 0] };
	double l1[2] = { FS_TSTI_BAND_HI_LEVEL, FS_TSTI_BAND_HI_LEVEL };
	double l2[2] = { FS_TSTI_BAND_LO_LEVEL, FS_TSTI_BAND_LO_LEVEL };
	char b1[48], b2[48];
	snprintf(b1, sizeof b1, "band level %g", FS_TSTI_BAND_HI_LEVEL);
	snprintf(b2, sizeof b2, "band level %g", FS_TSTI_BAND_LO_LEVEL);
	plot_add(&fig.p[0], b1, lx, l1, 2, 1, PLOT_DASHED);
	plot_add(&fig.p[0], b2, lx, l2, 2, 1, PLOT_DASHED);
	int rc = cli_plot(a->co, &fig);
	free(fn);
	return rc;
}

static int emit(const tsti_args *a, const fs_tsti *ts, const tsti_result *r)
{
	bool to_stdout = (a->json && !strcmp(a->json, "-")) ||
			 (a->csv && !strcmp(a->csv, "-"));
	if (!to_stdout)
		print_table(a, ts, r);
	if (a->csv) {
		FILE *fp = cli_open_out(a->csv);
		if (!fp)
			return CLI_FAILURE;
		write_csv(fp, a, r);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, a, ts, r);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return CLI_OK;
}

static int cmd_tsti(int argc, char **argv, const cli_common *co)
{
	tsti_args a;
	int rc = parse_args(argc, argv, co, &a);
	if (rc)
		return rc;
	fs_error err;
	fs_error_clear(&err);
	fs_thrust *th = NULL;
	fs_tsti *ts = NULL;
	tsti_result r = { 0 };
	fs_status s = load_curve(&a, &th, &err);
	if (s == FS_ERR_IO) /* a CURVE that cannot be read is bad input */
		return fprintf(stderr, "flightstand tsti: %s\n", err.msg),
		       CLI_BAD_INPUT;
	if (!s)
		s = fs_tsti_create(th, &ts, &err);
	if (!s)
		s = fs_tsti_set_zeta(ts, a.zeta, &err);
	if (!s)
		s = fs_tsti_set_rated(ts, a.rated, &err);
	if (!s) {
		r.wn = calloc(3 * (size_t)a.n, sizeof *r.wn);
		if (!r.wn)
			s = fs_error_set(&err, FS_ERR_NOMEM, "tsti: out of memory");
	}
	if (!s) {
		r.y = r.wn + a.n;
		r.tp = r.y + a.n;
		s = compute(ts, &a, &r, &err);
	}
	rc = s ? cli_fail(s, err.msg) : emit(&a, ts, &r);
	if (!rc)
		rc = plot(&a, &r);
	free(r.wn);
	fs_tsti_free(&ts);
	fs_thrust_free(&th);
	return rc;
}

const cli_cmd cli_cmd_tsti = {
	"tsti", cmd_tsti,
	"CURVE.csv|CURVE.eng|PRESET.yaml [{--set}]... [{--zeta}] [{--fn} | {--wn}]",
	"thrust spectral transient intensity, band vs eq. 10.13, eq. 8.5 budget",
	tsti_options, CLI_O_SET | CLI_O_CSV | CLI_O_JSON | CLI_O_PLOT, 0
};
