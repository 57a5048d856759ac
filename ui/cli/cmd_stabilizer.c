/*
 * cmd_stabilizer.c - `flightstand stabilizer`: the stabilizer-damper constants
 * for an operating frequency Omega and a vehicle-plus-motor mass M_vm,
 * derived by the core from the quintic 6.62 (Chapter VI).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "json.h"
#include "stabilizer.h"

static int bad_number(const char *opt, const char *v)
{
	fprintf(stderr, "flightstand stabilizer: %s: expected a number, got '%s'\n",
		opt, v);
	return CLI_BAD_INPUT;
}

static void print(const fs_stab_design *d)
{
	const fs_stab_unit *u = &d->unit;
	printf("stabilizer-damper, S_k = %g, zeta = %g (eqs. 6.62-6.73)\n", d->sk, d->zeta);
	printf("  Omega = %g rad/s, M_vm = %g, a = sqrt(3) Omega = %.5f rad/s\n",
	       d->omega, d->mvm, d->a);
	printf("  u       = %.5f a      (eq. 6.63)\n", u->u_over_a);
	printf("  b^2     = %.5f a^2    (eq. 6.64)\n", u->b2_over_a2);
	printf("  K       = %.5f Omega^2 M_vm = %.4f\n", d->k / (d->omega * d->omega * d->mvm), d->k);
	printf("  M_s     = %.5f M_vm = %.5f\n", d->ms / d->mvm, d->ms);
	printf("  C       = %.4f   (C/M_s = %.4f = 2 sqrt(3) Omega)\n", d->c, d->c / d->ms);
	printf("  F_out   = %.4f (x_in - 2/3 x_s) = %.4f x_in - %.4f x_s\n",
	       d->fout_coef, d->fout_coef, d->k);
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

int cmd_stabilizer(int argc, char **argv)
{
	double omega = 20, mvm = 5.698, sk = 1.5, zeta = 1.0;
	const char *json = NULL;
	for (int i = 1; i < argc; i++) {
		const char *o = argv[i];
		double *dst = !strcmp(o, "--omega") ? &omega : !strcmp(o, "--mvm") ? &mvm
			      : !strcmp(o, "--sk") ? &sk : !strcmp(o, "--zeta") ? &zeta : NULL;
		if ((dst || !strcmp(o, "--json")) && i + 1 >= argc) {
			fprintf(stderr, "flightstand stabilizer: %s needs a value\n", o);
			return CLI_BAD_INPUT;
		}
		if (dst) {
			char *end;
			*dst = strtod(argv[++i], &end);
			if (end == argv[i] || *end)
				return bad_number(o, argv[i]);
		} else if (!strcmp(o, "--json")) {
			json = argv[++i];
		} else {
			fprintf(stderr, "flightstand stabilizer: unexpected argument '%s' "
				"(usage: flightstand stabilizer [--omega W] [--mvm M] "
				"[--json FILE])\n", o);
			return CLI_BAD_INPUT;
		}
	}
	fs_stab_design d;
	fs_error err;
	fs_status s = fs_stabilizer_design(omega, mvm, sk, zeta, &d, &err);
	if (s)
		return cli_fail(s, err.msg);
	if (!json || strcmp(json, "-"))
		print(&d);
	if (json) {
		FILE *fp = cli_open_out(json);
		if (!fp)
			return CLI_FAILURE;
		write_json(fp, &d);
		cli_close_out(fp);
	}
	return CLI_OK;
}
