/*
 * cmd_stabilizer.c - `flightstand stabilizer`: the stabilizer-damper constants
 * for an operating frequency Omega and a vehicle-plus-motor mass M_vm, for
 * Kroeger's S_k = 1.5, zeta = 1 (the quintic 6.62, eqs. 6.63-6.73) or any
 * S_k > 1, zeta > 0 (beta* of eq. 6.42, the Figure 6-7 quartic); and, with
 * --scheme, a frequency sweep of one energy-dissipation scheme (eqs. 6.37,
 * 6.42, 6.48, 6.49; Tables C-1 to C-4).  With a PRESET (or --preset P),
 * Omega, M_vm, S_k and zeta are the preset's damper's unless given.  Every
 * number comes from the core.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/json.h"
#include "model/stabilizer.h"

extern const cli_cmd cli_cmd_stabilizer;

/* A --beta START:STOP:N sweep, evenly spaced, N >= 1. */
typedef struct {
	double lo, hi;
	int n;
} beta_range;

typedef struct {
	double omega, mvm, sk, zeta;
	bool have_omega, have_mvm, have_sk, have_zeta;
	const char *json, *csv, *scheme, *preset;
	beta_range beta;
} stab_args;

static int bad_arg(const char *opt, const char *msg, const char *v)
{
	fprintf(stderr, "flightstand stabilizer: %s: %s%s%s\n", opt, msg,
		v ? v : "", v ? "'" : "");
	return CLI_BAD_INPUT;
}

static int bad_number(const char *opt, const char *v)
{
	fprintf(stderr, "flightstand stabilizer: %s: expected a number, got '%s'\n",
		opt, v);
	return CLI_BAD_INPUT;
}

static bool parse_double(const char *s, double *out)
{
	char *end;
	*out = strtod(s, &end);
	return end != s && !*end && isfinite(*out);
}

/* "START:STOP:N" with START, STOP >= 0 and 1 <= N <= 100000. */
static int parse_beta(const char *v, beta_range *r)
{
	char buf[128];
	if (strlen(v) >= sizeof buf)
		return bad_arg("--beta", "too long: '", v);
	strcpy(buf, v);
	char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
	if (!c2)
		return bad_arg("--beta", "expected START:STOP:N (e.g. 0.2:2:10), got '", v);
	*c1 = *c2 = '\0';
	char *end;
	long n = strtol(c2 + 1, &end, 10);
	if (!parse_double(buf, &r->lo) || !parse_double(c1 + 1, &r->hi) ||
	    end == c2 + 1 || *end || n < 1 || n > 100000 || r->lo < 0 || r->hi < 0)
		return bad_arg("--beta", "need START, STOP >= 0 and an integer "
			       "1 <= N <= 100000, got '", v);
	r->n = (int)n;
	return CLI_OK;
}

static int number_cb(void *ud, const char *o, const char *v)
{
	stab_args *a = ud;
	double *dst = !strcmp(o, "--omega") ? &a->omega : !strcmp(o, "--mvm") ? &a->mvm
		      : !strcmp(o, "--sk") ? &a->sk : &a->zeta;
	if (!parse_double(v, dst))
		return bad_number(o, v);
	a->have_omega |= dst == &a->omega;
	a->have_mvm |= dst == &a->mvm;
	a->have_sk |= dst == &a->sk;
	a->have_zeta |= dst == &a->zeta;
	return CLI_OK;
}

static int beta_cb(void *ud, const char *o, const char *v)
{
	(void)o;
	return parse_beta(v, &((stab_args *)ud)->beta) ? CLI_BAD_INPUT : CLI_OK;
}

static const cli_opt stabilizer_options[] = {
	CLI_CALLBACK("--omega", "W", number_cb, "the operating frequency Omega, "
		     "rad/s (default 20)"),
	CLI_CALLBACK("--mvm", "M", number_cb, "the vehicle-plus-motor mass M_vm "
		     "(default 5.698)"),
	CLI_CALLBACK("--sk", "S", number_cb, "the stabilizer coefficient S_k "
		     "(default 1.5)"),
	CLI_CALLBACK("--zeta", "Z", number_cb, "the damping ratio (default 1)"),
	CLI_STRING("--scheme", stab_args, scheme, "6.37|6.42|6.48|6.49", "an "
		   "energy-dissipation scheme of Appendix C instead of the design"),
	CLI_CALLBACK("--beta", "START:STOP:N", beta_cb, "with --scheme: the "
		     "frequency ratios (default 0.2:2:10, the rows of Tables C-1 to C-4)"),
	CLI_STRING("--preset", stab_args, preset, "P", "the same as the PRESET "
		   "operand"),
	CLI_END
};

