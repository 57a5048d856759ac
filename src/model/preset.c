/*
 * preset.c - YAML model and preset files in and out (libfyaml document
 * API).  The scalar fields are the rows of the field table (field.h): a
 * YAML section's keys are its rows, read and written by the table; the
 * lists (masses, links, checks, sweep, uncertainty) are read and written
 * here.  --set, get and text are field.h's (thin wrappers below).
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include "model/preset.h"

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

#include "model/field.h"
#include "model/metric.h"
#include "base/safefile.h"
#include "base/textfile.h"
#include "files/yamlpos.h"

/* A preset or model file larger than this is refused before parsing. */
#define FS_PRESET_FILE_MAX (4u << 20) /* bytes */

/* The number types of list items (a mass's m, a link's k, a check's
 * max), as the field table names them. */
typedef fs_field_type field_type;
#define F_NUM FS_FIELD_NUM
#define F_POS FS_FIELD_POS
#define F_NONNEG FS_FIELD_NONNEG

/* Where a value came from, for messages: "file:line:col: " or "--set ". */
typedef struct {
	char where[FS_PATH_MAX + 32];
	const char *dir; /* directory for relative paths */
} origin;

/* --------------------------------------------------------- value parse */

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

static fs_status set_number(const char *path, field_type t, double *dst,
			    const char *text, const origin *o, fs_error *err)
{
	return fs_field_parse_number(t, path, "", text, o->where, dst, err);
}

/* ------------------------------------------------------------- YAML walk */

typedef struct {
	const char *file;
	const char *dir;
	fs_error *err;
	fs_config *cfg;   /* where the source marks go                 */
	int file_id;      /* fs_mark.file: 0 the preset, 1 the model   */
} yctx;

static void node_pos(struct fy_node *n, int *line, int *col);

/* Records where the node of path is, for checks after parsing. */
static void ymark(const yctx *y, const char *path, struct fy_node *at)
{
	int line, col;
	node_pos(at, &line, &col);
	if (line > 0)
		fs_config_mark(y->cfg, path, y->file_id, line, col);
}

/* As node_pos_own; a node with no scalar token of its own (a null value,
 * {} or []) takes the position of the mapping key that holds it, or of an
 * enclosing one. */
