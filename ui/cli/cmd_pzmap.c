/*
 * cmd_pzmap.c - `flightstand pzmap` and `flightstand step`: the closed
 * loop L / (1 + L) of an open loop (the loop as for margins): its poles
 * and zeros with the stability boundary (MATLAB's pzmap), and its
 * response to a unit step of the reference (MATLAB's step of
 * feedback(L, 1)), printed, written as CSV/JSON and drawn with --plot.
 * The numbers are loop.h's: the closed-loop poles, the zeros of L, the
 * exact step response.
 */
#include <complex.h>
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

static bool on_stdout(const char *f)
{
	return f && !strcmp(f, "-");
}

/* A pole or zero as s = ln(z) / T for a sampled loop, else itself. */
static double complex as_s(double re, double im, double ts)
{
	double complex p = re + I * im;
	return ts > 0 ? clog(p) / ts : p;
}

typedef struct {
	double *p, *z;  /* (re, im) pairs */
	size_t np, nz;
	double ts;      /* 0: the s plane */
} pz;

static int get_pz(const fs_loop *l, pz *q)
{
	fs_error err;
	*q = (pz){ .ts = fs_loop_sample_period(l) };
	fs_status s = fs_loop_closed_loop_poles(l, &q->p, &q->np, &err);
	if (!s)
		s = fs_loop_closed_loop_zeros(l, &q->z, &q->nz, &err);
	if (s) {
		free(q->p);
		free(q->z);
		return cli_fail(s, err.msg);
	}
	return CLI_OK;
}

static void print_roots(const char *what, const double *r, size_t n, double ts)
{
	printf("%s: %zu\n", what, n);
	if (!n)
		return;
	printf("  %14s %14s %12s %10s\n", ts > 0 ? "re z" : "re [1/s]",
	       ts > 0 ? "im z" : "im [rad/s]", "f_n [Hz]", "zeta");
	for (size_t i = 0; i < n; i++) {
		double complex s = as_s(r[2 * i], r[2 * i + 1], ts);
		double wn = cabs(s);
		printf("  %14.6g %14.6g %12.5g %10.5f\n", r[2 * i], r[2 * i + 1],
		       wn / (2 * M_PI), wn > 0 ? -creal(s) / wn : 1.0);
	}
}

static int write_pz(const cli_common *co, const pz *q)
{
	if (co->csv) {
		FILE *fp = cli_open_out(co->csv);
		if (!fp)
			return CLI_FAILURE;
		fprintf(fp, "kind,re,im\n");
		for (size_t i = 0; i < q->np; i++)
			fprintf(fp, "pole,%.12g,%.12g\n", q->p[2 * i], q->p[2 * i + 1]);
		for (size_t i = 0; i < q->nz; i++)
			fprintf(fp, "zero,%.12g,%.12g\n", q->z[2 * i], q->z[2 * i + 1]);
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
		json_str(&w, "plane", q->ts > 0 ? "z" : "s");
		const char *keys[2] = { "poles", "zeros" };
		for (int k = 0; k < 2; k++) {
			const double *r = k ? q->z : q->p;
			json_arr_open(&w, keys[k]);
			for (size_t i = 0; i < (k ? q->nz : q->np); i++) {
				json_obj_open(&w, NULL);
				json_num(&w, "re", r[2 * i]);
				json_num(&w, "im", r[2 * i + 1]);
				json_obj_close(&w);
			}
			json_arr_close(&w);
		}
		json_obj_close(&w);
		json_end(&w);
		if (cli_close_out(fp))
			return CLI_FAILURE;
	}
	return CLI_OK;
}

/* Adds a label unless one is within 6 % of the axes' spans of it. */
static void label_apart(plot_panel *p, double x, double y, const char *t,
			double xspan, double yspan)
{
	for (int i = 0; i < p->n_labels; i++)
		if (hypot((p->labels[i].x - x) / xspan, (p->labels[i].y - y) / yspan) < 0.06)
			return;
	plot_add_label(p, x, y, t);
}

