/*
 * curvefile.c - the one parser of CSV thrust tables and RASP .eng motor
 * files (contract in curvefile.h).  Both the loader (thrust.c) and the lint
 * (lint.c) read files through it, so that a file means the same to both.
 */
#include "files/curvefile.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/lines.h"
#include "base/units.h"

#define ENG_HEADER_HINT                                                       \
	"expected 7 fields: name diameter length delays propellant_mass "     \
	"total_mass manufacturer"
#define CSV_SEPS ",; \t\v\f"
#define WS " \t\v\f"
#define ENG_MAX_TOK 8

static void add(fs_curvefile *cf, long line, int col, bool error,
		const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;

static void add(fs_curvefile *cf, long line, int col, bool error,
		const char *fmt, ...)
{
	error ? cf->errors++ : cf->warnings++;
	if (cf->n_findings >= FS_CURVE_MAX_FINDINGS)
		return;
	fs_curve_finding *f = &cf->finding[cf->n_findings++];
	f->line = line;
	f->col = col;
	f->error = error;
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(f->msg, sizeof f->msg, fmt, ap);
	va_end(ap);
}

static fs_curve_motor *new_motor(fs_curvefile *cf)
{
	if (cf->n_motors == cf->cap_motors) {
		int cap = cf->cap_motors ? 2 * cf->cap_motors : 4;
		fs_curve_motor *m = realloc(cf->motor, (size_t)cap * sizeof *m);
		if (!m)
			return NULL;
		cf->motor = m;
		cf->cap_motors = cap;
	}
	fs_curve_motor *m = &cf->motor[cf->n_motors++];
	*m = (fs_curve_motor){0};
	return m;
}

static int push(fs_curve_motor *m, double t, double f)
{
	if (m->n == m->cap) {
		size_t cap = m->cap ? 2 * m->cap : 64;
		double *nt = realloc(m->t, cap * sizeof *nt);
		if (!nt)
			return -1;
		m->t = nt;
		double *nf = realloc(m->f, cap * sizeof *nf);
		if (!nf)
			return -1;
		m->f = nf;
		m->cap = cap;
	}
	m->t[m->n] = t;
	m->f[m->n++] = f;
	return 0;
}

/* A whole number token ending at a separator in seps (or the end). */
static int parse_num(char **p, double *v, const char *seps)
{
	char *end;
	if (**p == '\0' || strchr(seps, **p))
		return -1;
	*v = strtod(*p, &end);
	if (end == *p || (*end && !strchr(seps, *end)))
		return -1;
	*p = end;
	return 0;
}

static const char *token(const char *s, const char *seps, char *out,
			 size_t size)
{
	size_t n = strcspn(s, seps);
	if (n >= size)
		n = size - 1;
	memcpy(out, s, n);
	out[n] = '\0';
	return out;
}

/* Tracks the previous point of a curve for the checks between points. */
typedef struct {
	bool have;
	double t, f;
	long line;
} prev_pt;

/* Checks a point (line, col of its time); true when it may be kept. */
static bool check_point(fs_curvefile *cf, prev_pt *pv, double t, double f,
			long line, int col, int fcol)
{
	bool ok = true;
	if (!isfinite(t)) {
		add(cf, line, col, true, "time %g is not finite (expected seconds)", t);
		return false;
	}
	if (t < 0)
		ok = false, add(cf, line, col, true,
				"time %g s is negative (times start at 0 s)", t);
	else if (pv->have && t == pv->t)
		ok = false, add(cf, line, col, true, "duplicate time %g s (times "
				"must strictly increase)", t);
	else if (pv->have && t < pv->t)
		ok = false, add(cf, line, col, true, "time %g s is before the "
				"previous time %g s (times must strictly increase)",
				t, pv->t);
	if (!isfinite(f))
		ok = false, add(cf, line, fcol, true, "thrust %g is not finite", f);
	else if (f < 0)
		ok = false, add(cf, line, fcol, true, "negative thrust %g (thrust "
				"must be >= 0)", f);
	*pv = (prev_pt){true, t, f, line};
	return ok;
}

static int col_of(const char *base, const char *p)
{
	return (int)(p - base) + 1;
}

/* ------------------------------------------------------------- CSV */

static char *skip_ws(char *s)
{
	return s + strspn(s, WS);
}

static char *skip_sep(char *p)
{
	p = skip_ws(p);
	if (*p == ',' || *p == ';')
		p = skip_ws(p + 1);
	return p;
}

/* The unit a header column declares: "name_UNIT" with a known unit,
 * "name [UNIT]" or "name (UNIT)"; "" when none.  Returns false (with the
 * unit text in unit) when brackets hold an unknown unit. */
static bool column_unit(const char *col, bool force, char *unit, size_t n)
{
	double v;
	const char *o = strpbrk(col, "[(");
	unit[0] = '\0';
	if (o) {
		size_t len = strcspn(o + 1, "])");
		snprintf(unit, n, "%.*s", (int)len, o + 1);
		return force ? fs_units_force_parse(unit, &v)
			     : fs_units_time_parse(unit, &v);
	}
	const char *u = strrchr(col, '_');
	if (u && (force ? fs_units_force_parse(u + 1, &v)
			: fs_units_time_parse(u + 1, &v)))
		snprintf(unit, n, "%s", u + 1);
	return true;
}

/* The header line: two column names, each possibly with its unit. */
static void csv_header(fs_curvefile *cf, char *s, long line)
{
	char col[2][64], *p = skip_ws(s);
	int cols[2];
	cf->header_line = line;
	for (int i = 0; i < 2; i++) {
		size_t len = strcspn(p, i ? ",;" : ",;\t");
		if (!i && len == strlen(p))
			len = strcspn(p, WS);
		cols[i] = col_of(s, p);
		snprintf(col[i], sizeof col[i], "%.*s", (int)len, p);
		p = skip_sep(p + len);
	}
	char *bufs[2] = {cf->time_unit, cf->thrust_unit};
	for (int i = 0; i < 2; i++)
		if (!column_unit(col[i], i == 1, bufs[i], FS_CURVE_UNIT_MAX)) {
			char list[64];
			fs_units_force_list(list, sizeof list);
			add(cf, line, cols[i], true, "%s column '%s': unknown unit "
			    "'%s' (expected %s)", i ? "thrust" : "time", col[i],
			    bufs[i], i ? list : "s, ms");
			bufs[i][0] = '\0';
		}
}

static void csv_row(fs_curvefile *cf, fs_curve_motor *m, prev_pt *pv,
		    char *s, long line, bool first)
{
	char tok[48], *p = skip_ws(s), *tp = p;
	double t, f;
	if (parse_num(&p, &t, CSV_SEPS)) {
		if (first)
			return csv_header(cf, s, line);
		add(cf, line, col_of(s, tp), true, "time: cannot parse '%s' as a "
		    "number (expected two columns \"time,thrust\")",
		    token(tp, CSV_SEPS, tok, sizeof tok));
		return;
	}
	p = skip_sep(p);
	char *fp = p;
	if (*p == '\0' || *p == ',' || *p == ';') {
		add(cf, line, col_of(s, p), true, "missing thrust column (expected "
		    "two columns \"time,thrust\")");
		return;
	}
	if (parse_num(&p, &f, CSV_SEPS)) {
		if (first)
			return csv_header(cf, s, line);
		add(cf, line, col_of(s, fp), true, "thrust: cannot parse '%s' as a "
		    "number", token(fp, CSV_SEPS, tok, sizeof tok));
		return;
	}
	p = skip_sep(p);
	if (*p) {
		add(cf, line, col_of(s, p), true, "unexpected third column '%s' "
		    "(expected two columns \"time,thrust\")",
		    token(p, CSV_SEPS, tok, sizeof tok));
		return;
	}
	if (check_point(cf, pv, t, f, line, col_of(s, tp), col_of(s, fp)) &&
	    push(m, t, f))
		add(cf, line, 0, true, "out of memory");
	m->last_line = line;
}

static fs_status read_csv(fs_lines *r, fs_curvefile *cf)
{
	fs_curve_motor *m = new_motor(cf);
	if (!m)
		return FS_ERR_NOMEM;
	prev_pt pv = {0};
	bool first = true;
	fs_status st = FS_OK;
	char *s;
	while ((s = fs_lines_next(r, '#', &st, NULL)) != NULL) {
		if (*skip_ws(s) == '\0')
			continue;
		csv_row(cf, m, &pv, s, r->line, first);
		first = false;
	}
	cf->lines = r->line;
	if (m->n < 2)
		add(cf, r->line > 0 ? r->line : 1, 0, true, "%zu data point%s; a "
		    "thrust table needs at least 2 points", m->n,
		    m->n == 1 ? "" : "s");
	else if (pv.have && pv.f != 0)
		add(cf, pv.line, 0, false, "curve ends at thrust %g, not zero (the "
		    "thrust drops to zero after the last point)", pv.f);
	return st;
}

/* ------------------------------------------------------------- .eng */

typedef struct {
	fs_curvefile *cf;
	fs_curve_motor *m;  /* the current motor, NULL before the first  */
	prev_pt pv;
	size_t cur_n;       /* points of the current motor, good or bad  */
} eng_state;

static size_t split_ws(char *s, char **tok, size_t max)
{
	size_t n = 0;
	for (;;) {
		s += strspn(s, WS);
		if (!*s)
			return n;
		if (n < max)
			tok[n] = s;
		n++;
		s += strcspn(s, WS);
		if (*s)
			*s++ = '\0';
	}
}

static bool eng_num(eng_state *e, char *s, const char *base,
		    const char *field, long line, double *v)
{
	char *p = s;
	if (!parse_num(&p, v, "") && isfinite(*v))
		return true;
	add(e->cf, line, col_of(base, s), true, "%s: cannot parse '%.40s' as a "
	    "finite number", field, s);
	return false;
}

static bool eng_str(eng_state *e, const char *s, const char *base,
		    const char *field, long line, char *dst)
{
	snprintf(dst, FS_NAME_MAX, "%s", s);
	if (strlen(s) < FS_NAME_MAX)
		return true;
	add(e->cf, line, col_of(base, s), true, "%s '%.24s...' is longer than "
	    "%d characters", field, s, FS_NAME_MAX - 1);
	return false;
}

static bool eng_masses(eng_state *e, const fs_eng_info *in, long line,
		       int col)
{
	if (!(in->prop_mass_kg > 0)) {
		add(e->cf, line, col, true, "propellant_mass must be > 0 kg (got "
		    "%g)", in->prop_mass_kg);
		return false;
	}
	if (!(in->total_mass_kg > 0)) {
		add(e->cf, line, col, true, "total_mass must be > 0 kg (got %g)",
		    in->total_mass_kg);
		return false;
	}
	if (in->prop_mass_kg > in->total_mass_kg) {
		add(e->cf, line, col, true, "propellant_mass %g kg exceeds "
		    "total_mass %g kg (the propellant is part of the total)",
		    in->prop_mass_kg, in->total_mass_kg);
		return false;
	}
	return true;
}

static bool eng_parse_header(eng_state *e, char **tok, const char *base,
			     long line, fs_eng_info *in)
{
	bool ok = eng_str(e, tok[0], base, "name", line, in->name);
	ok &= eng_num(e, tok[1], base, "diameter", line, &in->diameter_mm);
	ok &= eng_num(e, tok[2], base, "length", line, &in->length_mm);
	ok &= eng_str(e, tok[3], base, "delays", line, in->delays);
	bool mp = eng_num(e, tok[4], base, "propellant_mass", line,
			  &in->prop_mass_kg);
	bool mt = eng_num(e, tok[5], base, "total_mass", line,
			  &in->total_mass_kg);
	ok &= eng_str(e, tok[6], base, "manufacturer", line, in->manufacturer);
	if (mp && mt)
		ok &= eng_masses(e, in, line, col_of(base, tok[4]));
	return ok && mp && mt;
}

/* Ends the current motor: it needs points and a zero-thrust end. */
static void eng_finish(eng_state *e)
{
	fs_curve_motor *m = e->m;
	if (!m)
		return;
	if (e->cur_n == 0)
		add(e->cf, m->header_line, 0, true, "motor '%s' has no data points "
		    "(expected \"time thrust\" lines after its header)",
		    m->info.name);
	else if (e->pv.f != 0)
		add(e->cf, e->pv.line, 0, true, "last point of motor '%s' has thrust "
		    "%g (a RASP curve must end with zero thrust)", m->info.name,
		    e->pv.f);
	e->m = NULL;
}

static fs_status eng_header(eng_state *e, char **tok, size_t nt,
			    const char *base, long line)
{
	eng_finish(e);
	fs_curve_motor *m = new_motor(e->cf);
	if (!m)
		return FS_ERR_NOMEM;
	m->header_line = m->last_line = line;
	e->m = m;
	e->pv = (prev_pt){0};
	e->cur_n = 0;
	if (nt != 7) {
		add(e->cf, line, 0, true, "motor header has %zu fields: "
		    ENG_HEADER_HINT, nt);
		snprintf(m->info.name, FS_NAME_MAX, "%s", tok[0]);
		return FS_OK;
	}
	m->header_ok = eng_parse_header(e, tok, base, line, &m->info);
	return FS_OK;
}

static void eng_point(eng_state *e, char **tok, const char *base, long line)
{
	double t = 0, f = 0;
	bool ok = eng_num(e, tok[0], base, "time", line, &t);
	ok = eng_num(e, tok[1], base, "thrust", line, &f) && ok;
	e->cur_n++;
	if (!ok)
		return;
	fs_curve_motor *m = e->m;
	if (!check_point(e->cf, &e->pv, t, f, line, col_of(base, tok[0]),
			 col_of(base, tok[1])))
		return;
	if ((m->n == 0 && t > 0 && push(m, 0, 0)) || push(m, t, f))
		add(e->cf, line, 0, true, "out of memory");
	m->last_line = line;
}

static fs_status eng_line(eng_state *e, char *s, long line)
{
	char *tok[ENG_MAX_TOK];
	size_t nt = split_ws(s, tok, ENG_MAX_TOK); /* tokens stay at their columns */
	if (nt == 0)
		return FS_OK;
	if (e->m && nt == 2)
		eng_point(e, tok, s, line);
	else if (!e->m && nt == 2)
		add(e->cf, line, 0, true, "data before the first motor header ("
		    ENG_HEADER_HINT ")");
	else if (e->m && e->cur_n > 0 && e->pv.f != 0 && nt != 7)
		add(e->cf, line, 0, true, "expected 2 fields \"time thrust\" (got "
		    "%zu)", nt);
	else
		return eng_header(e, tok, nt, s, line);
	return FS_OK;
}

static fs_status read_eng(fs_lines *r, fs_curvefile *cf)
{
	eng_state e = {.cf = cf};
	fs_status st = FS_OK, rs = FS_OK;
	char *s;
	while (!st && (s = fs_lines_next(r, ';', &rs, NULL)) != NULL)
		st = eng_line(&e, s, r->line);
	eng_finish(&e);
	cf->lines = r->line;
	if (!st && cf->n_motors == 0)
		add(cf, r->line > 0 ? r->line : 1, 0, true, "no motor found ("
		    ENG_HEADER_HINT ")");
	return st ? st : rs;
}

/* ------------------------------------------------------------- API */

/* One reader per curve format of format.h. */
typedef fs_status (*curve_reader)(fs_lines *r, fs_curvefile *cf);
static const struct {
	fs_format format;
	curve_reader read;
} readers[] = {
	{FS_FORMAT_CSV, read_csv},
	{FS_FORMAT_ENG, read_eng},
};

fs_status fs_curvefile_read(const char *path, fs_format format,
			    fs_curvefile *cf, fs_error *err)
{
	memset(cf, 0, sizeof *cf);
	cf->format = format;
	curve_reader read = NULL;
	for (size_t i = 0; i < sizeof readers / sizeof readers[0]; i++)
		if (readers[i].format == format)
			read = readers[i].read;
	if (!read)
		return fs_error_set(err, FS_ERR_INPUT, "%s: not a thrust-curve "
				    "file (expected .csv or .eng)", path ? path : "");
	fs_lines r;
	fs_status st = fs_lines_open(&r, path, err);
	if (st)
		return st;
	st = read(&r, cf);
	long at = r.line + 1;
	fs_error last = r.last;
	fs_lines_close(&r);
	if (st == FS_ERR_NOMEM)
		return fs_error_set(err, st, "%s: out of memory", path);
	if (st && last.status)
		return fs_error_set(err, last.status, "%s", last.msg);
	if (st)
		return fs_error_set(err, FS_ERR_IO, "%s:%ld: read error", path, at);
	return FS_OK;
}

const fs_curve_finding *fs_curvefile_first_error(const fs_curvefile *cf)
{
	for (size_t i = 0; i < cf->n_findings; i++)
		if (cf->finding[i].error)
			return &cf->finding[i];
	return NULL;
}

void fs_curvefile_clear(fs_curvefile *cf)
{
	if (!cf)
		return;
	for (int i = 0; i < cf->n_motors; i++) {
		free(cf->motor[i].t);
		free(cf->motor[i].f);
	}
	free(cf->motor);
	cf->motor = NULL;
	cf->n_motors = cf->cap_motors = 0;
}
