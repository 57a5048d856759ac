/*
 * cmd_routh.c - `flightstand routh`: the Routh–Hurwitz array of a polynomial
 * given on the command line, or of the Appendix B two-mass quartic (eq. 6.18,
 * M1 = 1800/386, M2 = 200/386, K = 5e5, C = 15) with its conditions
 * 6.19–6.22, with the special cases, the right-half-plane count and the
 * cross-check against the roots.  Every number comes from routh.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "analysis/modes.h"
#include "analysis/routh.h"

/* Appendix B properties (lb-sec^2/in, lb/in, lb-sec/in). */
#define APPB_M1 (1800.0 / 386.0)
#define APPB_M2 (200.0 / 386.0)
#define APPB_K 5e5
#define APPB_C 15.0

extern const cli_cmd cli_cmd_routh;

typedef struct {
	double lo, hi;
	int n;
} grid_range;

typedef struct {
	const char *poly, *json, *csv, *preset;
	const cli_common *co;
	bool appb, scale, no_scale, have_sk, have_sc, map, no_stab;
	double sk, sc;
	grid_range skr, scr; /* --sk-range, --sc-range: the stability map */
} routh_args;

static int bad_arg(const char *msg, const char *what)
{
	fprintf(stderr, "flightstand routh: %s%s\n", msg, what ? what : "");
	return CLI_BAD_INPUT;
}


static int parse_number(const char *opt, const char *v, double *dst)
{
	char *end;
	*dst = strtod(v, &end);
	if (end == v || *end || !isfinite(*dst)) {
		fprintf(stderr, "flightstand routh: %s: expected a finite number, got "
			"'%s'\n", opt, v);
		return CLI_BAD_INPUT;
	}
	return CLI_OK;
}

static int parse_range(const char *opt, const char *v, grid_range *r)
{
	char *e1, *e2, *e3;
	r->lo = strtod(v, &e1);
	if (*e1 == ':') {
		r->hi = strtod(e1 + 1, &e2);
		if (*e2 == ':') {
			long n = strtol(e2 + 1, &e3, 10);
			if (!*e3 && n >= 1 && n <= 1000 && isfinite(r->lo) &&
			    isfinite(r->hi) && e2 != e1 + 1) {
				r->n = (int)n;
				return CLI_OK;
			}
		}
	}
	fprintf(stderr, "flightstand routh: %s '%s': expected START:STOP:N with "
		"1 <= N <= 1000\n", opt, v);
	return CLI_BAD_INPUT;
}

static double grid_at(const grid_range *r, int i)
{
	return r->n == 1 ? r->lo : r->lo + (r->hi - r->lo) * i / (r->n - 1);
}

static int sk_cb(void *ud, const char *o, const char *v)
{
	routh_args *a = ud;
	a->have_sk = true;
	return parse_number(o, v, &a->sk);
}

static int sc_cb(void *ud, const char *o, const char *v)
{
	routh_args *a = ud;
	a->have_sc = true;
	return parse_number(o, v, &a->sc);
}

static int range_cb(void *ud, const char *o, const char *v)
{
	routh_args *a = ud;
	a->map = true;
	return parse_range(o, v, !strcmp(o, "--sk-range") ? &a->skr : &a->scr);
}

static const cli_opt routh_options[] = {
	CLI_STRING("--poly", routh_args, poly, "\"c_n ... c_0\"", "the polynomial, "
		   "highest power first"),
	CLI_STRING("--preset", routh_args, preset, "P", "the same as the PRESET "
		   "operand: det(sI - A) of the preset's linearised stand"),
	CLI_FLAG("--no-stabilizer", routh_args, no_stab, "with --preset: without its "
		 "stabilizer"),
	CLI_FLAG("--appb", routh_args, appb, "Kroeger's Appendix B quartic (two "
		 "masses, a spring, a damper)"),
	CLI_CALLBACK("--sk", "X", sk_cb, "with --appb: the stabilizer coefficient "
		     "S_k (eq. 6.18)"),
	CLI_CALLBACK("--sc", "Y", sc_cb, "with --appb: the stabilizer coefficient "
		     "S_c (eq. 6.18)"),
	CLI_FLAG("--no-scale", routh_args, no_scale, "build the array on the "
		 "unscaled polynomial (s not scaled by omega0)"),
	CLI_CALLBACK("--sk-range", "A:B:N", range_cb, "with --appb and --sc-range: "
		     "the stability map"),
	CLI_CALLBACK("--sc-range", "A:B:N", range_cb, "with --appb and --sk-range: "
		     "the stability map"),
	CLI_END
};