static int pzmap_plot(const cli_common *co, const char *subject, const pz *q)
{
	if (!co->plot)
		return CLI_OK;
	bool z = q->ts > 0;
	char title[1024];
	snprintf(title, sizeof title, "%s: closed-loop poles and zeros", subject);
	plot_figure fig = { .title = title, .n = 1 };
	plot_panel *p = &fig.p[0];
	*p = (plot_panel){ .xlabel = z ? "Re z" : "Re s [1/s]",
			   .ylabel = z ? "Im z" : "Im s [rad/s]", .equal = z };
	plot_add(p, "closed-loop poles", q->p, q->p + 1, q->np, 2, PLOT_CROSSES);
	if (q->nz)
		plot_add(p, "closed-loop zeros (those of L)", q->z, q->z + 1, q->nz, 2,
			 PLOT_CIRCLES);
	double x0 = z ? -1 : 0, x1 = z ? 1 : 0, y0 = z ? -1 : 0, y1 = z ? 1 : 0;
	for (int k = 0; k < 2; k++) {
		const double *r = k ? q->z : q->p;
		for (size_t i = 0; i < (k ? q->nz : q->np); i++) {
			x0 = fmin(x0, r[2 * i]), x1 = fmax(x1, r[2 * i]);
			y0 = fmin(y0, r[2 * i + 1]), y1 = fmax(y1, r[2 * i + 1]);
		}
	}
	if (!(y1 > y0))
		y0 = -1, y1 = 1;
	enum { CIRCLE = 361 };
	static double bx[CIRCLE], by[CIRCLE];
	int nb = 2;
	if (z) {
		nb = CIRCLE;
		for (int k = 0; k < CIRCLE; k++) {
			bx[k] = cos(2 * M_PI * k / (CIRCLE - 1));
			by[k] = sin(2 * M_PI * k / (CIRCLE - 1));
		}
	} else {
		double pad = 0.05 * (y1 - y0);
		bx[0] = bx[1] = 0;
		by[0] = y0 - pad, by[1] = y1 + pad;
	}
	plot_add(p, z ? "unit circle (stability boundary)"
		      : "imaginary axis (stability boundary)", bx, by, (size_t)nb, 1,
		 PLOT_DASHED);
	/* the oscillatory poles' frequencies and damping, upper half */
	double xspan = x1 > x0 ? x1 - x0 : 1, yspan = y1 - y0;
	for (size_t i = 0; i < q->np; i++) {
		double complex s = as_s(q->p[2 * i], q->p[2 * i + 1], q->ts);
		if (!(q->p[2 * i + 1] > 0) || !(fabs(cimag(s)) > fabs(creal(s))))
			continue;
		char t[32];
		snprintf(t, sizeof t, "%.4g Hz, zeta %.3g", cabs(s) / (2 * M_PI),
			 -creal(s) / cabs(s));
		label_apart(p, q->p[2 * i], q->p[2 * i + 1], t, xspan, yspan);
	}
	return cli_plot(co, &fig);
}

static int cmd_pzmap(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l = NULL;
	int rc = cli_loop_parse(argc, argv, co, &a);
	if (!rc)
		rc = cli_loop_build(&a, &l);
	if (rc)
		return rc;
	if (on_stdout(co->csv) && on_stdout(co->json)) {
		fs_loop_free(&l);
		return cli_loop_bad(&a, "--csv/--json", "only one of them can be '-'");
	}
	if (!fs_loop_is_sampled(l) && fs_loop_delay(l) > 0) {
		fs_loop_free(&l);
		return cli_loop_bad(&a, "--delay", "a continuous loop with a transport lag "
				    "has infinitely many closed-loop poles; sample it (--ts T)");
	}
	pz q;
	rc = get_pz(l, &q);
	fs_loop_free(&l);
	if (rc)
		return rc;
	char subject[768];
	loopfig_subject(&a, subject, sizeof subject);
	if (!on_stdout(co->csv) && !on_stdout(co->json)) {
		size_t bad = 0;
		for (size_t i = 0; i < q.np; i++)
			bad += q.ts > 0 ? hypot(q.p[2 * i], q.p[2 * i + 1]) >= 1
					: q.p[2 * i] >= 0;
		printf("%s: the closed loop L / (1 + L) in the %s plane\n", subject,
		       q.ts > 0 ? "z" : "s");
		print_roots("closed-loop poles", q.p, q.np, q.ts);
		print_roots("closed-loop zeros (those of L)", q.z, q.nz, q.ts);
		printf("closed loop: %s (%zu pole%s %s)\n", bad ? "UNSTABLE" : "stable",
		       bad, bad == 1 ? "" : "s", q.ts > 0 ? "on or outside the unit circle"
							  : "in the closed right half plane");
	}
	rc = write_pz(co, &q);
	if (!rc)
		rc = pzmap_plot(co, subject, &q);
	free(q.p);
	free(q.z);
	return rc;
}