/* Omega, M_vm, S_k and zeta of the preset's damper, where no option gave
 * them. */
static int from_preset(stab_args *a, const cli_common *co)
{
	fs_config *cfg = malloc(sizeof *cfg);
	fs_error err;
	fs_status s = cfg ? cli_load_preset(a->preset, co, cfg, &err)
			  : fs_error_set(&err, FS_ERR_NOMEM, "out of memory");
	if (!s && cfg->stabilizer.kind != FS_STAB_DAMPER)
		s = fs_error_set(&err, FS_ERR_INPUT, "%s: stabilizer.kind is simple: "
				 "the design is the damper's (give a preset with "
				 "stabilizer.kind: damper, or --omega and --mvm)",
				 a->preset);
	if (!s) {
		const fs_stab_spec *st = &cfg->stabilizer;
		if (!a->have_omega)
			a->omega = st->omega;
		if (!a->have_mvm && !a->scheme)
			a->mvm = fs_config_mvm(cfg);
		if (!a->have_sk)
			a->sk = st->sk;
		if (!a->have_zeta)
			a->zeta = st->zeta;
	}
	int rc = s ? cli_fail(s, err.msg) : CLI_OK;
	free(cfg);
	return rc;
}

static int parse_args(int argc, char **argv, stab_args *a, const cli_common *co)
{
	cli_list ops;
	int rc = cli_parse(&cli_cmd_stabilizer, argc, argv, a, &ops);
	if (rc)
		return rc;
	if (ops.n == 1 && !a->preset)
		a->preset = ops.v[0];
	else if (ops.n) {
		char msg[FS_PATH_MAX + 32];
		snprintf(msg, sizeof msg, "unexpected argument '%s'", ops.v[0]);
		return cli_usage_error(&cli_cmd_stabilizer, msg);
	}
	if (co->sets.n && !a->preset)
		return bad_arg("--set", "needs a PRESET (it changes a preset field)", NULL);
	if (a->preset && (rc = from_preset(a, co)))
		return rc;
	if (a->json && a->csv && !strcmp(a->json, "-") && !strcmp(a->csv, "-"))
		return bad_arg("--csv", "--csv and --json cannot both be '-'", NULL);
	return CLI_OK;
}

/* --- design ------------------------------------------------------------- */

static bool is_kroeger(const fs_stab_design *d)
{
	return d->sk == 1.5 && d->zeta == 1.0;
}

static void print(const fs_stab_design *d)
{
	const fs_stab_unit *u = &d->unit;
	bool kr = is_kroeger(d);
	printf("stabilizer-damper, S_k = %g, zeta = %g (eqs. 6.62-6.73)\n", d->sk, d->zeta);
	if (kr)
		printf("  Omega = %g rad/s, M_vm = %g, a = sqrt(3) Omega = %.5f rad/s\n",
		       d->omega, d->mvm, d->a);
	else
		printf("  Omega = %g rad/s, M_vm = %g, a = Omega/beta* = %.5f rad/s\n",
		       d->omega, d->mvm, d->a);
	printf("  beta*   = %.5f        (max dissipation of 6.42, eq. 6.50)\n",
	       u->beta_star);
	printf("  u       = %.5f a      (eq. 6.63)\n", u->u_over_a);
	printf("  b^2     = %.5f a^2    (eq. 6.64)\n", u->b2_over_a2);
	printf("  K       = %.5f Omega^2 M_vm = %.4f\n", d->k / (d->omega * d->omega * d->mvm), d->k);
	printf("  M_s     = %.5f M_vm = %.5f\n", d->ms / d->mvm, d->ms);
	if (kr) {
		printf("  C       = %.4f   (C/M_s = %.4f = 2 sqrt(3) Omega)\n", d->c, d->c / d->ms);
		printf("  F_out   = %.4f (x_in - 2/3 x_s) = %.4f x_in - %.4f x_s\n",
		       d->fout_coef, d->fout_coef, d->k);
	} else {
		printf("  C       = %.4f   (C/M_s = %.4f = 2 zeta a)\n", d->c, d->c / d->ms);
		printf("  F_out   = %.4f (x_in - x_s/S_k) = %.4f x_in - %.4f x_s\n",
		       d->fout_coef, d->fout_coef, d->k);
	}
	printf("          (%.5f Omega^2 M_vm)\n", d->fout_coef / (d->omega * d->omega * d->mvm));
	printf("  x_s''   = %.4f (x_in - x_s) - %.4f x_s'\n", d->a * d->a, d->c / d->ms);
	printf("  roots of 6.54 (units of a):");
	for (int i = 0; i < 4; i++)
		printf(" %.5f%+.5fi", u->roots_re[i], u->roots_im[i]);
	printf("\n");
}