static int parse_args(int argc, char **argv, const cli_common *co,
		      routh_args *a)
{
	*a = (routh_args){ .co = co, .json = co->json, .csv = co->csv };
	cli_list ops;
	int rc = cli_parse(&cli_cmd_routh, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n == 1 && !a->preset) /* routh PRESET, as --preset P */
		a->preset = ops.v[0];
	else if (ops.n) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[0]);
		return cli_usage_error(&cli_cmd_routh, msg);
	}
	a->scale = !a->no_scale;
	if (co->sets.n && !a->preset)
		return bad_arg("--set needs a PRESET (it changes a preset field)", NULL);
	if ((a->poly != NULL) + (a->preset != NULL) + a->appb != 1)
		return bad_arg("give exactly one of a PRESET, --poly \"c_n ... c_0\" "
			       "and --appb", NULL);
	if (a->map && (!a->appb || !a->skr.n || !a->scr.n))
		return bad_arg("the stability map needs --appb with both --sk-range "
			       "and --sc-range", NULL);
	if (a->appb && !a->map && (!a->have_sk || !a->have_sc))
		return bad_arg("--appb needs --sk X and --sc Y (the stabilizer "
			       "coefficients of eq. 6.12)", NULL);
	if (!a->appb && (a->have_sk || a->have_sc))
		return bad_arg("--sk and --sc go with --appb", NULL);
	return CLI_OK;
}

static void print_array(const fs_routh *r)
{
	int n = fs_routh_degree(r);
	printf("Routh array (s = %.6g sigma, each row divided by its largest "
	       "magnitude)\n", fs_routh_omega0(r));
	const double *fc = fs_routh_first_column(r);
	for (int i = 0; i <= n; i++) {
		bool change = i > 0 && (fc[i] > 0) != (fc[i - 1] > 0);
		printf("  s^%-3d %c |", n - i, fc[i] > 0 ? '+' : '-');
		for (int j = 0; j < fs_routh_row_length(r, i); j++)
			printf(" %13.6g", fs_routh_element(r, i, j));
		for (int k = 0; k < fs_routh_special_count(r); k++) {
			fs_routh_special sp = fs_routh_special_case(r, k);
			if (sp.row == i)
				printf("  [%s]", fs_routh_kind_name(sp.kind));
		}
		printf("%s\n", change ? "  <- sign change" : "");
	}
}

/* When the array and the roots disagree the array's count is not an
 * answer (rounding in a deep array, s^64 + 1 gives 22 for 32): the headline
 * is the roots' count, marked, and the command exits 3 (docs/robustness.md). */
static bool reliable(const fs_routh *r)
{
	return fs_routh_consistent(r) || fs_routh_root_rhp(r) < 0;
}

static void print_summary(const fs_routh *r)
{
	int n = fs_routh_degree(r);
	if (!reliable(r))
		printf("right half plane: %d root%s, %d on the imaginary axis, from "
		       "the polynomial's roots; the Routh array below disagrees "
		       "and is NOT reliable here (exit 3)\n", fs_routh_root_rhp(r),
		       fs_routh_root_rhp(r) == 1 ? "" : "s", fs_routh_root_imag_axis(r));
	printf("first column: %d sign change%s -> %d root%s in the right half "
	       "plane, %d on the imaginary axis%s\n", fs_routh_sign_changes(r),
	       fs_routh_sign_changes(r) == 1 ? "" : "s", fs_routh_rhp(r),
	       fs_routh_rhp(r) == 1 ? "" : "s", fs_routh_imag_axis(r),
	       reliable(r) ? "" : " (unreliable)");
	for (int k = 0; k < fs_routh_special_count(r); k++) {
		fs_routh_special sp = fs_routh_special_case(r, k);
		if (sp.kind == FS_ROUTH_EPSILON)
			printf("special case: row s^%d: zero first element replaced "
			       "by epsilon (limit epsilon -> 0+)\n", n - sp.row);
		else
			printf("special case: row s^%d: row of zeros replaced by "
			       "dA/ds, A(s) from row s^%d\n", n - sp.row, n - sp.row + 1);
	}
	printf("roots (check: %d right half plane, %d imaginary axis):\n",
	       fs_routh_root_rhp(r), fs_routh_root_imag_axis(r));
	for (int i = 0; i < fs_routh_root_count(r); i++) {
		double re, im;
		fs_routh_root(r, i, &re, &im);
		printf("  %14.7g %+14.7gi\n", re, im);
	}
	if (!fs_routh_consistent(r))
		printf("warning: %s\n", fs_routh_warning(r));
}