/* ---- step ----------------------------------------------------------- */

/* --tend of the command being run (s; 0: from the closed-loop poles). */
static double step_tend;

static int tend_cb(void *ud, const char *o, const char *v)
{
	cli_loop_args *a = ud;
	char *end;
	step_tend = strtod(v, &end);
	if (end == v || *end || !isfinite(step_tend) || !(step_tend > 0))
		return cli_loop_bad(a, o, "expected a time in s > 0");
	return CLI_OK;
}

#define STEP_DECAYS 6.0     /* the default run: 6 time constants of the slowest pole */
#define STEP_PER_PERIOD 40  /* points a period of the fastest oscillation */
#define STEP_MIN_POINTS 2000
#define STEP_MAX_POINTS 200000

/* The default length and number of points of the step response, from the
 * closed-loop poles: STEP_DECAYS time constants of the slowest decaying
 * (or growing) one, STEP_PER_PERIOD points a period of the fastest
 * oscillation. */
static void step_span(const pz *q, double *t_end, size_t *n)
{
	double sig = INFINITY, grow = 0, f_hi = 0;
	for (size_t i = 0; i < q->np; i++) {
		double complex s = as_s(q->p[2 * i], q->p[2 * i + 1], q->ts);
		double re = creal(s);
		if (re > 0)
			grow = fmax(grow, re);
		else if (re < 0)
			sig = fmin(sig, -re);
		if (fabs(cimag(s)) > fabs(re))
			f_hi = fmax(f_hi, fabs(cimag(s)) / (2 * M_PI));
	}
	*t_end = grow > 0 ? STEP_DECAYS / grow : isfinite(sig) ? STEP_DECAYS / sig : 10;
	double pts = *t_end * f_hi * STEP_PER_PERIOD;
	*n = pts < STEP_MIN_POINTS ? STEP_MIN_POINTS
	   : pts > STEP_MAX_POINTS ? STEP_MAX_POINTS : (size_t)pts;
}

typedef struct {
	double final, peak, t_peak, overshoot_pct, rise, settle;
} step_info;

/* The figures of a step response y(t) of n points with final value yf:
 * the peak, the overshoot, the 10-90 % rise and the 2 % settling time. */
static step_info step_figures(const double *t, const double *y, size_t n, double yf)
{
	step_info s = { .final = yf, .peak = y[0], .t_peak = t[0], .rise = NAN,
			.settle = NAN };
	double sg = yf < 0 ? -1 : 1, t10 = NAN, t90 = NAN;
	for (size_t i = 0; i < n; i++) {
		if (sg * y[i] > sg * s.peak)
			s.peak = y[i], s.t_peak = t[i];
		if (isnan(t10) && sg * y[i] >= 0.1 * fabs(yf))
			t10 = t[i];
		if (isnan(t90) && sg * y[i] >= 0.9 * fabs(yf))
			t90 = t[i];
	}
	/* a response that returns to zero has no overshoot or rise; it
	   settles within 2 % of its peak */
	bool zero = !(fabs(yf) > 1e-9 * fmax(1, fabs(s.peak)));
	if (zero)
		s.final = yf = 0; /* within rounding of it */
	s.overshoot_pct = zero ? NAN : 100 * (s.peak - yf) / yf;
	s.rise = zero ? NAN : t90 - t10;
	double band = 0.02 * (zero ? fabs(s.peak) : fabs(yf));
	for (size_t i = n; i-- > 0;)
		if (fabs(y[i] - yf) > band) {
			s.settle = i + 1 < n ? t[i + 1] : NAN;
			break;
		}
	return s;
}