static void node_pos(struct fy_node *n, int *line, int *col)
{
	fs_yaml_node_pos(n, line, col);
	for (struct fy_node *c = n; c && !*line; c = fy_node_get_parent(c)) {
		struct fy_node *p = fy_node_get_parent(c);
		if (!p || fy_node_get_type(p) != FYNT_MAPPING)
			continue;
		void *it = NULL;
		struct fy_node_pair *pr;
		while ((pr = fy_node_mapping_iterate(p, &it)))
			if (fy_node_pair_value(pr) == c) {
				fs_yaml_node_pos(fy_node_pair_key(pr), line, col);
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
	return fs_error_at(y->err, FS_ERR_INPUT, NULL, line, col, "%s:%d:%d: %s",
			   y->file, line, col, msg);
}

/* A value's refusal (its field named by the setter) gets the value's line
 * and column as data too. */
static fs_status yplace(struct fy_node *at, fs_status st, fs_error *err)
{
	if (st && err)
		node_pos(at, &err->line, &err->col);
	return st;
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
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		if (f->item != FS_FIELD_SCALAR || strncmp(f->path, section, sl) ||
		    f->path[sl] != '.' || strchr(f->path + sl + 1, '.'))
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
		fs_field_id id = {i, -1};
		if ((st = fs_field_parse(c, id, text, o.where, o.dir, y->err)))
			return yplace(v, st, y->err);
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
	for (int i = 0; i < fs_field_count() && n < 48; i++) {
		const char *p = fs_field_row(i)->path;
		if (fs_field_row(i)->item == FS_FIELD_SCALAR && !strncmp(p, name, sl) && p[sl] == '.' && !strchr(p + sl + 1, '.'))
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
	origin o;
	yorigin(y, v, &o);
	ymark(y, path, v);
	return yplace(v, set_number(path, t, out, text, &o, y->err), y->err);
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
	static const char *const keys[] = {"metric", "min", "max", "note", "expect",
					     NULL};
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
	struct fy_node *ex = fy_node_mapping_lookup_by_string(item, "expect", FY_NT);
	snprintf(sub, sizeof sub, "%s.expect", path);
	const char *expect = ex ? scalar(y, ex, item, sub, &st) : "pass";
	if (st)
		return st;
	if (strcmp(expect, "pass") && strcmp(expect, "fail"))
		return yerr(y, ex, "%s: '%s': expected pass or fail", sub, expect);
	k->expect_fail = !strcmp(expect, "fail");
	if (k->expect_fail && !note[0])
		return yerr(y, ex, "%s: fail needs a note saying why the check fails",
			    sub);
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
	fs_field_id fid;
	char known[1024];
	if (st)
		return st;
	if (strlen(text) >= sizeof u->path || fs_field_resolve(c, text, &fid, "", NULL) ||
	    !fs_field_get_num(c, fid, &nominal))
		return yerr(y, pn, "%s.path: '%s' is not a numeric preset field (%s)",
			    path, text, fs_field_known(text, known, sizeof known));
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
		   !fs_field_parse_bool(text, &u->relative)))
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
	node_pos(item, &k->line, &k->col);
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
	for (int j = 0; j < i; j++) { /* one pair, two values: which is meant? */
		const fs_unc_corr *o = &c->uncertainty.corr[j];
		if (((o->a == k->a && o->b == k->b) || (o->a == k->b && o->b == k->a)) &&
		    o->rho != k->rho)
			return yerr(y, item, "%s: %s with %s has rho %g here and %g in "
				    "uncertainty.correlations[%d] at line %d; give each "
				    "pair once", path, c->uncertainty.params[k->a].path,
				    c->uncertainty.params[k->b].path, k->rho, o->rho, j,
				    o->line);
	}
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
	const char *text = scalar(y, sn, u, "uncertainty.scheme", &st);
	if (st)
		return st;
	for (int i = 0; scheme_names[i]; i++)
		if (!strcmp(text, scheme_names[i])) {
			s->scheme = (fs_unc_scheme)i;
			return FS_OK;
		}
	origin o;
	yorigin(y, sn, &o);
	return fs_error_at(y->err, FS_ERR_INPUT, "uncertainty.scheme", 0, 0,
			   "%suncertainty.scheme: expected one of random, lhs, sobol "
			   "(got '%s')", o.where, text);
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
		const fs_metric_info *mi = fs_metric_find(s->metrics[i]);
		if (!mi || !mi->from_summary)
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

/* ---------------------------------------------- the field table's calls */

fs_status fs_preset_set_opt(fs_config *cfg, const char *assignment,
			    const char *option, fs_error *err)
{
	return fs_field_assign(cfg, assignment, option, err);
}

fs_status fs_preset_set(fs_config *cfg, const char *assignment, fs_error *err)
{
	return fs_field_assign(cfg, assignment, "--set", err);
}

fs_status fs_preset_get(const fs_config *cfg, const char *path, double *value,
			fs_error *err)
{
	fs_field_id id;
	if (!fs_field_resolve(cfg, path, &id, "", NULL) &&
	    fs_field_get_num(cfg, id, value))
		return FS_OK;
	char known[1024];
	return fs_error_at(err, FS_ERR_INPUT, path, 0, 0,
			   "%s: not a numeric field (%s)", path,
			   fs_field_known(path, known, sizeof known));
}

const char *const *fs_preset_choices(const char *path)
{
	return fs_field_choices(path);
}

bool fs_preset_text(const fs_config *cfg, const char *path, char *buf,
		    size_t n)
{
	fs_field_id id = {fs_field_find(path), -1};
	if (id.row < 0)
		return false;
	fs_field_type t = fs_field_row(id.row)->type;
	if (t == FS_FIELD_NUM || t == FS_FIELD_POS || t == FS_FIELD_NONNEG ||
	    t == FS_FIELD_INT)
		return false;
	fs_field_value_text(cfg, id, buf, n, NULL);
	return true;
}

const char *fs_preset_paths(void)
{
	return fs_field_paths();
}

fs_status fs_preset_finish(fs_config *cfg, fs_error *err)
{
	return fs_config_finish(cfg, err);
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
					       "actuator", "sensors", "run", "live"};
	char sec[64], key[64];
	if (sscanf(path, "%63[^.].%63s", sec, key) != 2 || strchr(key, '.'))
		return fs_error_set(err, FS_ERR_INPUT, "--write: '%s' is not SECTION.KEY",
				    path);
	bool ok = false;
	for (int i = 0; i < 7; i++)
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
	fs_field_shortest(value, buf, sizeof buf); /* the shortest that reads back */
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

/* A number as it reads back exactly (fs_field_shortest), into a buffer of
 * the caller's: every value is formatted where it is written. */
typedef struct {
	char s[32];
} num_text;

static const char *N(num_text *b, double x)
{
	return fs_field_shortest(x, b->s, sizeof b->s);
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

/* "key: value" of row i; a table file absolute, so that the saved preset
 * reads it from anywhere. */
static void save_value(FILE *fp, const fs_config *c, int i)
{
	const fs_field *f = fs_field_row(i);
	fs_field_id id = {i, -1};
	char text[FS_PATH_MAX + 8], abs_path[PATH_MAX];
	bool quote;
	fs_field_value_text(c, id, text, sizeof text, &quote);
	fprintf(fp, "%s: ", strrchr(f->path, '.') + 1);
	if (f->type == FS_FIELD_PATH && realpath(text, abs_path))
		yaml_str(fp, abs_path);
	else if (quote)
		yaml_str(fp, text);
	else
		fputs(text, fp);
}

/* Row i's path is section.KEY (one level below section). */
static bool in_section(const fs_field *f, const char *section)
{
	size_t sl = strlen(section);
	return f->item == FS_FIELD_SCALAR && !strncmp(f->path, section, sl) &&
	       f->path[sl] == '.' && !strchr(f->path + sl + 1, '.');
}

/* The saved rows of section on one line, "{a: 1, b: 2}"; false (nothing
 * written) when it has none. */
static bool save_flow(FILE *fp, const fs_config *c, const char *section,
		      int indent, const char *key)
{
	int n = 0;
	for (int i = 0; i < fs_field_count(); i++) {
		if (!in_section(fs_field_row(i), section) || !fs_field_is_saved(c, i))
			continue;
		fprintf(fp, n++ ? ", " : "%*s%s: {", indent, "", key);
		save_value(fp, c, i);
	}
	if (n)
		fprintf(fp, "}\n");
	return n > 0;
}

/* The saved rows of section one per line at indent + 2 (the heading is
 * the caller's), then its sub-sections ("motor.link") each on one line. */
static void save_block(FILE *fp, const fs_config *c, const char *section,
		       int indent)
{
	size_t sl = strlen(section);
	for (int i = 0; i < fs_field_count(); i++)
		if (in_section(fs_field_row(i), section) && fs_field_is_saved(c, i)) {
			fprintf(fp, "%*s", indent + 2, "");
			save_value(fp, c, i);
			fputc('\n', fp);
		}
	char done[8][64];
	int n_done = 0;
	for (int i = 0; i < fs_field_count() && n_done < 8; i++) {
		const fs_field *f = fs_field_row(i);
		if (f->item != FS_FIELD_SCALAR || strncmp(f->path, section, sl) ||
		    f->path[sl] != '.')
			continue;
		const char *key = f->path + sl + 1, *dot = strchr(key, '.');
		if (!dot || (size_t)(dot - f->path) >= sizeof done[0])
			continue;
		char sub[64];
		snprintf(sub, sizeof sub, "%.*s", (int)(dot - f->path), f->path);
		bool seen = false;
		for (int j = 0; j < n_done; j++)
			seen |= !strcmp(done[j], sub);
		if (seen)
			continue;
		snprintf(done[n_done++], sizeof done[0], "%s", sub);
		char name[64];
		snprintf(name, sizeof name, "%.*s", (int)(dot - key), key);
		save_flow(fp, c, sub, indent + 2, name);
	}
}

static void save_model(FILE *fp, const fs_config *c)
{
	const fs_model *m = &c->model;
	num_text a, b;
	fprintf(fp, "model:\n");
	save_flow(fp, c, "units", 2, "units");
	fprintf(fp, "  vehicle:\n    masses:\n");
	for (int i = 0; i < m->n_masses; i++) {
		fprintf(fp, "      - {name: ");
		yaml_str(fp, m->masses[i].name);
		fprintf(fp, ", m: %s}\n", N(&a, m->masses[i].m));
	}
	fprintf(fp, "    links:%s\n", m->n_links ? "" : " []");
	for (int i = 0; i < m->n_links; i++) {
		const fs_link *l = &m->links[i];
		fprintf(fp, "      - {a: ");
		yaml_str(fp, mass_name(m, l->a));
		fprintf(fp, ", b: ");
		yaml_str(fp, mass_name(m, l->b));
		fprintf(fp, ", k: %s, c: %s}\n", N(&a, l->k), N(&b, l->c));
	}
	save_block(fp, c, "vehicle", 2);
	fprintf(fp, "  motor:\n");
	save_block(fp, c, "motor", 2);
	fprintf(fp, "  strut:\n");
	save_block(fp, c, "strut", 2);
}

/* The preset's sections in the order a save writes them; a block section
 * one field per line, the others on one line each. */
static const struct {
	const char *name;
	bool block;
} saved_sections[] = {
	{"thrust", true}, {"stabilizer", true}, {"reference", false},
	{"actuator", false}, {"sensors", false}, {"run", false}, {"live", false},
	{"stability", false}, {"intended", false},
};

static void save_checks_sweep(FILE *fp, const fs_config *c)
{
	num_text a;
	if (c->n_checks)
		fprintf(fp, "checks:\n");
	for (int i = 0; i < c->n_checks; i++) {
		const fs_check *k = &c->checks[i];
		fprintf(fp, "  - {metric: %s", k->metric);
		if (k->has_min) fprintf(fp, ", min: %s", N(&a, k->min));
		if (k->has_max) fprintf(fp, ", max: %s", N(&a, k->max));
		if (k->note[0]) {
			fprintf(fp, ", note: ");
			yaml_str(fp, k->note);
		}
		if (k->expect_fail)
			fprintf(fp, ", expect: fail");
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

static void save_rest(FILE *fp, const fs_config *c)
{
	int n = (int)(sizeof saved_sections / sizeof saved_sections[0]);
	for (int i = 0; i < n; i++) {
		const char *name = saved_sections[i].name;
		if (saved_sections[i].block) {
			fprintf(fp, "%s:\n", name);
			save_block(fp, c, name, 0);
		} else {
			save_flow(fp, c, name, 0, name);
		}
	}
	save_checks_sweep(fp, c);
}

static void save_uncertainty(FILE *fp, const fs_unc_spec *u)
{
	num_text a, b;
	if (!u->n_params)
		return;
	fprintf(fp, "uncertainty:\n  samples: %ld\n  seed: %lu\n  scheme: %s\n  params:\n",
		u->samples, u->seed, scheme_names[u->scheme]);
	for (int i = 0; i < u->n_params; i++) {
		const fs_unc_param *p = &u->params[i];
		fprintf(fp, "    - {path: %s, dist: %s", p->path, dist_names[p->dist]);
		if (p->has_mean) fprintf(fp, ", mean: %s", N(&a, p->mean));
		if (p->has_sigma) fprintf(fp, ", sigma: %s", N(&a, p->sigma));
		if (p->has_tol) fprintf(fp, ", tol: %s, k: %s", N(&a, p->tol), N(&b, p->k));
		if (p->has_min) fprintf(fp, ", min: %s", N(&a, p->min));
		if (p->has_max) fprintf(fp, ", max: %s", N(&a, p->max));
		if (p->relative) fprintf(fp, ", relative: true");
		fprintf(fp, "}\n");
	}
	if (u->n_corr)
		fprintf(fp, "  correlations:\n");
	for (int i = 0; i < u->n_corr; i++)
		fprintf(fp, "    - {a: %s, b: %s, rho: %s}\n", u->params[u->corr[i].a].path,
			u->params[u->corr[i].b].path, N(&a, u->corr[i].rho));
	if (u->n_metrics) {
		fprintf(fp, "  metrics: [");
		for (int i = 0; i < u->n_metrics; i++)
			fprintf(fp, "%s%s", i ? ", " : "", u->metrics[i]);
		fprintf(fp, "]\n");
	}
}

fs_status fs_preset_write_stream(const fs_config *cfg, FILE *fp, fs_error *err)
{
	if (cfg->model.attach < 0 || cfg->model.attach >= cfg->model.n_masses)
		return fs_error_set(err, FS_ERR_INPUT, "save: the model has no attach mass");
	fprintf(fp, "# written by flightstand; the model is inline\nname: ");
	yaml_str(fp, cfg->name[0] ? cfg->name : "flightstand preset");
	fputc('\n', fp);
	save_model(fp, cfg);
	save_rest(fp, cfg);
	save_uncertainty(fp, &cfg->uncertainty);
	return FS_OK;
}

/* ------------------------------------------- the comments a save keeps */

/* A save writes the whole preset afresh (fs_preset_write_stream), then
 * puts back the comments of the file the configuration came from: each
 * comment belongs to the key of the line it is on (inline) or of the line
 * under it (whole lines), by the key's dotted path ("thrust.peak",
 * "checks[0]"), and goes back beside the line of that path, or of its
 * nearest ancestor when the save writes the key inside a flow mapping.
 * The model file's comments come back under model (inline in the save).
 * The paths come from the indentation of block YAML, the way presets are
 * written: block scalars (| >) are skipped, flow collections are one
 * line. */

#define KEEP_DEPTH 32

typedef struct {
	char path[FS_PATH_MAX];
	char *before;   /* whole comment lines above the key ("# ...\n"), or NULL */
	char *inl;      /* the comment on the key's line, or NULL */
	bool used;
} kept_comment;

typedef struct {
	kept_comment *c;
	size_t n, cap;
	char *head, *tail; /* comment lines before the first key / after the last */
} kept_comments;

typedef struct {
	struct { int indent, items; bool item; char name[64]; } s[KEEP_DEPTH];
	int depth, root_items;
	int scalar_indent; /* >= 0: inside a block scalar of a key at this indent */
} yaml_paths;

/* Appends text (n bytes) and a newline to *buf; false when out of memory. */
static bool cat_line(char **buf, const char *text, size_t n)
{
	size_t have = *buf ? strlen(*buf) : 0;
	char *g = realloc(*buf, have + n + 2);
	if (!g)
		return false;
	memcpy(g + have, text, n);
	g[have + n] = '\n', g[have + n + 1] = '\0';
	*buf = g;
	return true;
}

/* Where the comment of line s starts (a '#' at the start or after a blank,
 * outside quotes), or NULL. */
static const char *comment_start(const char *s)
{
	char q = 0;
	for (const char *p = s; *p; p++) {
		if (q) {
			if (*p == q)
				q = 0;
		} else if (*p == '"' || *p == '\'') {
			q = *p;
		} else if (*p == '#' && (p == s || p[-1] == ' ' || p[-1] == '\t')) {
			return p;
		}
	}
	return NULL;
}

/* The key of "key: ..." or "key:" into key (n bytes); false when s is not
 * a key line. */
static bool line_key(const char *s, char *key, size_t n)
{
	size_t k = 0;
	while (s[k] && (isalnum((unsigned char)s[k]) || strchr("_-.", s[k])))
		k++;
	if (k == 0 || s[k] != ':' || (s[k + 1] && s[k + 1] != ' ' && s[k + 1] != '\n'))
		return false;
	snprintf(key, n, "%.*s", (int)k, s);
	return true;
}

static void path_push(yaml_paths *y, int indent, bool item, const char *name)
{
	if (y->depth >= KEEP_DEPTH)
		return;
	y->s[y->depth].indent = indent;
	y->s[y->depth].items = 0;
	y->s[y->depth].item = item;
	snprintf(y->s[y->depth].name, sizeof y->s[0].name, "%s", name);
	y->depth++;
}

/* Whether the value after a key's colon opens a block scalar (| or >). */
static bool opens_scalar(const char *v)
{
	while (*v == ' ')
		v++;
	return (*v == '|' || *v == '>') && (!v[1] || strchr("-+0123456789 ", v[1]));
}

/* The dotted path of content line s (its comment cut off) into path;
 * false for a line with no key of its own (blank, a block scalar's text). */
static bool line_path(yaml_paths *y, const char *s, char *path, size_t n)
{
	int ind = 0;
	while (s[ind] == ' ')
		ind++;
	const char *c = s + ind;
	if (!*c)
		return false;
	if (y->scalar_indent >= 0 && ind > y->scalar_indent)
		return false;
	y->scalar_indent = -1;
	char key[64];
	const char *value = NULL;
	if (c[0] == '-' && (c[1] == ' ' || !c[1])) {
		while (y->depth && (y->s[y->depth - 1].indent > ind ||
				    (y->s[y->depth - 1].indent == ind && y->s[y->depth - 1].item)))
			y->depth--;
		int *items = y->depth ? &y->s[y->depth - 1].items : &y->root_items;
		char name[24];
		snprintf(name, sizeof name, "[%d]", (*items)++);
		path_push(y, ind, true, name);
		const char *r = c + 1;
		while (*r == ' ')
			r++;
		if (line_key(r, key, sizeof key)) {
			path_push(y, (int)(r - s), false, key);
			value = strchr(r, ':') + 1;
		}
	} else if (line_key(c, key, sizeof key)) {
		while (y->depth && y->s[y->depth - 1].indent >= ind)
			y->depth--;
		path_push(y, ind, false, key);
		value = strchr(c, ':') + 1;
	} else {
		return false; /* a plain scalar's continuation */
	}
	if (value && opens_scalar(value))
		y->scalar_indent = ind;
	size_t len = 0;
	path[0] = '\0';
	for (int i = 0; i < y->depth && len < n; i++)
		len += (size_t)snprintf(path + len, n - len, "%s%s",
					i && !y->s[i].item ? "." : "", y->s[i].name);
	return true;
}

static void kept_clear(kept_comments *k)
{
	for (size_t i = 0; i < k->n; i++)
		free(k->c[i].before), free(k->c[i].inl);
	free(k->c), free(k->head), free(k->tail);
	memset(k, 0, sizeof *k);
}

/* Adds the comment of path; takes before and inl (malloc'ed or NULL). */
static bool kept_add(kept_comments *k, const char *path, char *before, char *inl)
{
	if (k->n == k->cap) {
		size_t cap = k->cap ? 2 * k->cap : 64;
		kept_comment *g = realloc(k->c, cap * sizeof *g);
		if (!g) {
			free(before), free(inl);
			return false;
		}
		k->c = g, k->cap = cap;
	}
	kept_comment *e = &k->c[k->n++];
	*e = (kept_comment){.before = before, .inl = inl};
	snprintf(e->path, sizeof e->path, "%s", path);
	return true;
}

/* Whether line (its indentation ind) is the text of the block scalar open
 * in y: more indented than its key, or blank. */
static bool scalar_text(const yaml_paths *y, const char *line)
{
	int ind = 0;
	while (line[ind] == ' ')
		ind++;
	return y->scalar_indent >= 0 && (!line[ind] || ind > y->scalar_indent);
}

/* The comments of text (a YAML file) added to k, their paths under prefix
 * ("" or "model"); for prefix "" the comments above the first key are the
 * head and those after the last the tail, for "model" both go above the
 * model's line.  False when out of memory. */
static bool kept_read(kept_comments *k, const char *text, const char *prefix)
{
	yaml_paths y = {.scalar_indent = -1};
	char *pending = NULL, *opening = NULL, line[4096], body[4096], path[FS_PATH_MAX];
	bool any = false, ok = true;
	for (const char *p = text; ok && *p;) {
		size_t n = strcspn(p, "\n");
		snprintf(line, sizeof line, "%.*s", (int)(n < sizeof line ? n : sizeof line - 1), p);
		p += n + (p[n] == '\n');
		if (scalar_text(&y, line))
			continue;
		const char *cs = comment_start(line);
		snprintf(body, sizeof body, "%.*s", cs ? (int)(cs - line) : (int)strlen(line), line);
		size_t bl = strlen(body);
		while (bl && body[bl - 1] == ' ')
			body[--bl] = '\0';
		if (!body[strspn(body, " ")]) { /* a comment line, or blank */
			if (cs)
				ok = cat_line(&pending, cs, strlen(cs));
			continue;
		}
		if (!line_path(&y, body, path, sizeof path - 8))
			continue; /* a plain scalar's next line */
		if (!any) /* the comments above the first key */
			opening = pending, pending = NULL;
		any = true;
		if (!pending && !cs)
			continue;
		char full[FS_PATH_MAX];
		snprintf(full, sizeof full, "%s%s%.*s", prefix, *prefix && path[0] != '[' ? "." : "",
			 (int)(sizeof full - strlen(prefix) - 2), path);
		ok = kept_add(k, full, pending, cs ? strdup(cs) : NULL);
		pending = NULL;
	}
	if (!*prefix) {
		k->head = opening, k->tail = pending;
		return ok;
	}
	/* a model file's opening and closing comments: above the model */
	if (opening && pending)
		ok = cat_line(&opening, pending, strlen(pending) - 1), free(pending), pending = NULL;
	char *above = opening ? opening : pending;
	return above ? kept_add(k, prefix, above, NULL) && ok : ok;
}

/* Appends n bytes of s to *out (length *len); false when out of memory. */
static bool put(char **out, size_t *len, size_t *cap, const char *s, size_t n)
{
	if (*len + n + 1 > *cap) {
		size_t c = 2 * (*cap + n) + 256;
		char *g = realloc(*out, c);
		if (!g)
			return false;
		*out = g, *cap = c;
	}
	memcpy(*out + *len, s, n);
	*len += n;
	(*out)[*len] = '\0';
	return true;
}

/* Comment lines (each "# ...\n") indented by ind blanks onto *out. */
static bool put_comments(char **out, size_t *len, size_t *cap, const char *lines, int ind)
{
	for (const char *p = lines; p && *p;) {
		size_t n = strcspn(p, "\n");
		for (int i = 0; i < ind; i++)
			if (!put(out, len, cap, " ", 1))
				return false;
		if (!put(out, len, cap, p, n) || !put(out, len, cap, "\n", 1))
			return false;
		p += n + (p[n] == '\n');
	}
	return true;
}

/* The dotted paths of text's lines, one malloc'ed string each (NULL for a
 * line without a key); *n lines.  NULL when out of memory. */
static char **text_paths(const char *text, size_t *n)
{
	size_t lines = 1;
	for (const char *p = text; *p; p++)
		lines += *p == '\n';
	char **paths = calloc(lines, sizeof *paths);
	if (!paths)
		return NULL;
	yaml_paths y = {.scalar_indent = -1};
	char line[4096], path[FS_PATH_MAX];
	size_t i = 0;
	for (const char *p = text; *p && i < lines; i++) {
		size_t len = strcspn(p, "\n");
		snprintf(line, sizeof line, "%.*s", (int)(len < sizeof line ? len : sizeof line - 1), p);
		p += len + (p[len] == '\n');
		if (scalar_text(&y, line))
			continue;
		const char *cs = comment_start(line);
		if (cs)
			line[cs - line] = '\0';
		if (line_path(&y, line, path, sizeof path))
			paths[i] = strdup(path);
	}
	*n = i;
	return paths;
}

/* Points every comment whose key the save does not write as a line at its
 * nearest ancestor that it does (an inline comment becomes a whole line
 * above it), or at the tail. */
static bool kept_adopt(kept_comments *k, char *const *paths, size_t n)
{
	for (size_t i = 0; i < k->n; i++) {
		kept_comment *e = &k->c[i];
		char p[FS_PATH_MAX];
		snprintf(p, sizeof p, "%s", e->path);
		bool found = false;
		while (!found && p[0]) {
			for (size_t j = 0; j < n && !found; j++)
				found = paths[j] && !strcmp(paths[j], p);
			if (found)
				break;
			char *dot = strrchr(p, '.'), *br = strrchr(p, '[');
			char *cut = dot > br ? dot : br;
			if (!cut)
				p[0] = '\0';
			else
				*cut = '\0';
		}
		if (found && !strcmp(p, e->path))
			continue;
		if (e->inl) { /* a whole line now, above the ancestor */
			if (!cat_line(&e->before, e->inl, strlen(e->inl)))
				return false;
			free(e->inl), e->inl = NULL;
		}
		if (found) {
			snprintf(e->path, sizeof e->path, "%s", p);
		} else {
			if (e->before && !cat_line(&k->tail, e->before, strlen(e->before) - 1))
				return false;
			free(e->before), e->before = NULL;
		}
	}
	return true;
}

/* text (a save) with k's comments put back; malloc'ed, NULL when out of
 * memory.  The save's own opening line stays unless the kept head already
 * has it (a file written by a save before). */
static char *kept_merge(kept_comments *k, const char *text)
{
	size_t n;
	char **paths = text_paths(text, &n);
	if (!paths || !kept_adopt(k, paths, n)) {
		for (size_t i = 0; paths && i < n; i++)
			free(paths[i]);
		free(paths);
		return NULL;
	}
	char *out = NULL;
	size_t len = 0, cap = 0;
	bool ok = put(&out, &len, &cap, "", 0);
	const char *p = text;
	size_t i = 0;
	if (*p == '#') { /* the save's opening line */
		size_t l = strcspn(p, "\n");
		bool have = false;
		for (const char *h = k->head; h && *h && !have; h += strcspn(h, "\n") + 1)
			have = !strncmp(h, p, l) && (h[l] == '\n' || !h[l]);
		if (!have)
			ok = ok && put(&out, &len, &cap, p, l + 1);
		p += l + (p[l] == '\n'), i++;
	}
	ok = ok && put_comments(&out, &len, &cap, k->head, 0);
	for (; ok && *p; i++) {
		size_t l = strcspn(p, "\n");
		int ind = (int)strspn(p, " ");
		for (size_t c = 0; ok && i < n && paths[i] && c < k->n; c++) {
			kept_comment *e = &k->c[c];
			if (!e->used && !strcmp(e->path, paths[i]) && e->before) {
				ok = put_comments(&out, &len, &cap, e->before, ind);
			}
		}
		ok = ok && put(&out, &len, &cap, p, l);
		for (size_t c = 0; ok && i < n && paths[i] && c < k->n; c++) {
			kept_comment *e = &k->c[c];
			if (!e->used && !strcmp(e->path, paths[i])) {
				if (e->inl)
					ok = put(&out, &len, &cap, "  ", 2) &&
					     put(&out, &len, &cap, e->inl, strlen(e->inl));
				e->used = true;
			}
		}
		ok = ok && put(&out, &len, &cap, "\n", 1);
		p += l + (p[l] == '\n');
	}
	ok = ok && put_comments(&out, &len, &cap, k->tail, 0);
	for (size_t j = 0; j < n; j++)
		free(paths[j]);
	free(paths);
	if (!ok)
		free(out);
	return ok ? out : NULL;
}

/* The comments of the files cfg came from (its preset, and its model file
 * when the model was not inline) into k; a file that cannot be read has
 * none.  False when out of memory. */
static bool kept_of_config(const fs_config *cfg, kept_comments *k)
{
	const char *files[2] = {cfg->path, cfg->model_path};
	const char *prefix[2] = {"", "model"};
	for (int i = 0; i < 2; i++) {
		char *text;
		size_t len;
		fs_error ignored;
		if (!files[i][0] || fs_text_load(files[i], FS_PRESET_FILE_MAX, &text, &len, &ignored))
			continue;
		bool ok = kept_read(k, text, prefix[i]);
		free(text);
		if (!ok)
			return false;
	}
	return true;
}

fs_status fs_preset_save(const fs_config *cfg, const char *path, fs_error *err)
{
	if (cfg->model.attach < 0 || cfg->model.attach >= cfg->model.n_masses)
		return fs_error_set(err, FS_ERR_INPUT, "save: the model has no attach mass");
	/* the text in memory first: the comments of the files the
	 * configuration came from go back in before it is written (path may
	 * be that file) */
	char *text = NULL, *merged = NULL;
	size_t tlen = 0;
	FILE *mem = open_memstream(&text, &tlen);
	if (!mem)
		return fs_error_set(err, FS_ERR_NOMEM, "save: out of memory");
	fs_status st = fs_preset_write_stream(cfg, mem, err);
	if (fclose(mem) && !st)
		st = fs_error_set(err, FS_ERR_NOMEM, "save: out of memory");
	kept_comments k = {0};
	if (!st && !(kept_of_config(cfg, &k) && (merged = kept_merge(&k, text))))
		st = fs_error_set(err, FS_ERR_NOMEM, "save: out of memory");
	kept_clear(&k);
	free(text);
	if (st) {
		free(merged);
		return st;
	}
	fs_safefile *sf;
	st = fs_safefile_open(path, FS_SAFEFILE_REPLACE, &sf, err);
	if (st) {
		free(merged);
		return st;
	}
	FILE *fp = fs_safefile_stream(sf);
	fputs(merged, fp);
	free(merged);
	/* keep the old file as path~, then temp file, checked writes, fsync,
	 * rename: a failed save loses nothing and a mistaken one can be undone */
	st = keep_previous(path, err);
	if (st) {
		fs_safefile_abort(&sf);
		return st;
	}
	return fs_safefile_commit(&sf, err);
}