static void write_json(FILE *fp, const fs_stab_design *d)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_num(&w, "omega", d->omega);
	json_num(&w, "mvm", d->mvm);
	json_num(&w, "sk", d->sk);
	json_num(&w, "zeta", d->zeta);
	json_num(&w, "beta_star", d->unit.beta_star);
	json_num(&w, "u_over_a", d->unit.u_over_a);
	json_num(&w, "b2_over_a2", d->unit.b2_over_a2);
	json_num(&w, "a", d->a);
	json_num(&w, "k", d->k);
	json_num(&w, "ms", d->ms);
	json_num(&w, "c", d->c);
	json_num(&w, "fout_coef", d->fout_coef);
	json_num(&w, "fout_coef_per_omega2_mvm", d->fout_coef / (d->omega * d->omega * d->mvm));
	json_arr_open(&w, "roots");
	for (int i = 0; i < 4; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "re", d->unit.roots_re[i]);
		json_num(&w, "im", d->unit.roots_im[i]);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

static int run_design(const stab_args *a)
{
	if (a->csv)
		return bad_arg("--csv", "only with --scheme (the design has no series)", NULL);
	if (a->beta.n)
		return bad_arg("--beta", "only with --scheme", NULL);
	if (a->sk <= 1)
		return bad_arg("--sk", "the damper needs S_k > 1 (eq. 6.22)", NULL);
	if (a->zeta <= 0)
		return bad_arg("--zeta", "the damper needs zeta > 0", NULL);
	if (a->omega <= 0)
		return bad_arg("--omega", "must be a positive frequency in rad/s", NULL);
	if (a->mvm <= 0)
		return bad_arg("--mvm", "must be a positive mass", NULL);
	fs_stab_design d;
	fs_error err;
	fs_status s = fs_stabilizer_design(a->omega, a->mvm, a->sk, a->zeta, &d, &err);
	if (s)
		return cli_fail(s, err.msg);
	if (!a->json || strcmp(a->json, "-"))
		print(&d);
	if (a->json) {
		FILE *fp = cli_open_out(a->json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, &d);
		return cli_close_out(fp);
	}
	return CLI_OK;
}

/* --- scheme sweep ------------------------------------------------------- */

static const char *const table_of[FS_STAB_N_SCHEMES] = {
	"Table C-1, Figure 6-6", "Table C-2, Figure 6-7",
	"Table C-3, Figure 6-8", "Table C-4, Figure 6-6 with M_s = 0"
};

typedef struct {
	fs_stab_scheme scheme;
	double sk, zeta;
	int n;
	double *beta, *re, *im;
} sweep;

static double beta_at(const beta_range *r, int i)
{
	return r->n == 1 ? r->lo : r->lo + (r->hi - r->lo) * i / (r->n - 1);
}

static void print_sweep(const sweep *s)
{
	printf("eq. %s (%s), S_k = %g, zeta = %g\n", fs_stab_scheme_name(s->scheme),
	       table_of[s->scheme], s->sk, s->zeta);
	printf("%12s %12s %12s\n", "beta", "Keff/K", "wCeff/K");
	for (int i = 0; i < s->n; i++)
		printf("%12.5g %12.5f %12.5f\n", s->beta[i], s->re[i], s->im[i]);
}

static void write_sweep_csv(FILE *fp, const sweep *s)
{
	fprintf(fp, "beta,real,imag\n");
	for (int i = 0; i < s->n; i++)
		fprintf(fp, "%.17g,%.17g,%.17g\n", s->beta[i], s->re[i], s->im[i]);
}

