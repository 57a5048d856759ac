/*
 * loopfig.c - the Bode and Nyquist figures of an open loop (loopfig.h).
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/loopfig.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#define LOOPFIG_BASE 200      /* base points before the refinement      */
#define LOOPFIG_MAX 40000     /* points of a response at most          */
#define LOOPFIG_UP 60.0       /* gain axis: at most this over 0 dB ...  */
#define LOOPFIG_DOWN 120.0    /* ... and this under it                  */

int loopfig_response_get(const fs_loop *l, const fs_margins_opts *o,
			 double w_lo, double w_hi, double max_db, double max_deg,
			 double chord, double radius, loopfig_response *r)
{
	fs_error err;
	*r = (loopfig_response){0};
	if (!(w_lo > 0) || !(w_hi > 0)) {
		fs_margins m;
		fs_status s = fs_margins_compute(l, o, &m, &err);
		if (s)
			return cli_fail(s, err.msg);
		if (!(w_lo > 0))
			w_lo = m.w_lo_rad_s;
		if (!(w_hi > 0))
			w_hi = m.w_hi_rad_s;
		fs_margins_clear(&m);
	}
	fs_margins_refine rf = { .max_db = max_db, .max_deg = max_deg,
				 .max_chord = chord, .chord_radius = radius,
				 .max_n = LOOPFIG_MAX };
	fs_status s = fs_margins_response_adaptive(l, o, w_lo, w_hi, LOOPFIG_BASE, &rf,
						   &r->w, &r->g, &r->ph, &r->n, &err);
	return s ? cli_fail(s, err.msg) : CLI_OK;
}

/* ---- the title ------------------------------------------------------ */

/* "s^3 + 3 s^2 + 2 s" of the coefficients in text (highest power first). */
static void poly_text(const char *text, char *buf, size_t n)
{
	double c[64];
	int k = 0;
	for (const char *p = text; *p && k < 64;) {
		char *e;
		double v = strtod(p, &e);
		if (e == p) {
			p++;
			continue;
		}
		c[k++] = v;
		p = e;
	}
	size_t len = 0;
	buf[0] = '\0';
	for (int i = 0; i < k; i++) {
		int pw = k - 1 - i;
		if (c[i] == 0)
			continue;
		double a = fabs(c[i]);
		const char *sign = len ? (c[i] < 0 ? " - " : " + ") : (c[i] < 0 ? "-" : "");
		char coef[32] = "", var[16] = "";
		if (a != 1 || pw == 0)
			snprintf(coef, sizeof coef, "%g%s", a, pw ? " " : "");
		if (pw == 1)
			snprintf(var, sizeof var, "s");
		else if (pw > 1)
			snprintf(var, sizeof var, "s^%d", pw);
		int w = snprintf(buf + len, n - len, "%s%s%s", sign, coef, var);
		if (w < 0 || (size_t)w >= n - len)
			break;
		len += (size_t)w;
	}
	if (!len)
		snprintf(buf, n, "0");
}

void loopfig_subject(const cli_loop_args *a, char *buf, size_t n)
{
	int len = 0;
	if (a->preset) {
		fs_config *cfg = malloc(sizeof *cfg);
		fs_error err;
		bool ok = cfg && !cli_load_preset(a->preset, a->co, cfg, &err);
		len = snprintf(buf, n, "%s, stand loop",
			       ok && cfg->name[0] ? cfg->name : a->preset);
		if (a->at > 0 && len >= 0 && (size_t)len < n)
			len += snprintf(buf + len, n - (size_t)len, " (t = %g s)", a->at);
		free(cfg);
	} else if (a->zpk) {
		const char *s1 = strchr(a->zpk, ';'), *s2 = s1 ? strchr(s1 + 1, ';') : NULL;
		if (s1 && s2)
			len = snprintf(buf, n, "L(s): zeros %s%.*s, poles %.*s, gain %s",
				       s1 == a->zpk ? "none" : "", (int)(s1 - a->zpk), a->zpk,
				       (int)(s2 - s1 - 1), s1 + 1, s2 + 1);
		else
			len = snprintf(buf, n, "L(s) = zpk %s", a->zpk);
	} else {
		char num[256], den[256];
		poly_text(a->num, num, sizeof num);
		poly_text(a->den, den, sizeof den);
		bool pn = strchr(num, ' ') != NULL, pd = strchr(den, ' ') != NULL;
		len = snprintf(buf, n, "L(s) = %s%s%s / %s%s%s", pn ? "(" : "", num,
			       pn ? ")" : "", pd ? "(" : "", den, pd ? ")" : "");
	}
	if (len < 0 || (size_t)len >= n)
		return;
	if (a->have_ts)
		len += snprintf(buf + len, n - (size_t)len, ", sampled at T = %g s (%s)",
				a->ts, fs_hold_name(a->hold));
	if (a->delay > 0 && len >= 0 && (size_t)len < n)
		len += snprintf(buf + len, n - (size_t)len, ", lag %g s", a->delay);
	if (a->gain != 1 && len >= 0 && (size_t)len < n)
		snprintf(buf + len, n - (size_t)len, ", gain x %g", a->gain);
}

