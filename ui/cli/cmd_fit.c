/*
 * cmd_fit.c - `flightstand fit`: the Fourier series of unequally spaced x,y
 * points, printed like the 1965 WES program (seed 002, Appendix A): A(0) and
 * T, the amplitude / phase / Euler coefficient table, the TABULATION of the
 * fit at every input point and the maximum error.  Every number comes from
 * fourier.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "analysis/fourier.h"
#include "cli/json.h"

extern const cli_cmd cli_cmd_fit;

typedef struct {
	const char *path, *csv, *json;
	int terms;
	bool allow_aliasing;  /* --allow-aliasing: more terms than the limit */
	double period; /* 0 = the span */
} fit_args;

static int bad_arg(const char *msg, const char *what)
{
	char m[FS_PATH_MAX + 64];
	snprintf(m, sizeof m, "%s%s", msg, what ? what : "");
	return cli_usage_error(&cli_cmd_fit, m);
}

static int parse_terms(const char *v, int *terms)
{
	char *end;
	long n = strtol(v, &end, 10);
	if (end == v || *end || n < 1 || n > FS_FOURIER_MAX_TERMS) {
		fprintf(stderr, "flightstand fit: --terms '%s': expected an integer "
			"from 1 to %d\n", v, FS_FOURIER_MAX_TERMS);
		return CLI_BAD_INPUT;
	}
	*terms = (int)n;
	return CLI_OK;
}