static void print_appb(const routh_args *a, const fs_routh_kroeger_cond *k)
{
	static const char *eq[4] = { "6.19 n1 > 0", "6.20 n2 - n3/n1 > 0",
				     "6.21 n3 - n1 n4/m1 > 0", "6.22 n4 > 0" };
	const double val[4] = { k->n[0], k->m1, k->m3, k->n[3] };
	printf("Appendix B quartic (eq. 6.18), M1 = 1800/386, M2 = 200/386, K = %g, "
	       "C = %g, S_k = %g, S_c = %g\n", APPB_K, APPB_C, a->sk, a->sc);
	printf("  r^4 %+.8g r^3 %+.8g r^2 %+.8g r %+.8g\n", k->n[0], k->n[1],
	       k->n[2], k->n[3]);
	for (int i = 0; i < 4; i++)
		printf("  %-24s %14.7g  %s\n", eq[i], val[i],
		       k->holds[i] ? "holds" : "FAILS");
	printf("  conditions 6.19-6.22: %s\n", k->stable ? "all hold (stable)"
							: "not all hold (unstable)");
}

static void write_kroeger(json_writer *w, const routh_args *a,
			  const fs_routh_kroeger_cond *k)
{
	json_obj_open(w, "kroeger");
	json_num(w, "sk", a->sk);
	json_num(w, "sc", a->sc);
	json_arr_open(w, "n");
	for (int i = 0; i < 4; i++)
		json_num(w, NULL, k->n[i]);
	json_arr_close(w);
	json_num(w, "m1", k->m1);
	json_num(w, "m3", k->m3);
	json_bool(w, "eq_6_19", k->holds[0]);
	json_bool(w, "eq_6_20", k->holds[1]);
	json_bool(w, "eq_6_21", k->holds[2]);
	json_bool(w, "eq_6_22", k->holds[3]);
	json_bool(w, "stable", k->stable);
	json_obj_close(w);
}

static void write_json(FILE *fp, const fs_routh *r, const routh_args *a,
		       const fs_routh_kroeger_cond *k)
{
	int n = fs_routh_degree(r);
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_int(&w, "degree", n);
	json_num(&w, "omega0", fs_routh_omega0(r));
	json_arr_open(&w, "rows");
	for (int i = 0; i <= n; i++) {
		json_arr_open(&w, NULL);
		for (int j = 0; j < fs_routh_row_length(r, i); j++)
			json_num(&w, NULL, fs_routh_element(r, i, j));
		json_arr_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "first_column");
	for (int i = 0; i <= n; i++)
		json_num(&w, NULL, fs_routh_first_column(r)[i]);
	json_arr_close(&w);
	json_int(&w, "sign_changes", fs_routh_sign_changes(r));
	/* the answer: the array's when it is reliable, else the roots' */
	json_int(&w, "rhp", reliable(r) ? fs_routh_rhp(r) : fs_routh_root_rhp(r));
	json_int(&w, "imag_axis", reliable(r) ? fs_routh_imag_axis(r)
					     : fs_routh_root_imag_axis(r));
	json_bool(&w, "array_reliable", reliable(r));
	json_int(&w, "array_rhp", fs_routh_rhp(r));
	json_int(&w, "array_imag_axis", fs_routh_imag_axis(r));
	json_arr_open(&w, "special_cases");
	for (int i = 0; i < fs_routh_special_count(r); i++) {
		fs_routh_special sp = fs_routh_special_case(r, i);
		json_obj_open(&w, NULL);
		json_int(&w, "row", sp.row);
		json_int(&w, "power", n - sp.row);
		json_str(&w, "kind", fs_routh_kind_name(sp.kind));
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_arr_open(&w, "roots");
	for (int i = 0; i < fs_routh_root_count(r); i++) {
		double re, im;
		fs_routh_root(r, i, &re, &im);
		json_obj_open(&w, NULL);
		json_num(&w, "re", re);
		json_num(&w, "im", im);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_bool(&w, "consistent", fs_routh_consistent(r));
	json_str(&w, "warning", fs_routh_warning(r));
	if (k)
		write_kroeger(&w, a, k);
	json_obj_close(&w);
	json_end(&w);
}

static int output(const fs_routh *r, const routh_args *a,
		  const fs_routh_kroeger_cond *k)
{
	bool text = !a->json || strcmp(a->json, "-");
	if (text) {
		if (k)
			print_appb(a, k);
		print_array(r);
		print_summary(r);
	}
	int rc = CLI_OK;
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, r, a, k);
		rc = cli_close_out(fp);
	}
	if (!rc && !reliable(r)) {
		fprintf(stderr, "flightstand routh: no trustworthy count: the Routh "
			"array gives %d right-half-plane roots, the polynomial's roots "
			"%d (%d on the imaginary axis), reported as the answer; at this "
			"order or conditioning double precision decides neither\n",
			fs_routh_rhp(r), fs_routh_root_rhp(r), fs_routh_root_imag_axis(r));
		rc = CLI_FAILURE;
	}
	return rc;
}