/* ---- Bode ----------------------------------------------------------- */

/* The response's gain and phase at wl (rad/s), interpolated in log w;
 * false outside the samples. */
static bool at_w(const loopfig_response *r, double wl, double *g, double *ph)
{
	for (size_t k = 0; k + 1 < r->n; k++)
		if (r->w[k] <= wl && wl <= r->w[k + 1]) {
			double u = (log(wl) - log(r->w[k])) / (log(r->w[k + 1]) - log(r->w[k]));
			*g = r->g[k] + u * (r->g[k + 1] - r->g[k]);
			*ph = r->ph[k] + u * (r->ph[k + 1] - r->ph[k]);
			return isfinite(*g) && isfinite(*ph);
		}
	return false;
}

/* The gain axis: the response's range, but at most LOOPFIG_UP dB over
 * and LOOPFIG_DOWN under 0 dB (an undamped mode peaks without bound). */
static void gain_range(const loopfig_response *r, double *lo, double *hi)
{
	double glo = INFINITY, ghi = -INFINITY;
	for (size_t i = 0; i < r->n; i++)
		if (isfinite(r->g[i]))
			glo = fmin(glo, r->g[i]), ghi = fmax(ghi, r->g[i]);
	if (!isfinite(glo))
		glo = -20, ghi = 20;
	glo = fmax(fmin(glo, -6), -LOOPFIG_DOWN);
	ghi = fmin(fmax(ghi, 6), LOOPFIG_UP);
	*lo = glo - 0.05 * (ghi - glo);
	*hi = ghi + 0.05 * (ghi - glo);
}

/* The -180 deg + k 360 nearest ph. */
static double branch(double ph)
{
	return -180 + 360 * round((ph + 180) / 360);
}

enum { MAX_MARKS = 64 };

