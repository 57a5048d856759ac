/*
 * cmd_bode.c - `flightstand bode` and `flightstand nyquist`: the frequency
 * response of an open loop (the loop as for margins: num/den, zpk or a
 * preset's stand loop, sampled, lagged, scaled) on the adaptive grid of
 * the figures (margins.h: refined where it turns fast), printed as a
 * summary, written as CSV/JSON, and drawn with --plot (loopfig.h): the
 * Bode diagram with its margins, the Nyquist plot with -1 and the
 * direction of increasing w.  The points are the figure's own.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_loop.h"
#include "cli/json.h"
#include "cli/loopfig.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Bode: no step over these (so a mode of zeta = 0.009 is smooth). */
#define BODE_DB 0.5
#define BODE_DEG 1.0
/* Nyquist: the same, and no chord over 1/150 of the view inside it. */
#define NYQ_DB 0.25
#define NYQ_DEG 1.0
#define NYQ_RADIUS 4.0 /* the view: |L| <= this (a larger |L| is cut)   */
#define NYQ_CHORD (NYQ_RADIUS / 150)

static bool on_stdout(const char *f)
{
	return f && !strcmp(f, "-");
}

/* The points as CSV and JSON (three columns each, named by names[]), and
 * the margins in the JSON. */
static int write_points(const cli_common *co, const char *const names[3],
			const double *c0, const double *c1, const double *c2, size_t n,
			const fs_margins *m)
{
	const double *cols[3] = { c0, c1, c2 };
	if (co->csv) {
		FILE *fp = cli_open_out(co->csv);
		if (!fp)
			return CLI_FAILURE;
		fprintf(fp, "%s,%s,%s\n", names[0], names[1], names[2]);
		for (size_t i = 0; i < n; i++)
			fprintf(fp, "%.12g,%.12g,%.12g\n", c0[i], c1[i], c2[i]);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	if (co->json) {
		FILE *fp = cli_open_out(co->json);
		if (!fp)
			return CLI_FAILURE;
		json_writer w;
		json_begin(&w, fp);
		json_obj_open(&w, NULL);
		json_num(&w, "gm_db", m->gm_db);
		json_num(&w, "gm_freq", m->gm_w_rad_s);
		json_num(&w, "pm_deg", m->pm_deg);
		json_num(&w, "pm_freq", m->pm_w_rad_s);
		json_bool(&w, "closed_loop_stable", m->closed_loop_stable);
		json_int(&w, "open_loop_unstable_poles", m->open_loop_unstable_poles);
		json_int(&w, "closed_loop_unstable_poles", m->closed_loop_unstable_poles);
		for (int c = 0; c < 3; c++) {
			json_arr_open(&w, names[c]);
			for (size_t i = 0; i < n; i++)
				json_num(&w, NULL, cols[c][i]);
			json_arr_close(&w);
		}
		json_obj_close(&w);
		json_end(&w);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return CLI_OK;
}

static void print_margins_line(const fs_margins *m)
{
	if (m->n_gm)
		printf("  gain margin %.4f dB (x %.6g) at %.6g rad/s", m->gm_db,
		       m->gm_ratio, m->gm_w_rad_s);
	else
		printf("  gain margin infinite (no phase crossover)");
	if (m->n_pm)
		printf("; phase margin %.4f deg at %.6g rad/s\n", m->pm_deg, m->pm_w_rad_s);
	else
		printf("; phase margin infinite (no gain crossover)\n");
	printf("  closed loop %s\n", m->closed_loop_stable ? "stable" : "UNSTABLE");
}

/* The loop of argv, its margins and its figure's response. */
static int setup(int argc, char **argv, const cli_common *co, cli_loop_args *a,
		 fs_loop **l, fs_margins *m, fs_margins_opts *o)
{
	*l = NULL;
	int rc = cli_loop_parse(argc, argv, co, a);
	if (!rc)
		rc = cli_loop_build(a, l);
	if (rc)
		return rc;
	if (on_stdout(co->csv) && on_stdout(co->json)) {
		fs_loop_free(l);
		return cli_loop_bad(a, "--csv/--json", "only one of them can be '-'");
	}
	fs_margins_opts_default(o);
	if (a->max_memory_mb > 0)
		o->max_memory_mb = a->max_memory_mb;
	fs_error err;
	fs_status s = fs_margins_compute(*l, o, m, &err);
	if (s) {
		fs_loop_free(l);
		return cli_fail(s, err.msg);
	}
	return CLI_OK;
}

static int cmd_bode(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l;
	fs_margins m;
	fs_margins_opts o;
	int rc = setup(argc, argv, co, &a, &l, &m, &o);
	if (rc)
		return rc;
	loopfig_response r;
	rc = loopfig_response_get(l, &o, a.wmin > 0 ? a.wmin : m.w_lo_rad_s,
				  a.wmax > 0 ? a.wmax : m.w_hi_rad_s, BODE_DB, BODE_DEG,
				  0, 0, &r);
	char subject[768];
	loopfig_subject(&a, subject, sizeof subject);
	if (!rc && !on_stdout(co->csv) && !on_stdout(co->json)) {
		printf("%s: Bode diagram\n", subject);
		printf("  %zu points over %.6g ... %.6g rad/s (refined until no step is "
		       "over %g dB or %g deg)\n", r.n, r.w[0], r.w[r.n - 1], BODE_DB,
		       BODE_DEG);
		print_margins_line(&m);
	}
	static const char *const names[3] = { "w_rad_s", "gain_db", "phase_deg" };
	if (!rc)
		rc = write_points(co, names, r.w, r.g, r.ph, r.n, &m);
	if (!rc)
		rc = loopfig_bode(co, subject, &m, &r);
	free(r.w);
	fs_margins_clear(&m);
	fs_loop_free(&l);
	return rc;
}

static int cmd_nyquist(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l;
	fs_margins m;
	fs_margins_opts o;
	int rc = setup(argc, argv, co, &a, &l, &m, &o);
	if (rc)
		return rc;
	loopfig_response r;
	rc = loopfig_response_get(l, &o, a.wmin > 0 ? a.wmin : m.w_lo_rad_s,
				  a.wmax > 0 ? a.wmax : m.w_hi_rad_s, NYQ_DB, NYQ_DEG,
				  NYQ_CHORD, NYQ_RADIUS, &r);
	double *re = rc ? NULL : malloc(2 * (r.n ? r.n : 1) * sizeof *re);
	if (!rc && !re)
		rc = cli_fail(FS_ERR_NOMEM, "nyquist: out of memory");
	double dmin = INFINITY, wdmin = NAN;
	for (size_t i = 0; !rc && i < r.n; i++) {
		double mag = pow(10, r.g[i] / 20);
		re[i] = mag * cos(r.ph[i] * M_PI / 180);
		re[r.n + i] = mag * sin(r.ph[i] * M_PI / 180);
		double d = hypot(re[i] + 1, re[r.n + i]);
		if (d < dmin)
			dmin = d, wdmin = r.w[i];
	}
	char subject[768];
	loopfig_subject(&a, subject, sizeof subject);
	if (!rc && !on_stdout(co->csv) && !on_stdout(co->json)) {
		int enc = m.open_loop_unstable_poles - m.closed_loop_unstable_poles;
		printf("%s: Nyquist plot\n", subject);
		printf("  %zu points over %.6g ... %.6g rad/s (refined until no step is "
		       "over %g dB or %g deg, nor %g within |L| <= %g)\n", r.n, r.w[0],
		       r.w[r.n - 1], NYQ_DB, NYQ_DEG, NYQ_CHORD, NYQ_RADIUS);
		printf("  nearest to -1: |1 + L| = %.5g at %.6g rad/s (peak sensitivity "
		       "%.5g)\n", dmin, wdmin, 1 / dmin);
		printf("  encirclements of -1: %d net counter-clockwise (P = %d open-loop, "
		       "Z = %d closed-loop unstable poles, N = P - Z)\n", enc,
		       m.open_loop_unstable_poles, m.closed_loop_unstable_poles);
		print_margins_line(&m);
	}
	static const char *const names[3] = { "w_rad_s", "re", "im" };
	if (!rc)
		rc = write_points(co, names, r.w, re, re + r.n, r.n, &m);
	if (!rc)
		rc = loopfig_nyquist(co, subject, &m, &r, NYQ_RADIUS);
	free(re);
	free(r.w);
	fs_margins_clear(&m);
	fs_loop_free(&l);
	return rc;
}

/* ---- the table rows (commands.c) ------------------------------------- */

static const cli_opt bode_options[] = {
	CLI_LOOP_OPTIONS,
	CLI_NUMBER("--wmin", cli_loop_args, wmin, "W", 0, 0, 0, NULL,
		   "lowest frequency, rad/s (default: the margins scan)"),
	CLI_NUMBER("--wmax", cli_loop_args, wmax, "W", 0, 0, 0, NULL,
		   "highest frequency, rad/s"),
	CLI_END
};

const cli_cmd cli_cmd_bode = {
	"bode", cmd_bode, CLI_LOOP_SYNOPSIS,
	"Bode diagram (gain, phase) of an open loop, its margins marked",
	bode_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};

const cli_cmd cli_cmd_nyquist = {
	"nyquist", cmd_nyquist, CLI_LOOP_SYNOPSIS,
	"Nyquist plot of an open loop: -1, encirclements, direction",
	bode_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};