static int parse_period(const char *v, double *p)
{
	char *end;
	*p = strtod(v, &end);
	if (end == v || *end || !isfinite(*p) || !(*p > 0)) {
		fprintf(stderr, "flightstand fit: --period '%s': expected a finite "
			"number > 0 (units of x)\n", v);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}

static int terms_cb(void *a, const char *opt, const char *v)
{
	(void)opt;
	return parse_terms(v, &((fit_args *)a)->terms);
}

static int period_cb(void *a, const char *opt, const char *v)
{
	(void)opt;
	return parse_period(v, &((fit_args *)a)->period);
}

static const cli_opt fit_options[] = {
	{ .name = "--terms", .type = CLI_T_CALLBACK, .cb = terms_cb, .arg = "N",
	  .flags = CLI_F_REQUIRED, .help = "harmonics in the series (required)" },
	CLI_CALLBACK("--period", "P", period_cb, "the period, in units of x "
		     "(default: the span of x)"),
	CLI_FLAG("--allow-aliasing", fit_args, allow_aliasing, "allow more terms "
		 "than half the points (with a warning)"),
	CLI_END
};

static int parse_args(int argc, char **argv, const cli_common *co,
		      fit_args *a)
{
	*a = (fit_args){ .csv = co->csv, .json = co->json };
	cli_list ops;
	int rc = cli_parse(&cli_cmd_fit, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return bad_arg("more than one points file: ", ops.v[1]);
	a->path = ops.n ? ops.v[0] : NULL;
	if (!a->path)
		return bad_arg("no points file given", NULL);
	if (!a->terms)
		return bad_arg("--terms N is required", NULL);
	return CLI_OK;
}

/* The 1965 listing: heading, A(0) T, coefficients, tabulation, error. */
static void print_listing(const fs_fourier *f, const char *path, size_t n)
{
	printf("%30sFOURIER SERIES CURVE FITTING\n\n", "");
	printf(" %s: %zu points (%zu in the period), %d terms\n\n", path, n,
	       fs_fourier_point_count(f), fs_fourier_terms(f));
	printf("%17s%16s\n", "A(0)", "T");
	printf("  %15.7E %15.7E\n\n", fs_fourier_a0(f), fs_fourier_period(f));
	printf("  %15s %15s %15s %15s %5s\n", "AMPL. COEFF.", "ANGLE (RAD)",
	       "A(N)", "B(N)", "N");
	for (int i = 1; i <= fs_fourier_terms(f); i++) {
		fs_fourier_term t;
		fs_fourier_term_get(f, i, &t);
		printf("  %15.7E %15.7E %15.7E %15.7E %5d\n", t.c, t.alpha, t.a,
		       t.b, i);
	}
	printf("\n%42sTABULATION\n\n", "");
	printf("  %15s %15s %15s %15s %9s\n", "X", "F(X)", "CAL F(X)", "ERROR",
	       "PERCENT");
	for (size_t k = 0; k < fs_fourier_point_count(f); k++) {
		fs_fourier_point p;
		fs_fourier_point_get(f, k, &p);
		printf("  %15.6E %15.6E %15.6E %15.6E ", p.x, p.y, p.fit, p.error);
		if (isnan(p.error_pct))
			printf("%9s\n", "--");
		else
			printf("%9.2f\n", p.error_pct);
	}
	printf("\n MAXIMUM ERROR = %.7E, %.2f%% of the height (max y - min y)\n",
	       fs_fourier_max_error(f), 100 * fs_fourier_max_error_rel_height(f));
	printf(" FULL SCALE ERROR = %.7E (max |error| / max |f(x)|, as the 1965 "
	       "program)\n", fs_fourier_max_error_rel_full_scale(f));
	printf(" f(t) = a0/2 + sum c_n sin(2 pi n t / T + alpha_n), alpha_n = "
	       "atan2(a_n, b_n)\n");
}

static void write_csv(FILE *fp, const fs_fourier *f)
{
	fprintf(fp, "x,y,fit,error,error_pct\n");
	for (size_t k = 0; k < fs_fourier_point_count(f); k++) {
		fs_fourier_point p;
		fs_fourier_point_get(f, k, &p);
		fprintf(fp, "%.17g,%.17g,%.17g,%.17g,", p.x, p.y, p.fit, p.error);
		if (isnan(p.error_pct))
			fprintf(fp, "nan\n");
		else
			fprintf(fp, "%.17g\n", p.error_pct);
	}
}

static void write_json(FILE *fp, const fs_fourier *f)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_num(&w, "a0", fs_fourier_a0(f));
	json_num(&w, "period", fs_fourier_period(f));
	json_num(&w, "origin", fs_fourier_origin(f));
	json_str(&w, "alpha_convention", "atan2(a, b), rad");
	json_arr_open(&w, "terms");
	for (int i = 1; i <= fs_fourier_terms(f); i++) {
		fs_fourier_term t;
		fs_fourier_term_get(f, i, &t);
		json_obj_open(&w, NULL);
		json_int(&w, "n", i);
		json_num(&w, "c", t.c);
		json_num(&w, "alpha", t.alpha);
		json_num(&w, "a", t.a);
		json_num(&w, "b", t.b);
		json_num(&w, "c_1965", t.c_1965);
		json_num(&w, "alpha_1965", t.alpha_1965);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "points");
	for (size_t k = 0; k < fs_fourier_point_count(f); k++) {
		fs_fourier_point p;
		fs_fourier_point_get(f, k, &p);
		json_obj_open(&w, NULL);
		json_num(&w, "x", p.x);
		json_num(&w, "y", p.y);
		json_num(&w, "fit", p.fit);
		json_num(&w, "error", p.error);
		json_num(&w, "error_pct", p.error_pct); /* null when y = 0 */
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_num(&w, "max_error", fs_fourier_max_error(f));
	json_num(&w, "max_error_rel_height", fs_fourier_max_error_rel_height(f));
	json_num(&w, "max_error_rel_full_scale",
		 fs_fourier_max_error_rel_full_scale(f));
	json_obj_close(&w);
	json_end(&w);
}

/* Writes one output file with writer fn; CLI_FAILURE if it cannot open. */
static int write_out(const char *path, const fs_fourier *f,
		     void (*fn)(FILE *, const fs_fourier *))
{
	FILE *fp = cli_open_out(path);
	if (!fp)
		return CLI_FAILURE;
	fn(fp, f);
	return cli_close_out(fp);
}

static int cmd_fit(int argc, char **argv, const cli_common *co)
{
	fit_args a;
	int rc = parse_args(argc, argv, co, &a);
	if (rc)
		return rc;
	double *x, *y;
	size_t n;
	fs_error err;
	fs_status s = fs_fourier_load_csv(a.path, &x, &y, &n, &err);
	if (s) /* an unreadable points file is bad input, like a preset's */
		return cli_fail(s == FS_ERR_IO ? FS_ERR_INPUT : s, err.msg);
	fs_fourier *f = NULL;
	s = fs_fourier_create(x, y, n, a.terms, a.period, &f, &err);
	free(x);
	free(y);
	if (s)
		return cli_fail(s, err.msg);
	int lim = fs_fourier_term_limit(f);
	if (a.terms > lim) {
		fprintf(stderr, "flightstand fit: %s --terms %d: above %d, half the "
			"%zu points in the period, the terms are not determined by "
			"the points (the 1965 program took at most 52 terms for 100 "
			"points); give --terms %d or fewer%s\n", a.path, a.terms, lim,
			fs_fourier_point_count(f), lim,
			a.allow_aliasing ? " (going on: --allow-aliasing)"
					 : ", or --allow-aliasing");
		if (!a.allow_aliasing) {
			fs_fourier_free(&f);
			return CLI_BAD_INPUT;
		}
	}
	bool to_stdout = (a.csv && !strcmp(a.csv, "-")) ||
			 (a.json && !strcmp(a.json, "-"));
	if (!to_stdout)
		print_listing(f, a.path, n);
	if (a.csv)
		rc = write_out(a.csv, f, write_csv);
	if (a.json && !rc)
		rc = write_out(a.json, f, write_json);
	fs_fourier_free(&f);
	return rc;
}

const cli_cmd cli_cmd_fit = {
	"fit", cmd_fit, "POINTS.csv",
	"Fourier series of unequally spaced x,y points (seed 002 App. A)",
	fit_options, CLI_O_CSV | CLI_O_JSON, CLI_C_USAGE_IN_ERRORS
};