static int step_plot(const cli_common *co, const char *subject, const double *t,
		     const double *y, size_t n, const step_info *si, bool sampled)
{
	if (!co->plot)
		return CLI_OK;
	char title[1024], fl[64], pk[64];
	snprintf(title, sizeof title, "%s: closed-loop step response", subject);
	plot_figure fig = { .title = title, .n = 1 };
	plot_panel *p = &fig.p[0];
	*p = (plot_panel){ .xlabel = "t [s]", .ylabel = "y, output per unit step of the "
			   "reference [1]" };
	/* a sampled loop's output is held between its samples: a staircase */
	double *sx = sampled ? malloc(4 * n * sizeof *sx) : NULL, *sy = sx ? sx + 2 * n : NULL;
	if (sx) {
		for (size_t i = 0; i < n; i++) {
			sx[2 * i] = t[i], sy[2 * i] = y[i];
			sx[2 * i + 1] = i + 1 < n ? t[i + 1] : t[i], sy[2 * i + 1] = y[i];
		}
		plot_add(p, "y(kT), held between samples", sx, sy, 2 * n, 1, PLOT_LINE);
	} else {
		plot_add(p, "y(t)", t, y, n, 1, PLOT_LINE);
	}
	static double fx[2], fy[2];
	fx[0] = t[0], fx[1] = t[n - 1], fy[0] = fy[1] = si->final;
	snprintf(fl, sizeof fl, "final value %.5g", si->final);
	if (isfinite(si->final))
		plot_add(p, fl, fx, fy, 2, 1, PLOT_DASHED);
	static double px[1], py[1];
	px[0] = si->t_peak, py[0] = si->peak;
	snprintf(pk, sizeof pk, "peak %.5g at %.4g s", si->peak, si->t_peak);
	plot_add(p, pk, px, py, 1, 1, PLOT_CIRCLES);
	int rc = cli_plot(co, &fig);
	free(sx);
	return rc;
}