static void write_sweep_json(FILE *fp, const sweep *s)
{
	json_writer w;
	json_begin(&w, fp);
	json_obj_open(&w, NULL);
	json_str(&w, "scheme", fs_stab_scheme_name(s->scheme));
	json_num(&w, "sk", s->sk);
	json_num(&w, "zeta", s->zeta);
	json_arr_open(&w, "points");
	for (int i = 0; i < s->n; i++) {
		json_obj_open(&w, NULL);
		json_num(&w, "beta", s->beta[i]);
		json_num(&w, "real", s->re[i]);
		json_num(&w, "imag", s->im[i]);
		json_obj_close(&w);
	}
	json_arr_close(&w);
	json_obj_close(&w);
	json_end(&w);
}

static int write_out(const char *path, const sweep *s,
		     void (*write)(FILE *, const sweep *))
{
	if (!path)
		return CLI_OK;
	FILE *fp = cli_open_out(path);
	if (!fp)
		return CLI_FAILURE;
	write(fp, s);
	return cli_close_out(fp);
}

static int fill_sweep(const stab_args *a, sweep *s)
{
	fs_error err;
	for (int i = 0; i < s->n; i++) {
		s->beta[i] = beta_at(&a->beta, i);
		fs_status st = fs_stabilizer_scheme(s->scheme, s->sk, s->zeta,
						    s->beta[i], &s->re[i],
						    &s->im[i], &err);
		if (st) {
			fprintf(stderr, "flightstand stabilizer: --beta %g: %s\n",
				s->beta[i], err.msg);
			return st == FS_ERR_INPUT || st == FS_ERR_RANGE
				? CLI_BAD_INPUT : CLI_FAILURE;
		}
	}
	return CLI_OK;
}

static int run_scheme(const stab_args *a)
{
	sweep s = {.sk = a->sk, .zeta = a->zeta, .n = a->beta.n};
	fs_error err;
	if (fs_stab_scheme_parse(a->scheme, &s.scheme, &err))
		return bad_arg("--scheme", "expected 6.37, 6.42, 6.48 or 6.49, got '",
			       a->scheme);
	if (a->have_omega || a->have_mvm)
		return bad_arg(a->have_omega ? "--omega" : "--mvm",
			       "not used with --scheme (the schemes are per unit "
			       "X_vm, against beta = omega/omega_n)", NULL);
	if (a->zeta < 0)
		return bad_arg("--zeta", "must be >= 0", NULL);
	s.beta = malloc(3 * (size_t)s.n * sizeof *s.beta);
	if (!s.beta) {
		fprintf(stderr, "flightstand stabilizer: out of memory\n");
		return CLI_FAILURE;
	}
	s.re = s.beta + s.n;
	s.im = s.re + s.n;
	int rc = fill_sweep(a, &s);
	bool to_stdout = (a->json && !strcmp(a->json, "-")) ||
			 (a->csv && !strcmp(a->csv, "-"));
	if (rc == CLI_OK && !to_stdout)
		print_sweep(&s);
	if (rc == CLI_OK)
		rc = write_out(a->csv, &s, write_sweep_csv);
	if (rc == CLI_OK)
		rc = write_out(a->json, &s, write_sweep_json);
	free(s.beta);
	return rc;
}

static int cmd_stabilizer(int argc, char **argv, const cli_common *co)
{
	stab_args a = {.omega = 20, .mvm = 5.698, .sk = 1.5, .zeta = 1.0,
		       .json = co->json, .csv = co->csv};
	int rc = parse_args(argc, argv, &a, co);
	if (rc)
		return rc;
	if (a.scheme) {
		if (!a.beta.n) /* the rows 0.2 ... 2.0 of Tables C-1 to C-4 */
			a.beta = (beta_range){0.2, 2.0, 10};
		return run_scheme(&a);
	}
	return run_design(&a);
}

const cli_cmd cli_cmd_stabilizer = {
	"stabilizer", cmd_stabilizer,
	"[PRESET] [{--omega}] [{--mvm}] [{--sk}] [{--zeta}] [{--json}] | "
	"[PRESET] {--scheme} [{--sk}] [{--zeta}] [{--beta}] [{--csv}] [{--json}]",
	"design the stabilizer-damper (eqs. 6.62-6.73), or a scheme's energy "
	"dissipation (Tables C-1..C-4)",
	stabilizer_options, CLI_O_SET | CLI_O_CSV | CLI_O_JSON, 0
};
