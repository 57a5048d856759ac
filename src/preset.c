/*
 * preset.c - YAML model and preset files (libfyaml document API) and dotted
 * path overrides.  One table of scalar fields serves both: a YAML section is
 * read by looking each table entry up in its mapping, and --set finds the
 * same entry by its path.
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "preset.h"

#include <ctype.h>
#include <errno.h>
#include <libfyaml.h>
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run.h"
#include "safefile.h"
#include "textfile.h"

/* A preset or model file larger than this is refused before parsing. */
#define FS_PRESET_FILE_MAX (4u << 20) /* bytes */

typedef enum {
	F_NUM,     /* any finite number              */
	F_POS,     /* finite, > 0                    */
	F_NONNEG,  /* finite, >= 0                   */
	F_BOOL,
	F_LONG,    /* integer >= 1                   */
	F_INT,     /* any whole number (long)        */
	F_STR,
	F_PATH,    /* string, relative to the file   */
	F_ENUM,
	F_MASS     /* name of a vehicle mass -> index */
} field_type;

typedef struct {
	const char *path;   /* dotted path, also section.key in YAML  */
	field_type type;
	size_t off;         /* offset in fs_config                    */
	const char *const *names; /* F_ENUM values, NULL-terminated   */
	const char *unit;   /* for messages                           */
} field;

static const char *const shape_names[] = {"step", "pulse", "trapezoid", "table", NULL};
static const char *const interp_names[] = {"linear", "steffen", NULL};
static const char *const stab_names[] = {"damper", "simple", NULL};
#define mode_names fs_mode_names
#define units_names fs_units_system_names
/* the holds of loop.h's fs_hold, in its order */
static const char *const stab_hold_names[] = {"impulse", "zoh", "foh", NULL};
static const char *const actuator_names[] = {"ideal", "second_order", NULL};
static const char *const overrun_names[] = {"trip", "tolerate", NULL};
static const char *const integrator_names[] = {"discrete", "cvode", NULL};
static const char *const computer_names[] = {"continuous", "sampled", NULL};

#define OFF(member) offsetof(fs_config, member)

static const field fields[] = {
	{"units.system", F_ENUM, OFF(model.units), units_names, ""},
	{"units.g", F_POS, OFF(model.g), NULL, "length/s^2"},
	{"vehicle.attach", F_MASS, OFF(model.attach), NULL, ""},
	{"motor.mass", F_POS, OFF(model.motor.m0), NULL, "mass"},
	{"motor.isp", F_POS, OFF(model.motor.isp_s), NULL, "s"},
	{"motor.burn_rate", F_NONNEG, OFF(model.motor.burn_rate), NULL, "mass/s"},
	{"motor.propellant_mass", F_NONNEG, OFF(model.motor.m_prop), NULL, "mass"},
	{"motor.link.k", F_POS, OFF(model.motor_link_k), NULL, "force/length"},
	{"motor.link.c", F_NONNEG, OFF(model.motor_link_c), NULL, "force*s/length"},
	{"strut.transducer_k", F_POS, OFF(model.transducer_k), NULL, "force/length"},
	{"strut.actuator_k", F_POS, OFF(model.actuator_k), NULL, "force/length"},
	{"strut.k", F_POS, OFF(model.strut_k), NULL, "force/length"},
	{"strut.analog_link.k", F_POS, OFF(model.analog_k), NULL, "force/length"},
	{"strut.analog_link.c", F_NONNEG, OFF(model.analog_c), NULL, "force*s/length"},
	{"thrust.shape", F_ENUM, OFF(thrust.shape), shape_names, ""},
	{"thrust.start", F_NONNEG, OFF(thrust.start_s), NULL, "s"},
	{"thrust.peak", F_POS, OFF(thrust.peak), NULL, "force"},
	{"thrust.rise", F_POS, OFF(thrust.rise_s), NULL, "s"},
	{"thrust.fall", F_POS, OFF(thrust.fall_s), NULL, "s"},
	{"thrust.impulse", F_POS, OFF(thrust.impulse), NULL, "force*s"},
	{"thrust.burn_time", F_POS, OFF(thrust.burn_time_s), NULL, "s"},
	{"thrust.duration", F_POS, OFF(thrust.duration_s), NULL, "s"},
	{"thrust.file", F_PATH, OFF(thrust.file), NULL, ""},
	{"thrust.motor", F_STR, OFF(thrust.motor), NULL, ""},
	{"thrust.units", F_STR, OFF(thrust.units), NULL, ""},
	{"thrust.interp", F_ENUM, OFF(thrust.interp), interp_names, ""},
	{"thrust.scale", F_POS, OFF(thrust.scale), NULL, ""},
	{"thrust.time_scale", F_POS, OFF(thrust.time_scale), NULL, ""},
	{"stabilizer.kind", F_ENUM, OFF(stabilizer.kind), stab_names, ""},
	{"stabilizer.enabled", F_BOOL, OFF(stabilizer.enabled), NULL, ""},
	{"stabilizer.attach", F_MASS, OFF(stabilizer.attach), NULL, ""},
	{"stabilizer.omega", F_POS, OFF(stabilizer.omega), NULL, "rad/s"},
	{"stabilizer.sk", F_NUM, OFF(stabilizer.sk), NULL, ""},
	{"stabilizer.zeta", F_POS, OFF(stabilizer.zeta), NULL, ""},
	{"stabilizer.mvm", F_POS, OFF(stabilizer.mvm), NULL, "mass"},
	{"stabilizer.sc", F_NUM, OFF(stabilizer.sc), NULL, ""},
	{"stabilizer.k_ref", F_POS, OFF(stabilizer.k_ref), NULL, "force/length"},
	{"stabilizer.c_ref", F_NONNEG, OFF(stabilizer.c_ref), NULL, "force*s/length"},
	{"actuator.kind", F_ENUM, OFF(actuator.kind), actuator_names, ""},
	{"actuator.bandwidth", F_POS, OFF(actuator.bandwidth_hz), NULL, "Hz"},
	{"actuator.zeta", F_POS, OFF(actuator.zeta), NULL, ""},
	{"sensors.force_bias", F_NUM, OFF(sensors.force_bias), NULL, "force"},
	{"sensors.force_scale", F_NUM, OFF(sensors.force_scale), NULL, ""},
	{"sensors.force_noise", F_NONNEG, OFF(sensors.force_noise), NULL, "force RMS"},
	{"sensors.accel_bias", F_NUM, OFF(sensors.accel_bias), NULL, "length/s^2"},
	{"sensors.accel_scale", F_NUM, OFF(sensors.accel_scale), NULL, ""},
	{"sensors.accel_noise", F_NONNEG, OFF(sensors.accel_noise), NULL, "length/s^2 RMS"},
	{"sensors.mass_error", F_NUM, OFF(sensors.mass_error), NULL, ""},
	{"sensors.noise_bandwidth", F_POS, OFF(sensors.noise_bandwidth_hz), NULL, "Hz"},
	{"sensors.seed", F_NUM, OFF(sensors.seed), NULL, ""},
	{"reference.e", F_NUM, OFF(reference.e), NULL, ""},
	{"reference.f", F_NUM, OFF(reference.f), NULL, ""},
	{"reference.compensation", F_ENUM, OFF(reference.compensation),
	 fs_compensation_names, ""},
	{"run.mode", F_ENUM, OFF(run.mode), mode_names, ""},
	{"run.integrator", F_ENUM, OFF(run.integrator), integrator_names, ""},
	{"run.computer", F_ENUM, OFF(run.computer), computer_names, ""},
	{"run.mass_tol", F_POS, OFF(run.mass_tol), NULL, ""},
	{"run.duration", F_POS, OFF(run.duration_s), NULL, "s"},
	{"run.output_rate", F_POS, OFF(run.output_rate_hz), NULL, "Hz"},
	{"run.rtol", F_POS, OFF(run.rtol), NULL, ""},
	{"run.atol", F_POS, OFF(run.atol), NULL, "length"},
	{"run.max_step", F_NONNEG, OFF(run.max_step_s), NULL, "s"},
	{"run.max_steps", F_LONG, OFF(run.max_steps), NULL, ""},
	{"run.record_filter", F_NONNEG, OFF(run.record_filter_hz), NULL, "Hz"},
	{"live.rate", F_POS, OFF(live.rate_hz), NULL, "Hz"},
	{"live.duration", F_NONNEG, OFF(live.duration_s), NULL, "s"},
	{"live.warmup", F_NONNEG, OFF(live.warmup_s), NULL, "s"},
	{"live.stroke", F_POS, OFF(live.stroke), NULL, "length"},
	{"live.rate_limit", F_POS, OFF(live.rate_limit), NULL, "length/s"},
	{"live.hold", F_NUM, OFF(live.hold), NULL, "length"},
	{"live.force_limit", F_POS, OFF(live.force_limit), NULL, "force"},
	{"live.load_cell_rating", F_POS, OFF(live.load_cell_rating), NULL, "force"},
	{"live.accel_limit", F_POS, OFF(live.accel_limit), NULL, "length/s^2"},
	{"live.stale_periods", F_LONG, OFF(live.stale_periods), NULL, "periods"},
	{"live.overrun_policy", F_ENUM, OFF(live.overrun_policy), overrun_names, ""},
	{"live.overrun_limit", F_LONG, OFF(live.overrun_limit), NULL, "periods"},
	{"live.tare_max_force", F_NONNEG, OFF(live.tare_max_force), NULL, "force"},
	{"live.tare_max_accel", F_NONNEG, OFF(live.tare_max_accel), NULL, "length/s^2"},
	{"live.adc_bits", F_INT, OFF(live.adc_bits), NULL, "bits"},
	{"live.force_range", F_POS, OFF(live.force_range), NULL, "force"},
	{"live.accel_range", F_POS, OFF(live.accel_range), NULL, "length/s^2"},
	{"live.delay_samples", F_INT, OFF(live.delay_samples), NULL, "samples"},
	{"live.spin_us", F_NONNEG, OFF(live.spin_us), NULL, "us"},
	{"live.cpu", F_INT, OFF(live.cpu), NULL, ""},
	{"live.priority", F_LONG, OFF(live.priority), NULL, ""},
	{"live.ring_samples", F_LONG, OFF(live.ring_samples), NULL, "samples"},
	{"live.computer", F_ENUM, OFF(live.computer), fs_live_computer_names, ""},
	{"stability.at", F_NONNEG, OFF(stability.at_s), NULL, "s"},
	{"stability.ts", F_NONNEG, OFF(stability.ts_s), NULL, "s"},
	{"stability.hold", F_ENUM, OFF(stability.hold), stab_hold_names, ""},
	{"stability.delay", F_NONNEG, OFF(stability.delay_s), NULL, "s"},
	{"intended.split", F_BOOL, OFF(intended.split), NULL, ""},
	{"intended.grounded", F_BOOL, OFF(intended.grounded), NULL, ""},
	{"run.max_wall", F_NONNEG, OFF(run.max_wall_s), NULL, "s"},
	{"run.max_memory", F_NONNEG, OFF(run.max_memory_mb), NULL, "MB"},
};
#define N_FIELDS (sizeof fields / sizeof fields[0])

/* Where a value came from, for messages: "file:line:col: " or "--set ". */
typedef struct {
	char where[FS_PATH_MAX + 32];
	const char *dir; /* directory for relative paths */
} origin;

/* --------------------------------------------------------- value parse */

static bool parse_number(const char *s, double *out)
{
	char *end;
	errno = 0;
	double v = strtod(s, &end);
	while (end && isspace((unsigned char)*end))
		end++;
	if (end == s || *end || errno == ERANGE)
		return false;
	*out = v;
	return true;
}

