/*
 * lint.c - thrust-curve lint (lint.h).  A line-by-line scan that keeps
 * going after a problem, so that one run lists them all.
 */
#include "lint.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static void add(fs_lint_report *r, int line, bool error, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 4, 5)))
#endif
	;

static void add(fs_lint_report *r, int line, bool error, const char *fmt, ...)
{
	error ? r->errors++ : r->warnings++;
	if (r->n >= FS_LINT_MAX)
		return;
	fs_lint_finding *f = &r->f[r->n++];
	f->line = line;
	f->error = error;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(f->msg, sizeof f->msg, fmt, ap);
	va_end(ap);
}

/* Splits s (modified) into at most max whitespace/comma/semicolon fields. */
static int fields(char *s, char **out, int max, const char *seps)
{
	int n = 0;
	for (char *t = strtok(s, seps); t; t = strtok(NULL, seps))
		if (n < max)
			out[n++] = t;
		else
			n++;
	return n;
}

static bool number(const char *s, double *v)
{
	char *end;
	errno = 0;
	*v = strtod(s, &end);
	return end != s && !*end && !errno && isfinite(*v);
}

typedef struct {
	double t_prev, T_prev;
	int points, line_last;
	bool have;
} curve_state;

static void point(fs_lint_report *r, curve_state *c, int line, double t, double T)
{
	if (T < 0)
		add(r, line, true, "negative thrust %g (thrust must be >= 0)", T);
	if (c->have && t == c->t_prev)
		add(r, line, true, "duplicate time %g s (times must strictly increase)", t);
	else if (c->have && t < c->t_prev)
		add(r, line, true, "time %g s is before the previous time %g s "
		    "(times must strictly increase)", t, c->t_prev);
	if (t < 0)
		add(r, line, true, "negative time %g s", t);
	c->t_prev = t;
	c->T_prev = T;
	c->have = true;
	c->points++;
	c->line_last = line;
}

static void end_curve(fs_lint_report *r, curve_state *c, bool rasp, int hline)
{
	if (c->points == 0 && rasp)
		add(r, hline, true, "motor has no data points");
	else if (rasp && c->T_prev != 0)
		add(r, c->line_last, true, "last point has thrust %g; a RASP curve "
		    "ends with a zero-thrust point", c->T_prev);
	else if (!rasp && c->have && c->T_prev != 0)
		add(r, c->line_last, false, "curve ends at thrust %g, not zero (the "
		    "thrust drops to zero after the last point)", c->T_prev);
	memset(c, 0, sizeof *c);
}

static void rasp_header(fs_lint_report *r, char **f, int n, int line)
{
	static const char *const names[] = {"name", "diameter", "length", "delays",
					    "propellant mass", "total mass",
					    "manufacturer"};
	r->motors++;
	if (n != 7) {
		add(r, line, true, "header has %d fields, expected 7: name diameter "
		    "length delays propellant_mass total_mass manufacturer", n);
		return;
	}
	double v[7];
	for (int i = 1; i < 6; i++)
		if (i != 3 && !number(f[i], &v[i]))
			add(r, line, true, "header %s '%s' is not a number", names[i], f[i]);
	if (number(f[4], &v[4]) && number(f[5], &v[5])) {
		if (v[4] <= 0 || v[5] <= 0)
			add(r, line, true, "masses must be positive (propellant %g, total %g kg)",
			    v[4], v[5]);
		else if (v[4] > v[5])
			add(r, line, true, "propellant mass %g kg above total mass %g kg",
			    v[4], v[5]);
	}
}

/* Reads the next non-blank line's fields (comments stripped); 0 at EOF. */
static int next_fields(FILE *fp, char comment, const char *seps, char *buf,
		       size_t cap, char **f, int *line)
{
	while (fgets(buf, (int)cap, fp)) {
		(*line)++;
		char *c = strchr(buf, comment);
		if (c)
			*c = '\0';
		int n = fields(buf, f, 16, seps);
		if (n)
			return n;
	}
	return 0;
}

static void lint_csv(FILE *fp, fs_lint_report *r)
{
	char buf[1024], *f[16];
	int line = 0, n;
	bool first = true;
	curve_state c = {0};
	while ((n = next_fields(fp, '#', " \t\r\n,;", buf, sizeof buf, f, &line))) {
		double t, T;
		bool ok = n == 2 && number(f[0], &t) && number(f[1], &T);
		if (!ok && first && n == 2) {
			first = false; /* the one header line */
			continue;
		}
		first = false;
		if (!ok) {
			add(r, line, true, "expected two numbers time,thrust, got %d field%s%s",
			    n, n == 1 ? "" : "s", n == 2 ? " that do not parse" : "");
			continue;
		}
		point(r, &c, line, t, T);
	}
	if (c.points < 2)
		add(r, line, true, "%d data point%s; a curve needs at least 2", c.points,
		    c.points == 1 ? "" : "s");
	end_curve(r, &c, false, 0);
}

static void lint_rasp(FILE *fp, fs_lint_report *r)
{
	char buf[1024], *f[16];
	int line = 0, n, hline = 0;
	bool in_motor = false;
	curve_state c = {0};
	while ((n = next_fields(fp, ';', " \t\r\n", buf, sizeof buf, f, &line))) {
		double t, T;
		bool numeric = n == 2 && number(f[0], &t) && number(f[1], &T);
		if (!numeric && (n != 2 || !in_motor || c.points)) {
			if (in_motor)
				end_curve(r, &c, true, hline);
			rasp_header(r, f, n, line);
			in_motor = true;
			hline = line;
			continue;
		}
		if (!numeric) {
			add(r, line, true, "expected two numbers (time, thrust)");
			continue;
		}
		if (!in_motor)
			add(r, line, true, "data before the motor header");
		point(r, &c, line, t, T);
	}
	if (in_motor)
		end_curve(r, &c, true, hline);
	else
		add(r, 0, true, "no motor header found");
}

static bool is_eng(const char *path)
{
	size_t l = strlen(path);
	return l > 4 && strcasecmp(path + l - 4, ".eng") == 0;
}

fs_status fs_lint_file(const char *path, fs_lint_report *r, fs_error *err)
{
	memset(r, 0, sizeof *r);
	FILE *fp = fopen(path, "r");
	if (!fp)
		return fs_error_set(err, FS_ERR_IO, "%s: cannot open: %s", path,
				    strerror(errno));
	if (is_eng(path))
		lint_rasp(fp, r);
	else
		lint_csv(fp, r);
	fclose(fp);
	return FS_OK;
}

double fs_lint_burn_time(const fs_thrust *th, double frac)
{
	double t0 = fs_thrust_burn_start(th), t1 = fs_thrust_burn_end(th);
	double lvl = frac * fs_thrust_peak(th);
	if (!isfinite(t1) || !(t1 > t0))
		return t1 - t0;
	/* fine scan with linear interpolation of the level crossings: exact
	   for piecewise-linear curves up to the scan's rounding */
	const int n = 200000;
	double first = NAN, last = NAN, tp = t0, vp = fs_thrust_eval(th, t0);
	for (int i = 1; i <= n; i++) {
		double t = t0 + (t1 - t0) * i / n, v = fs_thrust_eval(th, t);
		if ((vp <= lvl) != (v <= lvl)) {
			double tc = tp + (t - tp) * (lvl - vp) / (v - vp);
			if (isnan(first))
				first = tc;
			last = tc;
		}
		tp = t;
		vp = v;
	}
	if (isnan(first))
		return 0;
	return first == last ? t1 - first : last - first;
}
