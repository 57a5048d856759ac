/*
 * cmd_rlocus.c - `flightstand rlocus`: the closed-loop poles of an open
 * loop (cli_loop.h) against a gain from LO to HI, the unstable count at
 * each end and every gain where a branch crosses the stability boundary
 * (the imaginary axis, or the unit circle when sampled).  Every number
 * comes from rlocus.h.
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/cli_loop.h"
#include "cli/json.h"
#include "analysis/rlocus.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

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

/* Every closed-loop pole over the gains, in the s or z plane, with the
 * stability boundary (the imaginary axis or the unit circle) dashed. */
/* The open-loop poles (where the branches start, K -> 0) and zeros (where
 * they end, K -> infinity; those of G(s), so for a continuous loop only)
 * of l as (re, im) pairs for the figure; NULL when there are none. */
typedef struct {
	double *p, *z;
	size_t np, nz;
} open_loop;

static void open_loop_get(const fs_loop *l, open_loop *o)
{
	fs_error err;
	*o = (open_loop){0};
	if (fs_loop_open_loop_poles(l, &o->p, &o->np, &err))
		o->p = NULL, o->np = 0;
	if (fs_loop_is_sampled(l) || fs_loop_zeros(l, &o->z, &o->nz, &err))
		o->z = NULL, o->nz = 0;
}

static int rlocus_plot(const cli_common *co, const fs_rlocus *r, const open_loop *ol)
{
	if (!co->plot)
		return CLI_OK;
	char title[96];
	snprintf(title, sizeof title, "root locus, K = %g ... %g (%zu gains)",
		 r->gains[0], r->gains[r->n_gains - 1], r->n_gains);
	plot_figure fig = { .title = title, .n = 1 };
	fig.p[0] = (plot_panel){ .xlabel = r->sampled ? "Re z" : "Re s [1/s]",
				 .ylabel = r->sampled ? "Im z" : "Im s [rad/s]" };
	size_t n = r->n_gains * r->n_poles;
	plot_add(&fig.p[0], "closed-loop poles", r->re, r->im, n, 1, PLOT_POINTS);
	if (ol->np)
		plot_add(&fig.p[0], "open-loop poles (K -> 0)", ol->p, ol->p + 1, ol->np, 2,
			 PLOT_POINTS);
	if (ol->nz)
		plot_add(&fig.p[0], "open-loop zeros (K -> inf)", ol->z, ol->z + 1, ol->nz, 2,
			 PLOT_POINTS);
	enum { CIRCLE = 181 };
	double bx[CIRCLE], by[CIRCLE];
	double ylo = 0, yhi = 0;
	for (size_t i = 0; i < n; i++) {
		ylo = r->im[i] < ylo ? r->im[i] : ylo;
		yhi = r->im[i] > yhi ? r->im[i] : yhi;
	}
	int nb = 2;
	if (r->sampled) {
		nb = CIRCLE;
		for (int k = 0; k < CIRCLE; k++) {
			bx[k] = cos(2 * M_PI * k / (CIRCLE - 1));
			by[k] = sin(2 * M_PI * k / (CIRCLE - 1));
		}
	} else {
		bx[0] = bx[1] = 0;
		by[0] = ylo;
		by[1] = yhi;
	}
	plot_add(&fig.p[0], r->sampled ? "unit circle" : "imaginary axis", bx, by,
		 (size_t)nb, 1, PLOT_DASHED);
	return cli_plot(co, &fig);
}

static int cmd_rlocus(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l = NULL;
	int rc = cli_loop_parse(argc, argv, co, &a);
	if (!rc && !a.k_n)
		rc = cli_loop_bad(&a, "--gains", "missing: give LO:HI:N");
	if (!rc)
		rc = cli_loop_build(&a, &l);
	if (rc)
		return rc;
	fs_rlocus r;
	fs_error err;
	fs_status s = fs_rlocus_compute(l, a.k_lo, a.k_hi, (size_t)a.k_n, 1e-6, &r, &err);
	open_loop ol = {0};
	if (!s && co->plot)
		open_loop_get(l, &ol);
	fs_loop_free(&l);
	if (s)
		return cli_fail(s, err.msg);
	bool quiet = (co->json && !strcmp(co->json, "-")) || (co->csv && !strcmp(co->csv, "-"));
	if (!quiet)
		rlocus_text(&r);
	FILE *fp = NULL;
	if (co->csv && !(fp = cli_open_out(co->csv)))
		rc = CLI_FAILURE;
	else if (co->csv) {
		rlocus_csv(fp, &r);
		rc = cli_close_out(fp);
	}
	if (!rc && co->json && !(fp = cli_open_out(co->json)))
		rc = CLI_FAILURE;
	else if (!rc && co->json) {
		rlocus_json(fp, &r);
		rc = cli_close_out(fp);
	}
	if (!rc)
		rc = rlocus_plot(co, &r, &ol);
	free(ol.p);
	free(ol.z);
	fs_rlocus_clear(&r);
	return rc;
}

static const cli_opt rlocus_options[] = {
	CLI_LOOP_OPTIONS,
	{ .name = "--gains", .type = CLI_T_CALLBACK, .arg = "LO:HI:N",
	  .cb = cli_loop_gains, .flags = CLI_F_REQUIRED,
	  .help = "N gains from LO to HI (0 < LO < HI, N >= 2)" },
	CLI_END
};

const cli_cmd cli_cmd_rlocus = {
	"rlocus", cmd_rlocus, CLI_LOOP_SYNOPSIS,
	"closed-loop poles against gain, stability crossings",
	rlocus_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};