/* The S_k x S_c map of conditions 6.19-6.22 (Appendix B): a CSV and a
 * character map (+ stable, - unstable) on stdout. */
static int stability_map(const routh_args *a)
{
	FILE *fp = a->csv ? cli_open_out(a->csv) : NULL;
	if (a->csv && !fp)
		return CLI_FAILURE;
	if (fp)
		fprintf(fp, "sk,sc,n1,n2,n3,n4,c6_19,c6_20,c6_21,c6_22,stable\n");
	bool text = !a->csv || strcmp(a->csv, "-");
	if (text)
		printf("Appendix B stability (eqs. 6.19-6.22): rows S_k, columns S_c "
		       "%g..%g; + stable, - unstable\n", a->scr.lo, a->scr.hi);
	for (int i = 0; i < a->skr.n; i++) {
		double sk = grid_at(&a->skr, i);
		if (text)
			printf("  S_k %9.5f  ", sk);
		for (int j = 0; j < a->scr.n; j++) {
			double sc = grid_at(&a->scr, j);
			fs_routh_kroeger_cond k;
			if (fs_routh_kroeger_conditions(sk, sc, APPB_M1, APPB_M2, APPB_K,
							APPB_C, &k)) {
				cli_abort_out(fp);
				fprintf(stderr, "flightstand routh: bad S_k, S_c %g, %g\n", sk, sc);
				return CLI_BAD_INPUT;
			}
			if (fp)
				fprintf(fp, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%d,%d,%d,%d\n",
					sk, sc, k.n[0], k.n[1], k.n[2], k.n[3], k.holds[0],
					k.holds[1], k.holds[2], k.holds[3], k.stable);
			if (text)
				putchar(k.stable ? '+' : '-');
		}
		if (text)
			putchar('\n');
	}
	return fp ? cli_close_out(fp) : CLI_OK;
}

/* det(sI - A) of the linearised stand with the motor mass at its initial
 * value (modes.h), with or without its stabilizer. */
static int preset_poly(const routh_args *a, double *c, int *nc)
{
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, a->co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	int deg = 0;
	if (!s) {
		if (a->no_stab)
			cfg->stabilizer.enabled = false;
		s = fs_modes_charpoly(cfg, FS_MODE_STAND, 0.0, 1e-6,
				      FS_ROUTH_MAX_DEGREE, c, &deg, &err);
	}
	free(cfg);
	if (s)
		return cli_fail(s, err.msg);
	*nc = deg + 1;
	return CLI_OK;
}

static int cmd_routh(int argc, char **argv, const cli_common *co)
{
	routh_args a;
	int rc = parse_args(argc, argv, co, &a);
	if (rc)
		return rc;
	if (a.map)
		return stability_map(&a);
	static double c[FS_ROUTH_MAX_DEGREE + 1];
	int nc = 5;
	fs_routh_kroeger_cond k;
	if (a.poly) {
		rc = cli_parse_poly("routh", "--poly", a.poly, c, FS_ROUTH_MAX_DEGREE + 1, 2, &nc);
		if (rc)
			return rc;
	} else if (a.preset) {
		rc = preset_poly(&a, c, &nc);
		if (rc)
			return rc;
	} else {
		fs_status s = fs_routh_kroeger_quartic(a.sk, a.sc, APPB_M1, APPB_M2,
						       APPB_K, APPB_C, c);
		if (!s)
			s = fs_routh_kroeger_conditions(a.sk, a.sc, APPB_M1, APPB_M2,
							APPB_K, APPB_C, &k);
		if (s)
			return cli_fail(s, "routh: Appendix B quartic: bad parameters");
	}
	fs_routh_opts o;
	fs_routh_opts_default(&o);
	o.scale = a.scale;
	fs_routh *r;
	fs_error err;
	fs_status s = fs_routh_create_opts(c, nc - 1, &o, &r, &err);
	if (s) {
		char msg[FS_ERROR_MSG_MAX + 16];
		snprintf(msg, sizeof msg, "%s%s", a.poly ? "--poly: " : "", err.msg);
		return cli_fail(s, msg);
	}
	rc = output(r, &a, a.appb ? &k : NULL);
	fs_routh_free(&r);
	return rc;
}

const cli_cmd cli_cmd_routh = {
	"routh", cmd_routh,
	"PRESET [{--set}]... [{--no-stabilizer}] | {--poly} | {--appb} {--sk} "
	"{--sc} [{--no-scale}] [{--json}] | {--appb} {--sk-range} {--sc-range} "
	"[{--csv}]",
	"Routh-Hurwitz array, RHP count, special cases (eqs. 6.18-6.24)",
	routh_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV, 0
};