static bool parse_bool(const char *s, bool *out)
{
	static const char *const t[] = {"true", "yes", "on", "1"};
	static const char *const f[] = {"false", "no", "off", "0"};
	for (int i = 0; i < 4; i++) {
		if (strcmp(s, t[i]) == 0) return (*out = true), true;
		if (strcmp(s, f[i]) == 0) return (*out = false), true;
	}
	return false;
}

static void list_names(const char *const *names, char *buf, size_t n)
{
	buf[0] = '\0';
	for (int i = 0; names[i]; i++) {
		size_t l = strlen(buf);
		snprintf(buf + l, n - l, "%s%s", i ? ", " : "", names[i]);
	}
}

static void list_masses(const fs_model *m, char *buf, size_t n)
{
	buf[0] = '\0';
	for (int i = 0; i < m->n_masses; i++) {
		size_t l = strlen(buf);
		snprintf(buf + l, n - l, "%s%s", i ? ", " : "", m->masses[i].name);
	}
}

static fs_status bad(const origin *o, const field *f, fs_error *err,
		     const char *what, const char *text)
{
	return fs_error_set(err, FS_ERR_INPUT, "%s%s: %s (got '%s')", o->where,
			    f->path, what, text);
}

static fs_status set_number(const field *f, double *dst, const char *text,
			    const origin *o, fs_error *err)
{
	double v;
	char what[128];
	snprintf(what, sizeof what, "expected a %snumber%s%s",
		 f->type == F_POS ? "positive finite " :
		 f->type == F_NONNEG ? "finite non-negative " : "finite ",
		 *f->unit ? " in " : "", f->unit);
	if (!parse_number(text, &v) || !isfinite(v) ||
	    (f->type == F_POS && v <= 0) || (f->type == F_NONNEG && v < 0))
		return bad(o, f, err, what, text);
	*dst = v;
	return FS_OK;
}

static fs_status set_enum(const field *f, fs_config *c, const char *text,
			  const origin *o, fs_error *err)
{
	for (int i = 0; f->names[i]; i++)
		if (strcmp(text, f->names[i]) == 0) {
			*(int *)((char *)c + f->off) = i;
			if (f->off == OFF(model.units))
				c->model.g = i == FS_UNITS_N_M_S ? FS_G_M_PER_S2 : FS_G_IN_PER_S2;
			return FS_OK;
		}
	char list[256], what[300];
	list_names(f->names, list, sizeof list);
	snprintf(what, sizeof what, "expected one of %s", list);
	return bad(o, f, err, what, text);
}

static fs_status set_mass(const field *f, fs_config *c, const char *text,
			  const origin *o, fs_error *err)
{
	int i = fs_model_find_mass(&c->model, text);
	if (i < 0) {
		char list[1024], what[1100];
		list_masses(&c->model, list, sizeof list);
		snprintf(what, sizeof what, "unknown mass; expected one of %s", list);
		return bad(o, f, err, what, text);
	}
	*(int *)((char *)c + f->off) = i;
	return FS_OK;
}

static fs_status set_string(const field *f, fs_config *c, const char *text,
			    const origin *o, fs_error *err)
{
	char *dst = (char *)c + f->off;
	size_t cap = f->off == OFF(thrust.file) ? FS_PATH_MAX
		     : f->off == OFF(thrust.units) ? FS_THRUST_UNIT_MAX : FS_NAME_MAX;
	int n;
	if (f->type == F_PATH && text[0] != '/' && o->dir && *o->dir)
		n = snprintf(dst, cap, "%s/%s", o->dir, text);
	else
		n = snprintf(dst, cap, "%s", text);
	if (n < 0 || (size_t)n >= cap)
		return bad(o, f, err, "too long", text);
	if (f->type == F_PATH) {
		FILE *fp = fopen(dst, "r");
		if (!fp) {
			char what[300];
			snprintf(what, sizeof what, "cannot open '%s': %s", dst,
				 strerror(errno));
			return bad(o, f, err, what, text);
		}
		fclose(fp);
	}
	return FS_OK;
}

static fs_status set_field(const field *f, fs_config *c, const char *text,
			   const origin *o, fs_error *err)
{
	bool b;
	double v;
	switch (f->type) {
	case F_NUM:
	case F_POS:
	case F_NONNEG:
		return set_number(f, (double *)((char *)c + f->off), text, o, err);
	case F_BOOL:
		if (!parse_bool(text, &b))
			return bad(o, f, err, "expected true or false", text);
		*(bool *)((char *)c + f->off) = b;
		return FS_OK;
	case F_LONG:
		if (!parse_number(text, &v) || v < 1 || v > 1e12 || v != floor(v))
			return bad(o, f, err, "expected a whole number >= 1", text);
		*(long *)((char *)c + f->off) = (long)v;
		return FS_OK;
	case F_INT:
		if (!parse_number(text, &v) || fabs(v) > 1e12 || v != floor(v))
			return bad(o, f, err, "expected a whole number", text);
		*(long *)((char *)c + f->off) = (long)v;
		return FS_OK;
	case F_ENUM:
		return set_enum(f, c, text, o, err);
	case F_MASS:
		return set_mass(f, c, text, o, err);
	case F_STR:
	case F_PATH:
		return set_string(f, c, text, o, err);
	}
	return FS_ERR_INPUT;
}

static const field *find_field(const char *path)
{
	for (size_t i = 0; i < N_FIELDS; i++)
		if (strcmp(fields[i].path, path) == 0)
			return &fields[i];
	return NULL;
}

/* ------------------------------------------------------------- YAML walk */

typedef struct {
	const char *file;
	const char *dir;
	fs_error *err;
	fs_config *cfg;   /* where the source marks go                 */
	int file_id;      /* fs_mark.file: 0 the preset, 1 the model   */
} yctx;

/* ------------------------------------------------------------ marks */

static int find_mark(const fs_config *c, const char *path)
{
	for (int i = 0; i < c->n_marks; i++)
		if (strcmp(c->marks[i].path, path) == 0)
			return i;
	return -1;
}

static void mark_set(fs_config *c, const char *path, int file, int line, int col)
{
	if (!c || strlen(path) >= sizeof c->marks[0].path)
		return;
	int i = find_mark(c, path);
	if (i < 0 && c->n_marks == FS_MAX_MARKS)
		return;
	if (i < 0)
		i = c->n_marks++;
	fs_mark *m = &c->marks[i];
	snprintf(m->path, sizeof m->path, "%s", path);
	m->file = file;
	m->line = line;
	m->col = col;
}

static void node_pos(struct fy_node *n, int *line, int *col);

/* Records where the node of path is, for checks after parsing. */
static void ymark(const yctx *y, const char *path, struct fy_node *at)
{
	int line, col;
	node_pos(at, &line, &col);
	if (line > 0)
		mark_set(y->cfg, path, y->file_id, line, col);
}

/* 1-based line and column of a node (the first scalar in it). */
static void node_pos_own(struct fy_node *n, int *line, int *col)
{
	*line = *col = 0;
	while (n) {
		if (fy_node_get_type(n) == FYNT_SCALAR) {
			struct fy_token *t = fy_node_get_scalar_token(n);
			const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
			if (m) {
				*line = m->line + 1;
				*col = m->column + 1;
			}
			return;
		}
		void *it = NULL;
		if (fy_node_get_type(n) == FYNT_MAPPING) {
			struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
			n = p ? fy_node_pair_key(p) : NULL;
		} else {
			n = fy_node_sequence_iterate(n, &it);
		}
	}
}

/* As node_pos_own; a node with no scalar token of its own (a null value,
 * {} or []) takes the position of the mapping key that holds it, or of an
 * enclosing one. */
static void node_pos(struct fy_node *n, int *line, int *col)
{
	node_pos_own(n, line, col);
	for (struct fy_node *c = n; c && !*line; c = fy_node_get_parent(c)) {
		struct fy_node *p = fy_node_get_parent(c);
		if (!p || fy_node_get_type(p) != FYNT_MAPPING)
			continue;
		void *it = NULL;
		struct fy_node_pair *pr;
		while ((pr = fy_node_mapping_iterate(p, &it)))
			if (fy_node_pair_value(pr) == c) {
				node_pos_own(fy_node_pair_key(pr), line, col);
				break;
			}
	}
}