int loopfig_bode(const cli_common *co, const char *subject, const fs_margins *m,
		 const loopfig_response *r)
{
	if (!co->plot)
		return CLI_OK;
	if (r->n < 2)
		return cli_fail(FS_ERR_INPUT, "bode: no frequency response to draw");
	char title[1024], gml[96], pml[96];
	snprintf(title, sizeof title, "%s: Bode diagram", subject);
	plot_figure fig = { .title = title, .n = 2 };
	plot_panel *pg = &fig.p[0], *pp = &fig.p[1];
	double w0 = r->w[0], w1 = r->w[r->n - 1];
	*pg = (plot_panel){ .xlabel = "w [rad/s]", .ylabel = "gain |L| [dB]",
			    .xlog = true, .xmin = w0, .xmax = w1 };
	*pp = (plot_panel){ .xlabel = "w [rad/s]", .ylabel = "phase arg L [deg]",
			    .xlog = true, .xmin = w0, .xmax = w1 };
	gain_range(r, &pg->ymin, &pg->ymax);
	plot_add(pg, "|L(jw)|", r->w, r->g, r->n, 1, PLOT_LINE);
	plot_add(pp, "arg L(jw)", r->w, r->ph, r->n, 1, PLOT_LINE);
	static double zx[2], zy[2] = {0, 0};
	zx[0] = w0, zx[1] = w1;
	plot_add(pg, "0 dB", zx, zy, 2, 1, PLOT_DASHED);
	/* -180 deg + k 360 across the phase's range, one dashed line each */
	double plo = INFINITY, phi = -INFINITY;
	for (size_t i = 0; i < r->n; i++)
		if (isfinite(r->ph[i]))
			plo = fmin(plo, r->ph[i]), phi = fmax(phi, r->ph[i]);
	static double cx[3 * 8], cy[3 * 8];
	int nc = 0;
	for (double c = branch(plo); c <= phi + 180 && nc < 24; c += 360)
		if (c >= plo - 30 && c <= phi + 30) {
			cx[nc] = w0, cy[nc++] = c;
			cx[nc] = w1, cy[nc++] = c;
			cx[nc] = NAN, cy[nc++] = NAN;
		}
	if (!nc) { /* the phase never comes near it: the nearest one */
		double c = fabs(branch(plo) - plo) < fabs(branch(phi) - phi) ? branch(plo)
									  : branch(phi);
		cx[0] = w0, cy[0] = c, cx[1] = w1, cy[1] = c, nc = 2;
	}
	plot_add(pp, "-180 deg (+ k 360)", cx, cy, (size_t)nc, 1, PLOT_DASHED);
	/* the phase axis: the curve and the lines, with room under them for
	   the legend */
	double ylo = fmin(plo, cy[0]), yhi = phi;
	for (int i = 0; i < nc; i++)
		if (isfinite(cy[i]))
			ylo = fmin(ylo, cy[i]), yhi = fmax(yhi, cy[i]);
	double ysp = yhi - ylo > 1 ? yhi - ylo : 10;
	double fs = co->font_scale > 1 ? co->font_scale : 1; /* bigger text, more room */
	pp->ymin = ylo - 0.45 * fs * ysp, pp->ymax = yhi + 0.06 * ysp;
	/* the margins: a segment from the curve to 0 dB at each phase
	   crossover, from -180 deg to the curve at each gain crossover */
	static double gx[3 * MAX_MARKS], gy[3 * MAX_MARKS], qx[3 * MAX_MARKS],
		qy[3 * MAX_MARKS];
	int ng = 0, nq = 0;
	for (size_t i = 0; i < m->n_gm && ng < 3 * MAX_MARKS; i++) {
		double w = m->gm[i].w_rad_s, g, ph;
		if (!(w > 0) || !at_w(r, w, &g, &ph))
			continue;
		gx[ng] = w, gy[ng++] = -m->gm[i].db;
		gx[ng] = w, gy[ng++] = 0;
		gx[ng] = NAN, gy[ng++] = NAN;
	}
	for (size_t i = 0; i < m->n_pm && nq < 3 * MAX_MARKS; i++) {
		double w = m->pm[i].w_rad_s, g, ph;
		if (!(w > 0) || !at_w(r, w, &g, &ph))
			continue;
		qx[nq] = w, qy[nq++] = branch(ph);
		qx[nq] = w, qy[nq++] = ph;
		qx[nq] = NAN, qy[nq++] = NAN;
	}
	if (m->n_gm && isfinite(m->gm_w_rad_s)) {
		snprintf(gml, sizeof gml, "gain margin%s (smallest %.4g dB at %.4g rad/s)",
			 m->n_gm > 1 ? "s" : "", m->gm_db, m->gm_w_rad_s);
		if (ng)
			plot_add(pg, gml, gx, gy, (size_t)ng, 1, PLOT_LINE);
		char t[32];
		snprintf(t, sizeof t, "GM %.4g dB", m->gm_db);
		plot_add_label(pg, m->gm_w_rad_s, fmax(fmin(-0.5 * m->gm_db, pg->ymax),
						       pg->ymin), t);
	} else {
		snprintf(gml, sizeof gml, "no phase crossover: gain margin infinite");
		plot_add_label(pg, w0, pg->ymax - 0.08 * (pg->ymax - pg->ymin), gml);
	}
	if (m->n_pm && isfinite(m->pm_w_rad_s)) {
		snprintf(pml, sizeof pml, "phase margin%s (smallest %.4g deg at %.4g rad/s)",
			 m->n_pm > 1 ? "s" : "", m->pm_deg, m->pm_w_rad_s);
		if (nq)
			plot_add(pp, pml, qx, qy, (size_t)nq, 1, PLOT_LINE);
		double g, ph;
		if (at_w(r, m->pm_w_rad_s, &g, &ph)) {
			char t[32];
			snprintf(t, sizeof t, "PM %.4g deg", m->pm_deg);
			plot_add_label(pp, m->pm_w_rad_s, 0.5 * (ph + branch(ph)), t);
		}
	} else {
		snprintf(pml, sizeof pml, "no gain crossover: phase margin infinite");
		plot_add_label(pp, w0, plo, pml);
	}
	return cli_plot(co, &fig);
}

/* ---- Nyquist -------------------------------------------------------- */