static int cmd_step(int argc, char **argv, const cli_common *co)
{
	cli_loop_args a;
	fs_loop *l = NULL;
	step_tend = 0;
	int rc = cli_loop_parse(argc, argv, co, &a);
	if (!rc)
		rc = cli_loop_build(&a, &l);
	if (rc)
		return rc;
	if (on_stdout(co->csv) && on_stdout(co->json)) {
		fs_loop_free(&l);
		return cli_loop_bad(&a, "--csv/--json", "only one of them can be '-'");
	}
	if (!fs_loop_is_sampled(l) && fs_loop_delay(l) > 0) {
		fs_loop_free(&l);
		return cli_loop_bad(&a, "--delay", "a continuous loop with a transport lag "
				    "is a delay equation; sample it (--ts T) for its step "
				    "response");
	}
	pz q;
	rc = get_pz(l, &q);
	if (rc) {
		fs_loop_free(&l);
		return rc;
	}
	double t_end;
	size_t n;
	step_span(&q, &t_end, &n);
	if (step_tend > 0)
		t_end = step_tend;
	if (a.points > 0)
		n = (size_t)a.points;
	/* the final value: L / (1 + L) at w -> 0 */
	double lr, li;
	fs_loop_response(l, 1e-9 / (t_end > 0 ? t_end : 1), &lr, &li);
	double complex L = lr + I * li, T = cabs(L) > 1e12 ? 1 : L / (1 + L);
	bool stable = true;
	for (size_t i = 0; i < q.np; i++)
		stable = stable && (q.ts > 0 ? hypot(q.p[2 * i], q.p[2 * i + 1]) < 1
					     : q.p[2 * i] < 0);
	double *t = malloc(2 * n * sizeof *t);
	size_t m = 0;
	fs_error err;
	fs_status s = t ? fs_loop_closed_loop_step(l, t_end, n, t, t + n, &m, &err)
			: fs_error_set(&err, FS_ERR_NOMEM, "step: out of memory");
	bool sampled = fs_loop_is_sampled(l);
	fs_loop_free(&l);
	if (!s && m < 2)
		s = fs_error_set(&err, FS_ERR_RANGE, "step: the response overflows at once");
	if (s) {
		free(t), free(q.p), free(q.z);
		return cli_fail(s, err.msg);
	}
	double *y = t + n;
	step_info si = step_figures(t, y, m, stable ? creal(T) : NAN);
	char subject[768];
	loopfig_subject(&a, subject, sizeof subject);
	if (!on_stdout(co->csv) && !on_stdout(co->json)) {
		printf("%s: closed-loop step response\n", subject);
		printf("  %zu points over 0 ... %.6g s%s\n", m, t[m - 1],
		       sampled ? " (the samples)" : " (exact at each point)");
		if (stable && isfinite(si.overshoot_pct)) {
			printf("  final value %.6g (L / (1 + L) at w = 0)\n", si.final);
			printf("  peak %.6g at %.6g s (overshoot %.3g %%)\n", si.peak, si.t_peak,
			       si.overshoot_pct);
			printf("  rise time %.6g s (10 %% to 90 %%), settling time %.6g s "
			       "(within 2 %%)\n", si.rise, si.settle);
		} else if (stable) {
			printf("  final value 0 (L / (1 + L) at w = 0, within rounding: the "
			       "response returns to zero)\n");
			printf("  peak %.6g at %.6g s; within 2 %% of it after %.6g s\n",
			       si.peak, si.t_peak, si.settle);
		} else {
			printf("  closed loop UNSTABLE: the response grows (largest |y| %.6g)\n",
			       fabs(si.peak));
		}
	}
	if (co->csv) {
		FILE *fp = cli_open_out(co->csv);
		if (!fp)
			rc = CLI_FAILURE;
		else {
			fprintf(fp, "t_s,y\n");
			for (size_t i = 0; i < m; i++)
				fprintf(fp, "%.12g,%.12g\n", t[i], y[i]);
			rc = cli_close_out(fp) ? CLI_FAILURE : CLI_OK;
		}
	}
	if (!rc && co->json) {
		FILE *fp = cli_open_out(co->json);
		if (!fp)
			rc = CLI_FAILURE;
		else {
			json_writer w;
			json_begin(&w, fp);
			json_obj_open(&w, NULL);
			json_bool(&w, "stable", stable);
			json_num(&w, "final", si.final);
			json_num(&w, "peak", si.peak);
			json_num(&w, "t_peak", si.t_peak);
			json_num(&w, "overshoot_pct", si.overshoot_pct);
			json_num(&w, "rise_time", si.rise);
			json_num(&w, "settling_time", si.settle);
			json_arr_open(&w, "t_s");
			for (size_t i = 0; i < m; i++)
				json_num(&w, NULL, t[i]);
			json_arr_close(&w);
			json_arr_open(&w, "y");
			for (size_t i = 0; i < m; i++)
				json_num(&w, NULL, y[i]);
			json_arr_close(&w);
			json_obj_close(&w);
			json_end(&w);
			rc = cli_close_out(fp) ? CLI_FAILURE : CLI_OK;
		}
	}
	if (!rc)
		rc = step_plot(co, subject, t, y, m, &si, sampled);
	free(t), free(q.p), free(q.z);
	return rc;
}

/* ---- the table rows (commands.c) ------------------------------------- */

static const cli_opt pzmap_options[] = {
	CLI_LOOP_OPTIONS,
	CLI_END
};

const cli_cmd cli_cmd_pzmap = {
	"pzmap", cmd_pzmap, CLI_LOOP_SYNOPSIS,
	"closed-loop poles and zeros of an open loop, stability boundary",
	pzmap_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};

static const cli_opt step_options[] = {
	CLI_LOOP_OPTIONS,
	CLI_CALLBACK("--tend", "T", tend_cb, "the response over 0 ... T s (default: "
		     "6 time constants of the slowest closed-loop pole)"),
	CLI_INT("--points", cli_loop_args, points, "N", 2, 10000000, 0,
		"expected a whole number of points, 2 ... 1e7",
		"points of a continuous loop's response (default: 40 a period of "
		"the fastest mode, at least 2000)"),
	CLI_END
};

const cli_cmd cli_cmd_step = {
	"step", cmd_step, CLI_LOOP_SYNOPSIS,
	"closed-loop step response of an open loop (unity feedback)",
	step_options, CLI_O_SET | CLI_O_JSON | CLI_O_CSV | CLI_O_PLOT, 0
};