static fs_status yerr(const yctx *y, struct fy_node *at, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;

static fs_status yerr(const yctx *y, struct fy_node *at, const char *fmt, ...)
{
	char msg[FS_ERROR_MSG_MAX];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(msg, sizeof msg, fmt, ap);
	va_end(ap);
	int line, col;
	node_pos(at, &line, &col);
	return fs_error_set(y->err, FS_ERR_INPUT, "%s:%d:%d: %s", y->file, line,
			    col, msg);
}

static void yorigin(const yctx *y, struct fy_node *at, origin *o)
{
	int line, col;
	node_pos(at, &line, &col);
	snprintf(o->where, sizeof o->where, "%s:%d:%d: ", y->file, line, col);
	o->dir = y->dir;
}

static const char *type_name(struct fy_node *n)
{
	switch (fy_node_get_type(n)) {
	case FYNT_SCALAR: return "a scalar";
	case FYNT_SEQUENCE: return "a list";
	case FYNT_MAPPING: return "a mapping";
	}
	return "?";
}

/* Requires n to be a mapping; `what` names it for the message. */
static fs_status need_map(const yctx *y, struct fy_node *n, struct fy_node *at,
			  const char *what)
{
	if (n && fy_node_get_type(n) == FYNT_MAPPING)
		return FS_OK;
	return yerr(y, n ? n : at, "%s: wrong type: expected a mapping, got %s",
		    what, n ? type_name(n) : "nothing");
}

/* Unknown-key check: every key of map must be in allowed (NULL-ended). */
static fs_status check_keys(const yctx *y, struct fy_node *map,
			    const char *section, const char *const *allowed)
{
	void *it = NULL;
	struct fy_node_pair *p;
	while ((p = fy_node_mapping_iterate(map, &it))) {
		struct fy_node *k = fy_node_pair_key(p);
		const char *key = k ? fy_node_get_scalar0(k) : NULL;
		bool ok = false;
		for (int i = 0; key && allowed[i]; i++)
			ok |= strcmp(key, allowed[i]) == 0;
		if (!ok) {
			char list[512];
			list_names(allowed, list, sizeof list);
			return yerr(y, k, "%s%s%s: unknown key (expected one of %s)",
				    section, *section ? "." : "", key ? key : "?", list);
		}
	}
	return FS_OK;
}

static struct fy_node *key_node(struct fy_node *map, const char *key)
{
	void *it = NULL;
	struct fy_node_pair *p;
	while ((p = fy_node_mapping_iterate(map, &it))) {
		const char *k = fy_node_get_scalar0(fy_node_pair_key(p));
		if (k && strcmp(k, key) == 0)
			return fy_node_pair_key(p);
	}
	return NULL;
}

static const char *scalar(const yctx *y, struct fy_node *v, struct fy_node *at,
			  const char *path, fs_status *st)
{
	if (!v || fy_node_get_type(v) != FYNT_SCALAR) {
		*st = yerr(y, v ? v : at, "%s: wrong type: expected a value, got %s",
			   path, v ? type_name(v) : "nothing");
		return NULL;
	}
	*st = FS_OK;
	const char *s = fy_node_get_scalar0(v);
	return s ? s : "";
}

/* Reads every table field under `section` that map holds (table order). */
static fs_status read_fields(const yctx *y, struct fy_node *map,
			     const char *section, fs_config *c)
{
	size_t sl = strlen(section);
	for (size_t i = 0; i < N_FIELDS; i++) {
		const field *f = &fields[i];
		if (strncmp(f->path, section, sl) || f->path[sl] != '.' ||
		    strchr(f->path + sl + 1, '.'))
			continue;
		const char *key = f->path + sl + 1;
		struct fy_node *v = fy_node_mapping_lookup_by_string(map, key, FY_NT);
		if (!v)
			continue;
		fs_status st;
		const char *text = scalar(y, v, key_node(map, key), f->path, &st);
		if (st)
			return st;
		origin o;
		yorigin(y, v, &o);
		ymark(y, f->path, v);
		if ((st = set_field(f, c, text, &o, y->err)))
			return st;
	}
	return FS_OK;
}

/* The allowed keys of a section, from the table plus extra ones. */
static fs_status section(const yctx *y, struct fy_node *map, const char *name,
			 const char *const *extra, fs_config *c)
{
	const char *allowed[64];
	int n = 0;
	size_t sl = strlen(name);
	for (size_t i = 0; i < N_FIELDS && n < 48; i++) {
		const char *p = fields[i].path;
		if (!strncmp(p, name, sl) && p[sl] == '.' && !strchr(p + sl + 1, '.'))
			allowed[n++] = p + sl + 1;
	}
	for (int i = 0; extra && extra[i] && n < 63; i++)
		allowed[n++] = extra[i];
	allowed[n] = NULL;
	ymark(y, name, map);
	fs_status st = check_keys(y, map, name, allowed);
	return st ? st : read_fields(y, map, name, c);
}

static fs_status sub_section(const yctx *y, struct fy_node *parent,
			     const char *key, const char *path, fs_config *c)
{
	struct fy_node *n = fy_node_mapping_lookup_by_string(parent, key, FY_NT);
	if (!n)
		return FS_OK;
	fs_status st = need_map(y, n, key_node(parent, key), path);
	return st ? st : section(y, n, path, NULL, c);
}

/* ------------------------------------------------------------ the model */

static fs_status num_key(const yctx *y, struct fy_node *map, const char *key,
			 const char *path, field_type t, double *out, bool need)
{
	struct fy_node *v = fy_node_mapping_lookup_by_string(map, key, FY_NT);
	if (!v) {
		if (need)
			return yerr(y, map, "%s: missing field '%s'", path, key);
		return FS_OK;
	}
	fs_status st;
	const char *text = scalar(y, v, map, path, &st);
	if (st)
		return st;
	field f = {path, t, 0, NULL, ""};
	origin o;
	yorigin(y, v, &o);
	ymark(y, path, v);
	return set_number(&f, out, text, &o, y->err);
}

static fs_status read_mass(const yctx *y, struct fy_node *item, int i,
			   fs_model *m)
{
	static const char *const keys[] = {"name", "m", "weight", NULL};
	char path[64];
	snprintf(path, sizeof path, "vehicle.masses[%d]", i);
	ymark(y, path, item);
	fs_status st = need_map(y, item, item, path);
	if (st || (st = check_keys(y, item, path, keys)))
		return st;
	struct fy_node *nn = fy_node_mapping_lookup_by_string(item, "name", FY_NT);
	if (!nn)
		return yerr(y, item, "%s: missing field 'name'", path);
	const char *name = scalar(y, nn, item, path, &st);
	if (st)
		return st;
	if (!*name || strlen(name) >= FS_NAME_MAX || strcmp(name, "ground") == 0 ||
	    fs_model_find_mass(m, name) >= 0)
		return yerr(y, nn, "%s.name: '%s' must be a new, non-empty name "
			    "other than 'ground' (at most %d characters)", path,
			    name, FS_NAME_MAX - 1);
	snprintf(m->masses[i].name, FS_NAME_MAX, "%s", name);
	bool has_m = fy_node_mapping_lookup_by_string(item, "m", FY_NT);
	bool has_w = fy_node_mapping_lookup_by_string(item, "weight", FY_NT);
	if (has_m == has_w)
		return yerr(y, item, "%s: give exactly one of 'm' (mass) and "
			    "'weight' (force; m = weight / units.g)", path);
	double v = 0;
	snprintf(path + strlen(path), sizeof path - strlen(path), ".%s",
		 has_m ? "m" : "weight");
	st = num_key(y, item, has_m ? "m" : "weight", path, F_POS, &v, true);
	m->masses[i].m = has_m ? v : v / m->g;
	return st;
}

static fs_status mass_ref(const yctx *y, struct fy_node *item, const char *key,
			  const char *path, const fs_model *m, bool ground_ok,
			  int *out)
{
	struct fy_node *v = fy_node_mapping_lookup_by_string(item, key, FY_NT);
	if (!v)
		return yerr(y, item, "%s: missing field '%s'", path, key);
	fs_status st;
	const char *name = scalar(y, v, item, path, &st);
	if (st)
		return st;
	if (ground_ok && strcmp(name, "ground") == 0) {
		*out = FS_GROUND;
		return FS_OK;
	}
	*out = fs_model_find_mass(m, name);
	if (*out >= 0)
		return FS_OK;
	char list[1024];
	list_masses(m, list, sizeof list);
	return yerr(y, v, "%s.%s: unknown mass '%s' (expected one of %s%s)", path,
		    key, name, list, ground_ok ? ", ground" : "");
}

static fs_status read_link(const yctx *y, struct fy_node *item, int i,
			   fs_model *m)
{
	static const char *const keys[] = {"a", "b", "k", "c", NULL};
	char path[64], sub[80];
	snprintf(path, sizeof path, "vehicle.links[%d]", i);
	ymark(y, path, item);
	fs_link *l = &m->links[i];
	fs_status st = need_map(y, item, item, path);
	if (st || (st = check_keys(y, item, path, keys)) ||
	    (st = mass_ref(y, item, "a", path, m, false, &l->a)) ||
	    (st = mass_ref(y, item, "b", path, m, true, &l->b)))
		return st;
	if (l->a == l->b)
		return yerr(y, item, "%s: a link must join two different masses", path);
	snprintf(sub, sizeof sub, "%s.k", path);
	if ((st = num_key(y, item, "k", sub, F_POS, &l->k, true)))
		return st;
	snprintf(sub, sizeof sub, "%s.c", path);
	l->c = 0;
	return num_key(y, item, "c", sub, F_NONNEG, &l->c, false);
}

typedef fs_status (*item_fn)(const yctx *, struct fy_node *, int, fs_model *);

static fs_status read_list(const yctx *y, struct fy_node *map, const char *key,
			   int max, int *count, item_fn fn, fs_model *m)
{
	struct fy_node *seq = fy_node_mapping_lookup_by_string(map, key, FY_NT);
	if (!seq)
		return yerr(y, map, "vehicle: missing field '%s'", key);
	if (fy_node_get_type(seq) != FYNT_SEQUENCE)
		return yerr(y, seq, "vehicle.%s: wrong type: expected a list, got %s",
			    key, type_name(seq));
	int n = fy_node_sequence_item_count(seq);
	if (n > max)
		return yerr(y, seq, "vehicle.%s: %d items, at most %d allowed", key, n, max);
	*count = 0;
	void *it = NULL;
	struct fy_node *item;
	while ((item = fy_node_sequence_iterate(seq, &it))) {
		fs_status st = fn(y, item, *count, m);
		if (st)
			return st;
		(*count)++;
	}
	return FS_OK;
}

static fs_status read_vehicle(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const keys[] = {"masses", "links", "attach", NULL};
	struct fy_node *v = fy_node_mapping_lookup_by_string(root, "vehicle", FY_NT);
	fs_status st = need_map(y, v, root, "vehicle");
	if (!st) {
		ymark(y, "vehicle", v);
		ymark(y, "vehicle.masses", fy_node_mapping_lookup_by_string(v, "masses", FY_NT));
		ymark(y, "vehicle.links", fy_node_mapping_lookup_by_string(v, "links", FY_NT));
	}
	if (st || (st = check_keys(y, v, "vehicle", keys)))
		return st;
	fs_model *m = &c->model;
	if ((st = read_list(y, v, "masses", FS_MAX_MASSES, &m->n_masses, read_mass, m)) ||
	    (st = read_list(y, v, "links", FS_MAX_LINKS, &m->n_links, read_link, m)))
		return st;
	if (m->n_masses < 1)
		return yerr(y, v, "vehicle.masses: need at least one mass");
	if (!fy_node_mapping_lookup_by_string(v, "attach", FY_NT))
		return yerr(y, v, "vehicle: missing field 'attach' (the mass that "
			    "carries the motor)");
	return read_fields(y, v, "vehicle", c);
}

static fs_status read_units(const yctx *y, struct fy_node *root, fs_config *c)
{
	struct fy_node *u = fy_node_mapping_lookup_by_string(root, "units", FY_NT);
	if (!u)
		return FS_OK;
	fs_status st = need_map(y, u, key_node(root, "units"), "units");
	return st ? st : section(y, u, "units", NULL, c);
}

static fs_status read_motor(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const extra[] = {"link", "weight", NULL};
	struct fy_node *mo = fy_node_mapping_lookup_by_string(root, "motor", FY_NT);
	fs_status st = need_map(y, mo, root, "motor");
	if (!st)
		ymark(y, "motor", mo);
	if (st || (st = section(y, mo, "motor", extra, c)) ||
	    (st = sub_section(y, mo, "link", "motor.link", c)))
		return st;
	fs_deplete *d = &c->model.motor;
	double w = 0;
	if ((st = num_key(y, mo, "weight", "motor.weight", F_POS, &w, false)))
		return st;
	if (w > 0 && d->m0 > 0)
		return yerr(y, mo, "motor: give one of 'mass' and 'weight', not both");
	if (w > 0)
		d->m0 = w / c->model.g;
	if (!(d->m0 > 0))
		return yerr(y, mo, "motor: missing field 'mass' (or 'weight')");
	int kinds = (d->isp_s > 0) + (d->burn_rate > 0) + (d->m_prop > 0);
	if (kinds > 1)
		return yerr(y, mo, "motor: give at most one of isp, burn_rate and "
			    "propellant_mass");
	return FS_OK;
}

static fs_status read_strut(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const extra[] = {"analog_link", NULL};
	struct fy_node *s = fy_node_mapping_lookup_by_string(root, "strut", FY_NT);
	fs_status st = need_map(y, s, root, "strut");
	if (st || (st = section(y, s, "strut", extra, c)) ||
	    (st = sub_section(y, s, "analog_link", "strut.analog_link", c)))
		return st;
	const fs_model *m = &c->model;
	if (!(m->strut_k > 0) && !(m->transducer_k > 0 && m->actuator_k > 0))
		return yerr(y, s, "strut: missing field: give transducer_k and "
			    "actuator_k, or k");
	if (!(m->motor_link_k > 0) && !(m->analog_k > 0))
		return yerr(y, s, "strut: give motor.link.k (the flight link) or "
			    "strut.analog_link.k");
	return FS_OK;
}

static fs_status read_model_map(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const keys[] = {"name", "description", "units",
					   "vehicle", "motor", "strut", NULL};
	fs_status st = check_keys(y, root, "", keys);
	if (st || (st = read_units(y, root, c)) || (st = read_vehicle(y, root, c)) ||
	    (st = read_motor(y, root, c)) || (st = read_strut(y, root, c)))
		return st;
	return FS_OK;
}

/* ------------------------------------------------------------ documents */

typedef struct {
	struct fy_document *doc;
	struct fy_diag *diag;
} ydoc;

static void ydoc_clear(ydoc *d)
{
	fy_document_destroy(d->doc);
	fy_diag_destroy(d->diag);
	d->doc = NULL;
	d->diag = NULL;
}

/* Parses a YAML file; syntax errors become one-line fs_errors. */
static fs_status ydoc_load(const char *path, ydoc *d, fs_error *err)
{
	/* every byte checked (and the size capped) before libfyaml sees it */
	char *text;
	size_t len;
	fs_status ts = fs_text_load(path, FS_PRESET_FILE_MAX, &text, &len, err);
	if (ts)
		return ts;
	struct fy_diag_cfg dc;
	fy_diag_cfg_default(&dc);
	dc.fp = NULL;
	dc.colorize = false;
	d->diag = fy_diag_create(&dc);
	if (d->diag)
		fy_diag_set_collect_errors(d->diag, true);
	struct fy_parse_cfg pc = {.flags = FYPCF_QUIET, .diag = d->diag};
	/* libfyaml owns text from here on, freed with the document or on
	 * failure with its parser */
	d->doc = fy_document_build_from_malloc_string(&pc, text, len);
	if (d->doc && fy_document_root(d->doc))
		return FS_OK;
	void *it = NULL;
	struct fy_diag_error *e = d->diag ? fy_diag_errors_iterate(d->diag, &it) : NULL;
	fs_status st = e ? fs_error_set(err, FS_ERR_INPUT,
					"%s:%d:%d: YAML syntax error: %s", path,
					e->line, e->column, e->msg)
			 : fs_error_set(err, FS_ERR_INPUT,
					"%s: empty or unreadable YAML document", path);
	ydoc_clear(d);
	return st;
}

static void dir_of(const char *path, char *dir, size_t n)
{
	snprintf(dir, n, "%s", path);
	char *slash = strrchr(dir, '/');
	if (slash)
		*slash = '\0';
	else
		snprintf(dir, n, ".");
}

static fs_status load_model_file(const yctx *y, struct fy_node *v, fs_config *c)
{
	fs_status st;
	const char *rel = scalar(y, v, v, "model", &st);
	if (st)
		return st;
	int len = rel[0] == '/' || !y->dir
		  ? snprintf(c->model_path, sizeof c->model_path, "%s", rel)
		  : snprintf(c->model_path, sizeof c->model_path, "%s/%s", y->dir, rel);
	if (len < 0 || (size_t)len >= sizeof c->model_path)
		return yerr(y, v, "model: path longer than %d characters", FS_PATH_MAX - 1);
	FILE *fp = fopen(c->model_path, "r");
	if (!fp)
		return yerr(y, v, "model: cannot open model file '%s': %s",
			    c->model_path, strerror(errno));
	fclose(fp);
	ydoc d;
	if ((st = ydoc_load(c->model_path, &d, y->err)))
		return st;
	char dir[FS_PATH_MAX];
	dir_of(c->model_path, dir, sizeof dir);
	yctx my = {c->model_path, dir, y->err, c, 1};
	struct fy_node *root = fy_document_root(d.doc);
	st = need_map(&my, root, root, "model file");
	if (!st)
		st = read_model_map(&my, root, c);
	ydoc_clear(&d);
	return st;
}

static fs_status read_model(const yctx *y, struct fy_node *root, fs_config *c)
{
	struct fy_node *v = fy_node_mapping_lookup_by_string(root, "model", FY_NT);
	if (!v)
		return yerr(y, root, "missing field 'model' (a model file path "
			    "relative to the preset, or an inline model)");
	ymark(y, "model", v);
	if (fy_node_get_type(v) == FYNT_MAPPING)
		return read_model_map(y, v, c);
	return load_model_file(y, v, c);
}

static fs_status read_check(const yctx *y, struct fy_node *item, int i,
			    fs_config *c)
{
	static const char *const keys[] = {"metric", "min", "max", "note", NULL};
	char path[64];
	snprintf(path, sizeof path, "checks[%d]", i);
	fs_check *k = &c->checks[i];
	fs_status st = need_map(y, item, item, path);
	if (st || (st = check_keys(y, item, path, keys)))
		return st;
	struct fy_node *mn = fy_node_mapping_lookup_by_string(item, "metric", FY_NT);
	if (!mn)
		return yerr(y, item, "%s: missing field 'metric'", path);
	const char *name = scalar(y, mn, item, path, &st);
	if (st)
		return st;
	const fs_metric_info *mi = fs_metric_find(name);
	if (!mi || !mi->from_summary)
		return yerr(y, mn, "%s.metric: unknown metric '%s' (expected one of %s)",
			    path, name, fs_summary_metric_names());
	snprintf(k->metric, sizeof k->metric, "%s", name);
	struct fy_node *nt = fy_node_mapping_lookup_by_string(item, "note", FY_NT);
	char sub[80];
	snprintf(sub, sizeof sub, "%s.note", path);
	const char *note = nt ? scalar(y, nt, item, sub, &st) : "";
	if (st)
		return st;
	if (strlen(note) >= sizeof k->note)
		return yerr(y, nt, "%s: too long (%zu characters; at most %zu)", sub,
			    strlen(note), sizeof k->note - 1);
	snprintf(k->note, sizeof k->note, "%s", note);
	int line, col;
	node_pos(mn, &line, &col);
	k->line = line;
	k->has_min = fy_node_mapping_lookup_by_string(item, "min", FY_NT) != NULL;
	k->has_max = fy_node_mapping_lookup_by_string(item, "max", FY_NT) != NULL;
	if (!k->has_min && !k->has_max)
		return yerr(y, item, "%s: give min, max or both", path);
	snprintf(sub, sizeof sub, "%s.min", path);
	if ((st = num_key(y, item, "min", sub, F_NUM, &k->min, false)))
		return st;
	snprintf(sub, sizeof sub, "%s.max", path);
	return num_key(y, item, "max", sub, F_NUM, &k->max, false);
}

static fs_status read_checks(const yctx *y, struct fy_node *root, fs_config *c)
{
	struct fy_node *seq = fy_node_mapping_lookup_by_string(root, "checks", FY_NT);
	if (!seq)
		return FS_OK;
	if (fy_node_get_type(seq) != FYNT_SEQUENCE)
		return yerr(y, seq, "checks: wrong type: expected a list, got %s",
			    type_name(seq));
	if (fy_node_sequence_item_count(seq) > FS_MAX_CHECKS)
		return yerr(y, seq, "checks: at most %d checks", FS_MAX_CHECKS);
	void *it = NULL;
	struct fy_node *item;
	c->n_checks = 0;
	while ((item = fy_node_sequence_iterate(seq, &it))) {
		fs_status st = read_check(y, item, c->n_checks, c);
		if (st)
			return st;
		c->n_checks++;
	}
	return FS_OK;
}

/* A list of strings under map[key] into dst rows of width w. */
static fs_status string_list(const yctx *y, struct fy_node *map, const char *key,
			     const char *path, int max, size_t w, char *dst,
			     int *count)
{
	struct fy_node *seq = fy_node_mapping_lookup_by_string(map, key, FY_NT);
	*count = 0;
	if (!seq)
		return FS_OK;
	if (fy_node_get_type(seq) != FYNT_SEQUENCE)
		return yerr(y, seq, "%s: wrong type: expected a list, got %s", path,
			    type_name(seq));
	void *it = NULL;
	struct fy_node *item;
	while ((item = fy_node_sequence_iterate(seq, &it))) {
		fs_status st;
		const char *v = scalar(y, item, seq, path, &st);
		if (st)
			return st;
		if (*count >= max || strlen(v) >= w)
			return yerr(y, item, "%s: at most %d entries of %zu characters",
				    path, max, w - 1);
		snprintf(dst + (size_t)*count * w, w, "%s", v);
		(*count)++;
	}
	return FS_OK;
}

static fs_status read_sweep(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const keys[] = {"params", "metrics", NULL};
	struct fy_node *sw = fy_node_mapping_lookup_by_string(root, "sweep", FY_NT);
	if (!sw)
		return FS_OK;
	fs_status st = need_map(y, sw, key_node(root, "sweep"), "sweep");
	if (st || (st = check_keys(y, sw, "sweep", keys)) ||
	    (st = string_list(y, sw, "params", "sweep.params", FS_MAX_SWEEP_AXES,
			      sizeof c->sweep.params[0], c->sweep.params[0],
			      &c->sweep.n_params)))
		return st;
	st = string_list(y, sw, "metrics", "sweep.metrics", FS_MAX_SWEEP_METRICS,
			 sizeof c->sweep.metrics[0], c->sweep.metrics[0],
			 &c->sweep.n_metrics);
	for (int i = 0; !st && i < c->sweep.n_metrics; i++) {
		if (!fs_metric_find(c->sweep.metrics[i]))
			st = yerr(y, sw, "sweep.metrics: unknown metric '%s' (expected "
				  "one of %s)", c->sweep.metrics[i], fs_metric_names());
	}
	return st;
}

/* ------------------------------------------------ uncertainty section */

static const char *section_paths(const char *path);

static const char *const dist_names[] = {"normal", "uniform", "lognormal",
					 "truncnormal", NULL};
static const char *const scheme_names[] = {"random", "lhs", "sobol", NULL};

/* An optional number under key into *v (type t), setting *has. */
static fs_status opt_num(const yctx *y, struct fy_node *item, const char *key,
			 const char *path, field_type t, double *v, bool *has)
{
	char sub[96];
	snprintf(sub, sizeof sub, "%s.%s", path, key);
	*has = fy_node_mapping_lookup_by_string(item, key, FY_NT) != NULL;
	return num_key(y, item, key, sub, t, v, false);
}

/* What each distribution needs, checked once all keys are read. */
static fs_status unc_param_check(const yctx *y, struct fy_node *item,
				 const char *path, const fs_unc_param *u)
{
	bool spread = u->has_sigma || u->has_tol;
	if (u->has_sigma && u->has_tol)
		return yerr(y, item, "%s: give sigma or tol, not both", path);
	if (u->has_min && u->has_max && !(u->min < u->max))
		return yerr(y, item, "%s: min must be below max", path);
	switch (u->dist) {
	case FS_DIST_NORMAL:
	case FS_DIST_LOGNORMAL:
		if (!spread)
			return yerr(y, item, "%s: %s needs sigma or tol (with k, "
				    "default 3)", path, dist_names[u->dist]);
		if (u->has_min || u->has_max)
			return yerr(y, item, "%s: min/max belong to uniform or "
				    "truncnormal, not %s", path, dist_names[u->dist]);
		return FS_OK;
	case FS_DIST_TRUNCNORMAL:
		if (!spread || !(u->has_min || u->has_max))
			return yerr(y, item, "%s: truncnormal needs sigma or tol and "
				    "min, max or both", path);
		return FS_OK;
	case FS_DIST_UNIFORM:
		if (u->has_sigma || (u->has_tol == (u->has_min && u->has_max)) ||
		    (u->has_min != u->has_max))
			return yerr(y, item, "%s: uniform needs min and max, or tol "
				    "(centre +- tol)", path);
		return FS_OK;
	}
	return FS_OK;
}

static fs_status read_unc_param(const yctx *y, struct fy_node *item, int i,
				fs_config *c)
{
	static const char *const keys[] = {"path", "dist", "mean", "sigma", "tol",
					   "k", "min", "max", "relative", NULL};
	char path[64];
	snprintf(path, sizeof path, "uncertainty.params[%d]", i);
	fs_unc_param *u = &c->uncertainty.params[i];
	memset(u, 0, sizeof *u);
	u->k = 3;
	fs_status st = need_map(y, item, item, path);
	if (st || (st = check_keys(y, item, path, keys)))
		return st;
	struct fy_node *pn = fy_node_mapping_lookup_by_string(item, "path", FY_NT);
	struct fy_node *dn = fy_node_mapping_lookup_by_string(item, "dist", FY_NT);
	if (!pn || !dn)
		return yerr(y, item, "%s: missing field '%s'", path, pn ? "dist" : "path");
	const char *text = scalar(y, pn, item, path, &st);
	double nominal;
	fs_error e2;
	if (st)
		return st;
	if (strlen(text) >= sizeof u->path || fs_preset_get(c, text, &nominal, &e2))
		return yerr(y, pn, "%s.path: '%s' is not a numeric preset field (%s)",
			    path, text, section_paths(text));
	for (int j = 0; j < i; j++)
		if (!strcmp(c->uncertainty.params[j].path, text))
			return yerr(y, pn, "%s.path: %s has a distribution already",
				    path, text);
	snprintf(u->path, sizeof u->path, "%s", text);
	node_pos(pn, &u->line, &u->col);
	if ((text = scalar(y, dn, item, path, &st)) == NULL)
		return st;
	int d = -1;
	for (int j = 0; dist_names[j]; j++)
		if (!strcmp(text, dist_names[j]))
			d = j;
	if (d < 0)
		return yerr(y, dn, "%s.dist: unknown distribution '%s' (expected one "
			    "of normal, uniform, lognormal, truncnormal)", path, text);
	u->dist = (fs_dist_kind)d;
	bool has_k;
	if ((st = opt_num(y, item, "mean", path, F_NUM, &u->mean, &u->has_mean)) ||
	    (st = opt_num(y, item, "sigma", path, F_POS, &u->sigma, &u->has_sigma)) ||
	    (st = opt_num(y, item, "tol", path, F_POS, &u->tol, &u->has_tol)) ||
	    (st = opt_num(y, item, "k", path, F_POS, &u->k, &has_k)) ||
	    (st = opt_num(y, item, "min", path, F_NUM, &u->min, &u->has_min)) ||
	    (st = opt_num(y, item, "max", path, F_NUM, &u->max, &u->has_max)))
		return st;
	struct fy_node *rn = fy_node_mapping_lookup_by_string(item, "relative", FY_NT);
	if (rn && ((text = scalar(y, rn, item, path, &st)) == NULL ||
		   !parse_bool(text, &u->relative)))
		return st ? st : yerr(y, rn, "%s.relative: expected true or false "
				      "(got '%s')", path, text);
	return unc_param_check(y, item, path, u);
}

static int unc_index(const fs_unc_spec *u, const char *path)
{
	for (int i = 0; i < u->n_params; i++)
		if (!strcmp(u->params[i].path, path))
			return i;
	return -1;
}

static fs_status read_unc_corr(const yctx *y, struct fy_node *item, int i,
			       fs_config *c)
{
	static const char *const keys[] = {"a", "b", "rho", NULL};
	char path[64];
	snprintf(path, sizeof path, "uncertainty.correlations[%d]", i);
	fs_unc_corr *k = &c->uncertainty.corr[i];
	fs_status st = need_map(y, item, item, path);
	if (st || (st = check_keys(y, item, path, keys)))
		return st;
	int ab[2];
	for (int j = 0; j < 2; j++) {
		const char *key = j ? "b" : "a";
		struct fy_node *v = fy_node_mapping_lookup_by_string(item, key, FY_NT);
		if (!v)
			return yerr(y, item, "%s: missing field '%s'", path, key);
		const char *text = scalar(y, v, item, path, &st);
		if (st)
			return st;
		if ((ab[j] = unc_index(&c->uncertainty, text)) < 0)
			return yerr(y, v, "%s.%s: '%s' has no distribution in "
				    "uncertainty.params", path, key, text);
	}
	if (ab[0] == ab[1])
		return yerr(y, item, "%s: a and b must differ", path);
	k->a = ab[0];
	k->b = ab[1];
	char sub[96];
	snprintf(sub, sizeof sub, "%s.rho", path);
	if ((st = num_key(y, item, "rho", sub, F_NUM, &k->rho, true)))
		return st;
	if (!(k->rho > -1 && k->rho < 1))
		return yerr(y, fy_node_mapping_lookup_by_string(item, "rho", FY_NT),
			    "%s: expected a correlation strictly between -1 and 1 "
			    "(got %g)", sub, k->rho);
	return FS_OK;
}

/* A list under map[key], each item read by fn into slot i (at most max). */
static fs_status read_items(const yctx *y, struct fy_node *map, const char *key,
			    const char *path, int max, int *count, fs_config *c,
			    fs_status (*fn)(const yctx *, struct fy_node *, int,
					    fs_config *))
{
	struct fy_node *seq = fy_node_mapping_lookup_by_string(map, key, FY_NT);
	*count = 0;
	if (!seq)
		return FS_OK;
	if (fy_node_get_type(seq) != FYNT_SEQUENCE)
		return yerr(y, seq, "%s: wrong type: expected a list, got %s", path,
			    type_name(seq));
	if (fy_node_sequence_item_count(seq) > max)
		return yerr(y, seq, "%s: at most %d entries", path, max);
	void *it = NULL;
	struct fy_node *item;
	while ((item = fy_node_sequence_iterate(seq, &it))) {
		fs_status st = fn(y, item, *count, c);
		if (st)
			return st;
		(*count)++;
	}
	return FS_OK;
}

static fs_status read_unc_settings(const yctx *y, struct fy_node *u, fs_config *c)
{
	fs_unc_spec *s = &c->uncertainty;
	double v;
	bool has;
	fs_status st = opt_num(y, u, "samples", "uncertainty", F_POS, &v, &has);
	if (!st && has && (v != floor(v) || v > FS_UNC_MAX_SAMPLES))
		st = yerr(y, fy_node_mapping_lookup_by_string(u, "samples", FY_NT),
			  "uncertainty.samples: expected a whole number 1 to %d "
			  "(got %g)", FS_UNC_MAX_SAMPLES, v);
	if (!st && has)
		s->samples = (long)v;
	if (!st && (st = opt_num(y, u, "seed", "uncertainty", F_NONNEG, &v, &has)) == 0 &&
	    has && (v != floor(v) || v > 4294967295.0))
		st = yerr(y, fy_node_mapping_lookup_by_string(u, "seed", FY_NT),
			  "uncertainty.seed: expected a whole number 0 to 4294967295 "
			  "(got %g)", v);
	if (!st && has)
		s->seed = (unsigned long)v;
	struct fy_node *sn = fy_node_mapping_lookup_by_string(u, "scheme", FY_NT);
	if (st || !sn)
		return st;
	field f = {"uncertainty.scheme", F_ENUM, 0, scheme_names, ""};
	const char *text = scalar(y, sn, u, f.path, &st);
	if (st)
		return st;
	for (int i = 0; scheme_names[i]; i++)
		if (!strcmp(text, scheme_names[i])) {
			s->scheme = (fs_unc_scheme)i;
			return FS_OK;
		}
	origin o;
	yorigin(y, sn, &o);
	return bad(&o, &f, y->err, "expected one of random, lhs, sobol", text);
}

static fs_status read_uncertainty(const yctx *y, struct fy_node *root,
				  fs_config *c)
{
	static const char *const keys[] = {"params", "correlations", "samples",
					   "seed", "scheme", "metrics", NULL};
	struct fy_node *u = fy_node_mapping_lookup_by_string(root, "uncertainty", FY_NT);
	if (!u)
		return FS_OK;
	fs_unc_spec *s = &c->uncertainty;
	fs_status st = need_map(y, u, key_node(root, "uncertainty"), "uncertainty");
	if (st || (st = check_keys(y, u, "uncertainty", keys)) ||
	    (st = read_items(y, u, "params", "uncertainty.params", FS_UNC_MAX_PARAMS,
			     &s->n_params, c, read_unc_param)) ||
	    (st = read_items(y, u, "correlations", "uncertainty.correlations",
			     FS_UNC_MAX_CORR, &s->n_corr, c, read_unc_corr)) ||
	    (st = read_unc_settings(y, u, c)) ||
	    (st = string_list(y, u, "metrics", "uncertainty.metrics",
			      FS_UNC_MAX_METRICS, sizeof s->metrics[0], s->metrics[0],
			      &s->n_metrics)))
		return st;
	if (!s->n_params)
		return yerr(y, u, "uncertainty: give params, a list of {path, dist, ...}");
	for (int i = 0; i < s->n_metrics; i++) {
		fs_summary dummy = {0};
		double v;
		if (!fs_summary_metric(&dummy, s->metrics[i], &v))
			return yerr(y, u, "uncertainty.metrics: unknown metric '%s' "
				    "(expected one of %s)", s->metrics[i],
				    fs_summary_metric_names());
	}
	return FS_OK;
}

static fs_status read_preset(const yctx *y, struct fy_node *root, fs_config *c)
{
	static const char *const keys[] = {"name", "description", "model", "thrust",
					   "stabilizer", "reference", "actuator",
					   "sensors", "run", "checks", "sweep", "live",
					   "uncertainty", "stability", "intended", NULL};
	static const char *const sections[] = {"thrust", "stabilizer", "reference",
					       "actuator", "sensors", "run", "live",
					       "stability", "intended"};
	fs_status st = need_map(y, root, root, "preset");
	if (st || (st = check_keys(y, root, "", keys)) || (st = read_model(y, root, c)))
		return st;
	struct fy_node *nm = fy_node_mapping_lookup_by_string(root, "name", FY_NT);
	if (nm && fy_node_get_type(nm) == FYNT_SCALAR)
		snprintf(c->name, sizeof c->name, "%s", fy_node_get_scalar0(nm));
	for (int i = 0; i < (int)(sizeof sections / sizeof sections[0]); i++) {
		struct fy_node *s = fy_node_mapping_lookup_by_string(root, sections[i], FY_NT);
		if (!s) {
			if (i == 0)
				return yerr(y, root, "missing field 'thrust'");
			continue;
		}
		if ((st = need_map(y, s, key_node(root, sections[i]), sections[i])) ||
		    (st = section(y, s, sections[i], NULL, c)))
			return st;
	}
	fs_status st2 = read_checks(y, root, c);
	if (!st2)
		st2 = read_sweep(y, root, c);
	return st2 ? st2 : read_uncertainty(y, root, c);
}

fs_status fs_preset_parse(const char *path, fs_config *cfg, fs_error *err)
{
	fs_config_init(cfg);
	snprintf(cfg->path, sizeof cfg->path, "%s", path);
	ydoc d;
	fs_status st = ydoc_load(path, &d, err);
	if (st)
		return st;
	char dir[FS_PATH_MAX];
	dir_of(path, dir, sizeof dir);
	yctx y = {path, dir, err, cfg, 0};
	ymark(&y, "", fy_document_root(d.doc));
	st = read_preset(&y, fy_document_root(d.doc), cfg);
	ydoc_clear(&d);
	/* a table file is read here, once: runs and sweep points share it */
	if (!st)
		st = fs_thrust_spec_load(&cfg->thrust, err);
	return st;
}

fs_status fs_preset_load(const char *path, fs_config *cfg, fs_error *err)
{
	fs_status st = fs_preset_parse(path, cfg, err);
	return st ? st : fs_preset_finish(cfg, err);
}

/* ------------------------------------------------------------ overrides */

/* vehicle.masses.NAME.m, vehicle.links.A-B.k|c */
static fs_status set_vehicle(fs_config *c, const char *path, const char *val,
			     const origin *o, fs_error *err)
{
	char name[2 * FS_NAME_MAX + 2], key[8];
	field f = {path, F_POS, 0, NULL, ""};
	if (sscanf(path, "vehicle.masses.%129[^.].%7s", name, key) == 2 &&
	    strcmp(key, "m") == 0) {
		int i = fs_model_find_mass(&c->model, name);
		if (i < 0)
			return fs_error_set(err, FS_ERR_INPUT, "%s%s: unknown mass '%s'",
					    o->where, path, name);
		return set_number(&f, &c->model.masses[i].m, val, o, err);
	}
	if (sscanf(path, "vehicle.links.%129[^.].%7s", name, key) == 2 &&
	    (!strcmp(key, "k") || !strcmp(key, "c"))) {
		char *dash = strchr(name, '-');
		if (dash)
			*dash++ = '\0';
		int a = fs_model_find_mass(&c->model, name);
		int b = dash && strcmp(dash, "ground") == 0 ? FS_GROUND
			: dash ? fs_model_find_mass(&c->model, dash) : -2;
		for (int i = 0; a >= 0 && b >= -1 && i < c->model.n_links; i++) {
			fs_link *l = &c->model.links[i];
			if ((l->a == a && l->b == b) || (l->a == b && l->b == a)) {
				f.type = key[0] == 'k' ? F_POS : F_NONNEG;
				return set_number(&f, key[0] == 'k' ? &l->k : &l->c,
						  val, o, err);
			}
		}
		return fs_error_set(err, FS_ERR_INPUT, "%s%s: no link between the "
				    "named masses (write vehicle.links.A-B.k)",
				    o->where, path);
	}
	return FS_ERR_RANGE; /* not a vehicle path */
}

/* The known paths of path's section ("reference.e reference.f"), or of all
 * sections when the section is unknown. */
static const char *section_paths(const char *path)
{
	static char buf[1024];
	size_t sl = strcspn(path, ".");
	buf[0] = '\0';
	for (size_t i = 0; i < N_FIELDS; i++) {
		if (strncmp(fields[i].path, path, sl) || fields[i].path[sl] != '.')
			continue;
		size_t l = strlen(buf);
		snprintf(buf + l, sizeof buf - l, "%s%s", l ? " " : "known: ", fields[i].path);
	}
	if (!buf[0])
		snprintf(buf, sizeof buf, "sections: units vehicle motor strut thrust "
			 "stabilizer reference actuator sensors run live");
	return buf;
}

/* One "PATH=VALUE" (the first '=' ends the path); messages name option. */
static fs_status set_one(fs_config *cfg, const char *assignment,
			 const char *option, fs_error *err)
{
	const char *eq = strchr(assignment, '=');
	char path[128];
	if (!eq || eq == assignment || (size_t)(eq - assignment) >= sizeof path)
		return fs_error_set(err, FS_ERR_INPUT,
			"%s '%s': expected PATH=VALUE, e.g. reference.e=0.998",
			option, assignment);
	memcpy(path, assignment, (size_t)(eq - assignment));
	path[eq - assignment] = '\0';
	origin o = {"", NULL};
	snprintf(o.where, sizeof o.where, "%s ", option);
	const field *f = find_field(path);
	if (f) {
		/* a newly given depletion parameter replaces the other ones */
		fs_deplete *d = &cfg->model.motor, keep = *d;
		if (!strcmp(path, "motor.isp") || !strcmp(path, "motor.burn_rate") ||
		    !strcmp(path, "motor.propellant_mass"))
			d->isp_s = d->burn_rate = d->m_prop = 0;
		fs_status st = set_field(f, cfg, eq + 1, &o, err);
		if (st)
			*d = keep; /* a refused value changes nothing */
		else
			mark_set(cfg, path, -1, 0, 0);
		return st;
	}
	fs_status st = set_vehicle(cfg, path, eq + 1, &o, err);
	if (st != FS_ERR_RANGE)
		return st;
	return fs_error_set(err, FS_ERR_INPUT, "%s %s: unknown field (%s)", option,
			    path, section_paths(path));
}

/* "PATH=PATH2=...=VALUE": every path to the one value (a sweep axis that
 * moves two fields together, e.g. thrust.rise=thrust.fall), all or none. */
static fs_status set_chained(fs_config *cfg, const char *assignment,
			     const char *value, const char *option, fs_error *err)
{
	fs_config *tmp = malloc(sizeof *tmp);
	if (!tmp)
		return fs_error_set(err, FS_ERR_NOMEM, "out of memory");
	*tmp = *cfg;
	fs_status st = FS_OK;
	for (const char *p = assignment; !st && p < value;) {
		size_t n = strcspn(p, "=");
		char one[192];
		if (n == 0 || n + strlen(value) + 2 > sizeof one)
			st = fs_error_set(err, FS_ERR_INPUT,
				"%s '%s': expected PATH[=PATH...]=VALUE", option,
				assignment);
		else {
			snprintf(one, sizeof one, "%.*s=%s", (int)n, p, value);
			st = set_one(tmp, one, option, err);
		}
		p += n + 1;
	}
	if (!st)
		*cfg = *tmp;
	free(tmp);
	return st;
}

fs_status fs_preset_set_opt(fs_config *cfg, const char *assignment,
			    const char *option, fs_error *err)
{
	const char *first = strchr(assignment, '='), *last = strrchr(assignment, '=');
	if (first && first != last)
		return set_chained(cfg, assignment, last + 1, option, err);
	return set_one(cfg, assignment, option, err);
}

fs_status fs_preset_set(fs_config *cfg, const char *assignment, fs_error *err)
{
	return fs_preset_set_opt(cfg, assignment, "--set", err);
}

fs_status fs_preset_get(const fs_config *cfg, const char *path, double *value,
			fs_error *err)
{
	const field *f = find_field(path);
	if (f && (f->type == F_NUM || f->type == F_POS || f->type == F_NONNEG)) {
		*value = *(const double *)((const char *)cfg + f->off);
		return FS_OK;
	}
	char name[2 * FS_NAME_MAX + 2], key[8];
	if (sscanf(path, "vehicle.masses.%129[^.].%7s", name, key) == 2 &&
	    !strcmp(key, "m")) {
		int i = fs_model_find_mass(&cfg->model, name);
		if (i >= 0) {
			*value = cfg->model.masses[i].m;
			return FS_OK;
		}
	}
	if (sscanf(path, "vehicle.links.%129[^.].%7s", name, key) == 2 &&
	    (!strcmp(key, "k") || !strcmp(key, "c"))) {
		char *dash = strchr(name, '-');
		if (dash)
			*dash++ = '\0';
		int a = fs_model_find_mass(&cfg->model, name);
		int b = dash && !strcmp(dash, "ground") ? FS_GROUND
			: dash ? fs_model_find_mass(&cfg->model, dash) : -2;
		for (int i = 0; a >= 0 && b >= -1 && i < cfg->model.n_links; i++) {
			const fs_link *l = &cfg->model.links[i];
			if ((l->a == a && l->b == b) || (l->a == b && l->b == a)) {
				*value = key[0] == 'k' ? l->k : l->c;
				return FS_OK;
			}
		}
	}
	return fs_error_set(err, FS_ERR_INPUT, "%s: not a numeric field (%s)", path,
			    section_paths(path));
}

static const char *const bool_names[] = {"true", "false", NULL};

const char *const *fs_preset_choices(const char *path)
{
	const field *f = find_field(path);
	if (f && f->type == F_ENUM)
		return f->names;
	return f && f->type == F_BOOL ? bool_names : NULL;
}

bool fs_preset_text(const fs_config *cfg, const char *path, char *buf,
		    size_t n)
{
	const field *f = find_field(path);
	const char *p = f ? (const char *)cfg + f->off : NULL, *s = NULL;
	int i;
	if (!f)
		return false;
	switch (f->type) {
	case F_ENUM:
		i = *(const int *)p;
		s = i >= 0 ? f->names[i] : "?";
		break;
	case F_BOOL:
		s = *(const bool *)p ? "true" : "false";
		break;
	case F_STR:
	case F_PATH:
		s = p;
		break;
	case F_MASS:
		i = *(const int *)p;
		s = i >= 0 && i < cfg->model.n_masses ? cfg->model.masses[i].name
						       : "(none)";
		break;
	case F_LONG:
		snprintf(buf, n, "%ld", *(const long *)p);
		return true;
	default:
		return false;
	}
	snprintf(buf, n, "%s", s);
	return true;
}

const char *fs_preset_paths(void)
{
	static char buf[2048];
	if (buf[0])
		return buf;
	for (size_t i = 0; i < N_FIELDS; i++) {
		size_t l = strlen(buf);
		snprintf(buf + l, sizeof buf - l, "%s ", fields[i].path);
	}
	size_t l = strlen(buf);
	snprintf(buf + l, sizeof buf - l, "vehicle.masses.NAME.m vehicle.links.A-B.k "
		 "vehicle.links.A-B.c");
	return buf;
}

/* A table a preset names may be any file (/etc/passwd): its bytes are
 * not the preset's, so a message about it keeps the place (file:line:col)
 * and drops every quoted token ('...' -> "the field"), in place. */
static char *unquote(char *msg)
{
	char out[FS_ERROR_MSG_MAX];
	size_t k = 0;
	for (const char *p = msg; *p && k + 10 < sizeof out;) {
		const char *end = *p == '\'' ? strchr(p + 1, '\'') : NULL;
		if (end) {
			k += (size_t)snprintf(out + k, sizeof out - k, "the field");
			p = end + 1;
		} else {
			out[k++] = *p++;
		}
	}
	out[k] = '\0';
	memcpy(msg, out, k + 1);
	return msg;
}

/* Prefixes a check's message "FIELD: ..." with where FIELD came from: its
 * file:line:col, or "--set"; a field without a mark takes the mark of the
 * nearest enclosing one ("vehicle.links[2].k" -> "vehicle.links[2]" ->
 * "vehicle.links" -> "vehicle" -> the document). */
static fs_status at_mark(const fs_config *cfg, fs_status st, fs_error *err)
{
	char msg[FS_ERROR_MSG_MAX], key[64];
	snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
	size_t len = strcspn(msg, ": (");
	snprintf(key, sizeof key, "%.*s", (int)(len < sizeof key ? len : 0), msg);
	int i;
	while ((i = find_mark(cfg, key)) < 0 && key[0]) {
		char *cut = strrchr(key, '.'), *br = strrchr(key, '[');
		if (br && (!cut || br > cut))
			cut = br;
		if (cut)
			*cut = '\0';
		else
			key[0] = '\0';
	}
	if (i < 0)
		i = find_mark(cfg, "");
	const fs_mark *m = i >= 0 ? &cfg->marks[i] : NULL;
	if (m && m->file < 0) {
		size_t pl = strlen(m->path);
		bool same = !strncmp(msg, m->path, pl) && msg[pl] == ':';
		return fs_error_set(err, st, "--set %s=...: %s", m->path,
				    same ? msg + pl + 1 + (msg[pl + 1] == ' ') : msg);
	}
	const char *file = m && m->file == 1 ? cfg->model_path : cfg->path;
	if (m)
		return fs_error_set(err, st, "%s:%d:%d: %s", file, m->line, m->col, msg);
	return fs_error_set(err, st, "%s: %s", file, msg);
}

fs_status fs_preset_finish(fs_config *cfg, fs_error *err)
{
	fs_deplete *d = &cfg->model.motor;
	d->kind = d->isp_s > 0 ? FS_DEPLETE_ISP
		  : d->burn_rate > 0 ? FS_DEPLETE_BURN_RATE
		  : d->m_prop > 0 ? FS_DEPLETE_PROPELLANT : FS_DEPLETE_NONE;
	fs_status st = fs_model_finish(&cfg->model, err);
	if (st)
		return at_mark(cfg, st, err);
	if ((st = fs_config_validate(cfg, err)))
		return at_mark(cfg, st, err);
	/* a table is converted to the model's units on load */
	cfg->thrust.system = cfg->model.units;
	cfg->thrust.g = cfg->model.g;
	fs_thrust *th = NULL;
	if ((st = fs_thrust_create(&cfg->thrust, &th, err)) ||
	    (st = fs_motor_mass_check(d, th, err))) {
		char msg[FS_ERROR_MSG_MAX];
		snprintf(msg, sizeof msg, "%s", err ? err->msg : "");
		fs_thrust_free(&th);
		/* table errors already name their file:line */
		if (strncmp(msg, cfg->thrust.file, strlen(cfg->thrust.file)) == 0 &&
		    cfg->thrust.file[0])
			return fs_error_set(err, st, "%s", unquote(msg));
		return at_mark(cfg, st, err);
	}
	fs_thrust_free(&th);
	return FS_OK;
}

/* ---------------------------------------------------- keeping old files */

/* Keeps the file at path (if there is one) as "path~" before a new one is
 * renamed over it: a hard link, so that path itself never goes missing,
 * or a copy where the file system refuses links. */
static fs_status keep_previous(const char *path, fs_error *err)
{
	char bak[FS_PATH_MAX + 2];
	if ((size_t)snprintf(bak, sizeof bak, "%s~", path) >= sizeof bak)
		return fs_error_set(err, FS_ERR_IO, "%s: path too long for a backup", path);
	FILE *in = fopen(path, "rb");
	if (!in)
		return errno == ENOENT ? FS_OK
		       : fs_error_set(err, FS_ERR_IO, "%s: cannot read it to keep a "
				      "backup: %s", path, strerror(errno));
	if (unlink(bak) && errno != ENOENT) {
		fclose(in);
		return fs_error_set(err, FS_ERR_IO, "%s: cannot replace: %s", bak,
				    strerror(errno));
	}
	if (link(path, bak) == 0) {
		fclose(in);
		return FS_OK;
	}
	FILE *out = fopen(bak, "wb");
	bool ok = out != NULL;
	char buf[8192];
	size_t n;
	while (ok && (n = fread(buf, 1, sizeof buf, in)) > 0)
		ok = fwrite(buf, 1, n, out) == n;
	ok = ok && !ferror(in);
	fclose(in);
	if (out)
		ok = (fflush(out) == 0 && fsync(fileno(out)) == 0) & (fclose(out) == 0) && ok;
	if (!ok) {
		int e = errno;
		unlink(bak);
		return fs_error_set(err, FS_ERR_IO, "%s: cannot write the backup: %s", bak,
				    strerror(e));
	}
	return FS_OK;
}

/* The directory of path, resolved (realpath), into dir. */
static bool real_dir(const char *path, char *dir, size_t n)
{
	char d[FS_PATH_MAX], r[PATH_MAX];
	dir_of(path, d, sizeof d);
	if (!realpath(d, r))
		return false;
	return (size_t)snprintf(dir, n, "%s", r) < n;
}

/* The path of the file target (absolute) relative to directory from
 * (absolute, resolved): from "/a/b/c" to "/a/b/d/x.yaml" is "../d/x.yaml". */
static void relative_to(const char *from, const char *target, char *out, size_t n)
{
	size_t i = 0, cut = 0; /* cut: just after the last common '/' */
	while (from[i] && from[i] == target[i]) {
		if (from[i] == '/')
			cut = i + 1;
		i++;
	}
	if (!from[i] && target[i] == '/')
		cut = i + 1; /* from is a directory above target */
	size_t len = 0;
	out[0] = '\0';
	if (from[cut]) /* one ".." for each component of from left after cut */
		for (const char *p = from + cut - (cut > 0); *p && len + 4 < n; p++)
			if (*p == '/')
				len += (size_t)snprintf(out + len, n - len, "../");
	snprintf(out + len, n - len, "%s", target + cut);
}

/* A relative path in the mapping at key (the preset's model: file, or the
 * thrust table's file:) rewritten for a preset written to dst_dir instead
 * of src_dir, so that the written preset still finds it. */
static fs_status rebase_path(struct fy_document *doc, struct fy_node *map,
			     const char *key, const char *src_dir, const char *dst_dir,
			     fs_error *err)
{
	struct fy_node_pair *p = map ? fy_node_mapping_lookup_pair_by_string(map, key, FY_NT) : NULL;
	struct fy_node *v = p ? fy_node_pair_value(p) : NULL;
	if (!v || fy_node_get_type(v) != FYNT_SCALAR)
		return FS_OK;
	const char *rel = fy_node_get_scalar0(v);
	if (!rel || rel[0] == '/')
		return FS_OK;
	char joined[2 * FS_PATH_MAX], abs_path[PATH_MAX], out[2 * FS_PATH_MAX];
	snprintf(joined, sizeof joined, "%s/%s", src_dir, rel);
	if (!realpath(joined, abs_path))
		return FS_OK; /* a missing file stays as written; loading says so */
	relative_to(dst_dir, abs_path, out, sizeof out);
	struct fy_node *nv = fy_node_create_scalar_copy(doc, out, FY_NT);
	if (!nv || fy_node_pair_set_value(p, nv))
		return fs_error_set(err, FS_ERR_NOMEM, "--write: out of memory");
	return FS_OK;
}

/* ------------------------------------------------------------- writing */

static fs_status set_in_doc(struct fy_document *doc, const char *path,
			    double value, fs_error *err)
{
	static const char *const sections[] = {"thrust", "stabilizer", "reference",
					       "actuator", "sensors", "run"};
	char sec[64], key[64];
	if (sscanf(path, "%63[^.].%63s", sec, key) != 2 || strchr(key, '.'))
		return fs_error_set(err, FS_ERR_INPUT, "--write: '%s' is not SECTION.KEY",
				    path);
	bool ok = false;
	for (int i = 0; i < 6; i++)
		ok |= strcmp(sec, sections[i]) == 0;
	if (!ok)
		return fs_error_set(err, FS_ERR_INPUT,
			"--write: %s lives in the model file, not the preset; edit "
			"the model instead", path);
	struct fy_node *root = fy_document_root(doc);
	struct fy_node *m = fy_node_mapping_lookup_by_string(root, sec, FY_NT);
	if (!m) {
		m = fy_node_create_mapping(doc);
		if (!m || fy_node_mapping_append(root, fy_node_create_scalar_copy(doc, sec, FY_NT), m))
			return fs_error_set(err, FS_ERR_NOMEM, "--write: out of memory");
	}
	char buf[64];
	for (int prec = 6; prec <= 17; prec++) { /* the shortest that reads back */
		snprintf(buf, sizeof buf, "%.*g", prec, value);
		if (strtod(buf, NULL) == value)
			break;
	}
	struct fy_node *v = fy_node_create_scalar_copy(doc, buf, FY_NT);
	struct fy_node_pair *p = fy_node_mapping_lookup_pair_by_string(m, key, FY_NT);
	int rc = !v ? -1 : p ? fy_node_pair_set_value(p, v)
		 : fy_node_mapping_append(m, fy_node_create_scalar_copy(doc, key, FY_NT), v);
	return rc ? fs_error_set(err, FS_ERR_IO, "--write: cannot set %s", path) : FS_OK;
}

/* doc as text after the comment lines that open src (libfyaml keeps the
 * comments inside the document but not those before its first key);
 * malloc'ed, NULL when out of memory. */
static char *emit_with_head(struct fy_document *doc, const char *src)
{
	char *text = fy_emit_document_to_string(doc, FYECF_MODE_PRETTY | FYECF_OUTPUT_COMMENTS);
	if (!text)
		return NULL;
	size_t tl = strlen(text), hl = 0, cap = tl + 1;
	char *all = NULL, line[1024];
	FILE *in = fopen(src, "r");
	while (in && fgets(line, sizeof line, in) && line[0] == '#') {
		size_t ll = strlen(line);
		char *grown = realloc(all, cap + hl + ll);
		if (!grown)
			break;
		all = grown;
		memcpy(all + hl, line, ll);
		hl += ll;
	}
	if (in)
		fclose(in);
	char *out = realloc(all, hl + tl + 1);
	if (!out) {
		free(all), free(text);
		return NULL;
	}
	memcpy(out + hl, text, tl + 1);
	free(text);
	return out;
}

fs_status fs_preset_write_values(const char *src, const char *dst,
				 const char *const *paths, const double *values,
				 int n, fs_error *err)
{
	struct fy_parse_cfg pc = {.flags = FYPCF_QUIET | FYPCF_PARSE_COMMENTS};
	char *in;
	size_t len;
	fs_status ls = fs_text_load(src, FS_PRESET_FILE_MAX, &in, &len, err);
	if (ls)
		return ls;
	struct fy_document *doc = fy_document_build_from_malloc_string(&pc, in, len); /* owns in */
	if (!doc || !fy_document_root(doc) ||
	    fy_node_get_type(fy_document_root(doc)) != FYNT_MAPPING) {
		fy_document_destroy(doc);
		return fs_error_set(err, FS_ERR_INPUT, "%s: cannot read the preset", src);
	}
	fs_status st = FS_OK;
	for (int i = 0; !st && i < n; i++)
		st = set_in_doc(doc, paths[i], values[i], err);
	char sdir[PATH_MAX], ddir[PATH_MAX];
	if (!st && !real_dir(dst, ddir, sizeof ddir))
		st = fs_error_set(err, FS_ERR_IO, "%s: cannot write: its directory "
				  "does not exist", dst);
	if (!st && real_dir(src, sdir, sizeof sdir) && strcmp(sdir, ddir)) {
		struct fy_node *root = fy_document_root(doc);
		st = rebase_path(doc, root, "model", sdir, ddir, err);
		if (!st)
			st = rebase_path(doc, fy_node_mapping_lookup_by_string(root, "thrust",
						FY_NT), "file", sdir, ddir, err);
	}
	/* Emit to memory and let go of the source before the safe write
	 * replaces dst, which may be src; the old dst is kept as dst~. */
	char *text = st ? NULL : emit_with_head(doc, src);
	fy_document_destroy(doc);
	if (!st && !text)
		st = fs_error_set(err, FS_ERR_NOMEM, "%s: cannot format the preset", dst);
	if (!st)
		st = keep_previous(dst, err);
	if (!st)
		st = fs_safefile_write(dst, text, strlen(text), err);
	free(text);
	return st;
}

/* ------------------------------------------------------ saving a preset */

/* The shortest decimal that reads back to x exactly, in one of sixteen
 * rotating buffers (one fprintf takes up to nine). */
static const char *D(double x)
{
	static char buf[16][32];
	static int k;
	k = (k + 1) % 16;
	for (int prec = 6; prec <= 17; prec++) {
		snprintf(buf[k], sizeof buf[k], "%.*g", prec, x);
		if (strtod(buf[k], NULL) == x)
			break;
	}
	return buf[k];
}

static void yaml_str(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (; *s; s++) {
		if (*s == '"' || *s == '\\')
			fputc('\\', fp);
		fputc(*s, fp);
	}
	fputc('"', fp);
}

static const char *mass_name(const fs_model *m, int i)
{
	return i == FS_GROUND ? "ground" : m->masses[i].name;
}

static void save_model(FILE *fp, const fs_model *m)
{
	fprintf(fp, "model:\n  units: {system: %s, g: %s}\n  vehicle:\n    masses:\n",
		units_names[m->units], D(m->g));
	for (int i = 0; i < m->n_masses; i++) {
		fprintf(fp, "      - {name: ");
		yaml_str(fp, m->masses[i].name);
		fprintf(fp, ", m: %s}\n", D(m->masses[i].m));
	}
	fprintf(fp, "    links:%s\n", m->n_links ? "" : " []");
	for (int i = 0; i < m->n_links; i++) {
		const fs_link *l = &m->links[i];
		fprintf(fp, "      - {a: ");
		yaml_str(fp, mass_name(m, l->a));
		fprintf(fp, ", b: ");
		yaml_str(fp, mass_name(m, l->b));
		fprintf(fp, ", k: %s, c: %s}\n", D(l->k), D(l->c));
	}
	fprintf(fp, "    attach: ");
	yaml_str(fp, m->masses[m->attach].name);
	fprintf(fp, "\n  motor:\n    mass: %s\n", D(m->motor.m0));
	if (m->motor.isp_s > 0)
		fprintf(fp, "    isp: %s\n", D(m->motor.isp_s));
	if (m->motor.burn_rate > 0)
		fprintf(fp, "    burn_rate: %s\n", D(m->motor.burn_rate));
	if (m->motor.m_prop > 0)
		fprintf(fp, "    propellant_mass: %s\n", D(m->motor.m_prop));
	if (m->motor_link_k > 0)
		fprintf(fp, "    link: {k: %s, c: %s}\n", D(m->motor_link_k), D(m->motor_link_c));
	fprintf(fp, "  strut:\n");
	if (m->strut_k > 0)
		fprintf(fp, "    k: %s\n", D(m->strut_k));
	else
		fprintf(fp, "    transducer_k: %s\n    actuator_k: %s\n", D(m->transducer_k), D(m->actuator_k));
	if (m->analog_k > 0)
		fprintf(fp, "    analog_link: {k: %s, c: %s}\n", D(m->analog_k), D(m->analog_c));
}

static void save_thrust(FILE *fp, const fs_thrust_spec *t)
{
	fprintf(fp, "thrust:\n  shape: %s\n  start: %s\n", shape_names[t->shape], D(t->start_s));
	switch (t->shape) {
	case FS_THRUST_STEP:
		fprintf(fp, "  peak: %s\n", D(t->peak));
		break;
	case FS_THRUST_PULSE:
		fprintf(fp, "  peak: %s\n  duration: %s\n", D(t->peak), D(t->duration_s));
		break;
	case FS_THRUST_TRAPEZOID:
		fprintf(fp, "  peak: %s\n  rise: %s\n  fall: %s\n", D(t->peak), D(t->rise_s), D(t->fall_s));
		if (t->impulse > 0)
			fprintf(fp, "  impulse: %s\n", D(t->impulse));
		else
			fprintf(fp, "  burn_time: %s\n", D(t->burn_time_s));
		break;
	case FS_THRUST_TABLE: {
		/* absolute, so that the saved preset reads it from anywhere */
		char abs_path[PATH_MAX];
		fprintf(fp, "  file: ");
		yaml_str(fp, realpath(t->file, abs_path) ? abs_path : t->file);
		if (t->motor[0]) {
			fprintf(fp, "\n  motor: ");
			yaml_str(fp, t->motor);
		}
		if (t->units[0]) {
			fprintf(fp, "\n  units: ");
			yaml_str(fp, t->units);
		}
		fprintf(fp, "\n  interp: %s\n", interp_names[t->interp]);
		if (t->scale > 0)
			fprintf(fp, "  scale: %s\n", D(t->scale));
		if (t->time_scale > 0)
			fprintf(fp, "  time_scale: %s\n", D(t->time_scale));
		break;
	}
	}
}

static void save_rest(FILE *fp, const fs_config *c)
{
	const fs_stab_spec *s = &c->stabilizer;
	fprintf(fp, "stabilizer:\n  kind: %s\n  enabled: %s\n", stab_names[s->kind],
		s->enabled ? "true" : "false");
	if (s->attach >= 0) {
		fprintf(fp, "  attach: ");
		yaml_str(fp, c->model.masses[s->attach].name);
		fputc('\n', fp);
	}
	fprintf(fp, "  omega: %s\n  sk: %s\n  zeta: %s\n  sc: %s\n", D(s->omega), D(s->sk), D(s->zeta), D(s->sc));
	if (s->mvm > 0) fprintf(fp, "  mvm: %s\n", D(s->mvm));
	if (s->k_ref > 0) fprintf(fp, "  k_ref: %s\n", D(s->k_ref));
	if (s->c_ref > 0) fprintf(fp, "  c_ref: %s\n", D(s->c_ref));
	fprintf(fp, "reference: {e: %s, f: %s", D(c->reference.e), D(c->reference.f));
	if (c->reference.compensation != FS_COMP_NONE)
		fprintf(fp, ", compensation: %s",
			fs_compensation_names[c->reference.compensation]);
	fprintf(fp, "}\n");
	fprintf(fp, "actuator: {kind: %s, bandwidth: %s, zeta: %s}\n",
		actuator_names[c->actuator.kind], D(c->actuator.bandwidth_hz), D(c->actuator.zeta));
	const fs_sensor_spec *n = &c->sensors;
	fprintf(fp, "sensors: {force_bias: %s, force_scale: %s, force_noise: %s, "
		"accel_bias: %s, accel_scale: %s, accel_noise: %s, mass_error: "
		"%s, noise_bandwidth: %s, seed: %s}\n", D(n->force_bias), D(n->force_scale), D(n->force_noise), D(n->accel_bias), D(n->accel_scale), D(n->accel_noise), D(n->mass_error), D(n->noise_bandwidth_hz), D(n->seed));
	const fs_run_spec *r = &c->run;
	fprintf(fp, "run: {mode: %s, integrator: %s, computer: %s, mass_tol: %s, "
		"duration: %s, output_rate: %s, rtol: %s, "
		"atol: %s, max_step: %s, max_steps: %ld, max_wall: %s, max_memory: %s",
		mode_names[r->mode],
		integrator_names[r->integrator], computer_names[r->computer], D(r->mass_tol),
		D(r->duration_s), D(r->output_rate_hz), D(r->rtol), D(r->atol), D(r->max_step_s),
		r->max_steps, D(r->max_wall_s), D(r->max_memory_mb));
	if (r->record_filter_hz > 0)
		fprintf(fp, ", record_filter: %s", D(r->record_filter_hz));
	fprintf(fp, "}\n");
	const fs_live_spec *l = &c->live;
	fprintf(fp, "live: {rate: %s, duration: %s, warmup: %s, stroke: %s, "
		"rate_limit: %s, hold: %s, force_limit: %s, load_cell_rating: %s, "
		"accel_limit: %s, stale_periods: %ld, overrun_policy: %s, "
		"overrun_limit: %ld, tare_max_force: %s, tare_max_accel: %s, "
		"adc_bits: %ld, force_range: %s, accel_range: %s, delay_samples: "
		"%ld, spin_us: %s, cpu: %ld, priority: %ld, ring_samples: %ld%s}\n",
		D(l->rate_hz), D(l->duration_s), D(l->warmup_s), D(l->stroke),
		D(l->rate_limit), D(l->hold), D(l->force_limit),
		D(l->load_cell_rating), D(l->accel_limit), l->stale_periods,
		overrun_names[l->overrun_policy], l->overrun_limit,
		D(l->tare_max_force), D(l->tare_max_accel), l->adc_bits,
		D(l->force_range), D(l->accel_range), l->delay_samples,
		D(l->spin_us), l->cpu, l->priority, l->ring_samples,
		l->computer == FS_LIVE_COMPUTER_HELD ? ", computer: held" : "");
	const fs_stability_spec *st = &c->stability;
	fprintf(fp, "stability: {at: %s, ts: %s, hold: %s, delay: %s}\n", D(st->at_s),
		D(st->ts_s), stab_hold_names[st->hold], D(st->delay_s));
	if (c->intended.split || c->intended.grounded)
		fprintf(fp, "intended: {split: %s, grounded: %s}\n",
			c->intended.split ? "true" : "false",
			c->intended.grounded ? "true" : "false");
	if (c->n_checks)
		fprintf(fp, "checks:\n");
	for (int i = 0; i < c->n_checks; i++) {
		const fs_check *k = &c->checks[i];
		fprintf(fp, "  - {metric: %s", k->metric);
		if (k->has_min) fprintf(fp, ", min: %s", D(k->min));
		if (k->has_max) fprintf(fp, ", max: %s", D(k->max));
		if (k->note[0]) {
			fprintf(fp, ", note: ");
			yaml_str(fp, k->note);
		}
		fprintf(fp, "}\n");
	}
	if (c->sweep.n_params || c->sweep.n_metrics) {
		fprintf(fp, "sweep:\n  params: [");
		for (int i = 0; i < c->sweep.n_params; i++) {
			fprintf(fp, "%s", i ? ", " : "");
			yaml_str(fp, c->sweep.params[i]);
		}
		fprintf(fp, "]\n  metrics: [");
		for (int i = 0; i < c->sweep.n_metrics; i++)
			fprintf(fp, "%s%s", i ? ", " : "", c->sweep.metrics[i]);
		fprintf(fp, "]\n");
	}
}

static void save_uncertainty(FILE *fp, const fs_unc_spec *u)
{
	if (!u->n_params)
		return;
	fprintf(fp, "uncertainty:\n  samples: %ld\n  seed: %lu\n  scheme: %s\n  params:\n",
		u->samples, u->seed, scheme_names[u->scheme]);
	for (int i = 0; i < u->n_params; i++) {
		const fs_unc_param *p = &u->params[i];
		fprintf(fp, "    - {path: %s, dist: %s", p->path, dist_names[p->dist]);
		if (p->has_mean) fprintf(fp, ", mean: %s", D(p->mean));
		if (p->has_sigma) fprintf(fp, ", sigma: %s", D(p->sigma));
		if (p->has_tol) fprintf(fp, ", tol: %s, k: %s", D(p->tol), D(p->k));
		if (p->has_min) fprintf(fp, ", min: %s", D(p->min));
		if (p->has_max) fprintf(fp, ", max: %s", D(p->max));
		if (p->relative) fprintf(fp, ", relative: true");
		fprintf(fp, "}\n");
	}
	if (u->n_corr)
		fprintf(fp, "  correlations:\n");
	for (int i = 0; i < u->n_corr; i++)
		fprintf(fp, "    - {a: %s, b: %s, rho: %s}\n", u->params[u->corr[i].a].path,
			u->params[u->corr[i].b].path, D(u->corr[i].rho));
	if (u->n_metrics) {
		fprintf(fp, "  metrics: [");
		for (int i = 0; i < u->n_metrics; i++)
			fprintf(fp, "%s%s", i ? ", " : "", u->metrics[i]);
		fprintf(fp, "]\n");
	}
}

fs_status fs_preset_save(const fs_config *cfg, const char *path, fs_error *err)
{
	if (cfg->model.attach < 0 || cfg->model.attach >= cfg->model.n_masses)
		return fs_error_set(err, FS_ERR_INPUT, "save: the model has no attach mass");
	fs_safefile *sf;
	fs_status st = fs_safefile_open(path, FS_SAFEFILE_REPLACE, &sf, err);
	if (st)
		return st;
	FILE *fp = fs_safefile_stream(sf);
	fprintf(fp, "# written by flightstand; the model is inline\nname: ");
	yaml_str(fp, cfg->name[0] ? cfg->name : "flightstand preset");
	fputc('\n', fp);
	save_model(fp, &cfg->model);
	save_thrust(fp, &cfg->thrust);
	save_rest(fp, cfg);
	save_uncertainty(fp, &cfg->uncertainty);
	/* keep the old file as path~, then temp file, checked writes, fsync,
	 * rename: a failed save loses nothing and a mistaken one can be undone */
	st = keep_previous(path, err);
	if (st) {
		fs_safefile_abort(&sf);
		return st;
	}
	return fs_safefile_commit(&sf, err);
}