int loopfig_nyquist(const cli_common *co, const char *subject,
		    const fs_margins *m, const loopfig_response *r, double radius)
{
	if (!co->plot)
		return CLI_OK;
	if (r->n < 2)
		return cli_fail(FS_ERR_INPUT, "nyquist: no frequency response to draw");
	double *re = malloc(4 * r->n * sizeof *re);
	if (!re)
		return cli_fail(FS_ERR_NOMEM, "nyquist: out of memory");
	double *im = re + r->n, *mim = re + 2 * r->n, *mag = re + 3 * r->n;
	/* the view: every point within radius of the origin, -1 and 0 */
	double x0 = -1, x1 = 0, y0 = 0, y1 = 0, mmax = 0;
	for (size_t i = 0; i < r->n; i++) {
		mag[i] = pow(10, r->g[i] / 20);
		re[i] = mag[i] * cos(r->ph[i] * M_PI / 180);
		im[i] = mag[i] * sin(r->ph[i] * M_PI / 180);
		mim[i] = -im[i];
		if (isfinite(mag[i]))
			mmax = fmax(mmax, mag[i]);
		if (mag[i] <= radius) {
			x0 = fmin(x0, re[i]), x1 = fmax(x1, re[i]);
			y0 = fmin(y0, fmin(im[i], -im[i]));
			y1 = fmax(y1, fmax(im[i], -im[i]));
		}
	}
	double pad = 0.06 * fmax(x1 - x0, y1 - y0);
	x0 -= pad, x1 += pad, y0 -= pad, y1 += pad;
	pad = 0;
	char title[1024], crit[96];
	snprintf(title, sizeof title, "%s: Nyquist plot%s", subject,
		 mmax > radius ? " about -1" : "");
	plot_figure fig = { .title = title, .n = 1 };
	plot_panel *p = &fig.p[0];
	*p = (plot_panel){ .xlabel = "Re L(jw) [1]", .ylabel = "Im L(jw) [1]", .equal = true,
			   .xmin = x0 - pad, .xmax = x1 + pad, .ymin = y0 - pad,
			   .ymax = y1 + pad };
	plot_add(p, "L(jw), w > 0", re, im, r->n, 1, PLOT_LINE);
	plot_add(p, "L(-jw), w < 0", re, mim, r->n, 1, PLOT_DASHED);
	/* arrowheads along w > 0 (and along the mirror, which runs from
	   w = -inf to 0 back along it), at even arc lengths inside the view,
	   each in its curve's colour */
	enum { ARROWS = 6 };
	static double ax[2][ARROWS * 4], ay[2][ARROWS * 4];
	int na = 0;
	double span = fmax(x1 - x0, y1 - y0) + 2 * pad, len = 0;
	for (size_t i = 1; i < r->n; i++)
		if (mag[i] <= radius && mag[i - 1] <= radius)
			len += hypot(re[i] - re[i - 1], im[i] - im[i - 1]);
	double next = len / (ARROWS + 1), walked = 0;
	for (size_t i = 1; i < r->n && na + 4 <= ARROWS * 4 && len > 0; i++) {
		if (!(mag[i] <= radius && mag[i - 1] <= radius))
			continue;
		double dx = re[i] - re[i - 1], dy = im[i] - im[i - 1], d = hypot(dx, dy);
		walked += d;
		if (walked < next || !(d > 0))
			continue;
		next += len / (ARROWS + 1);
		double h = 0.03 * span;
		for (int side = 0; side < 2; side++) {
			double tx = re[i], ty = side ? -im[i] : im[i];
			double vx = side ? -dx / d : dx / d, vy = dy / d;
			double *X = ax[side] + na, *Y = ay[side] + na;
			X[0] = tx - h * (vx * 0.94 - vy * 0.34);
			Y[0] = ty - h * (vy * 0.94 + vx * 0.34);
			X[1] = tx, Y[1] = ty;
			X[2] = tx - h * (vx * 0.94 + vy * 0.34);
			Y[2] = ty - h * (vy * 0.94 - vx * 0.34);
			X[3] = NAN, Y[3] = NAN;
		}
		na += 4;
	}
	for (int side = 0; side < 2 && na; side++) {
		plot_add(p, NULL, ax[side], ay[side], (size_t)na, 1, PLOT_LINE);
		p->s[p->n - 1].color = 1 + side; /* the colour of its curve */
	}
	static double mx[1] = { -1 }, my[1] = { 0 };
	int enc = m->open_loop_unstable_poles - m->closed_loop_unstable_poles;
	/* N: the net counter-clockwise turns about -1, = P - Z */
	if (m->open_loop_unstable_poles || m->closed_loop_unstable_poles)
		snprintf(crit, sizeof crit, "-1: N = %d ccw (P %d, Z %d)", enc,
			 m->open_loop_unstable_poles, m->closed_loop_unstable_poles);
	else
		snprintf(crit, sizeof crit, "-1: N = 0 ccw");
	plot_add(p, crit, mx, my, 1, 1, PLOT_CROSSES);
	int rc = cli_plot(co, &fig);
	free(re);
	return rc;
}
