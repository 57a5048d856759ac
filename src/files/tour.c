/*
 * tour.c - the tour file (tour.h): a YAML mapping with `title` and
 * `steps`, a sequence of mappings, read with libfyaml; every error names
 * the file, line and column, the key and what would be right.
 */
#include <libfyaml.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/textfile.h"
#include "files/tour.h"
#include "files/yamlpos.h"

typedef struct {
	const char *path;
	fs_error *err;
} tctx;

static fs_status terr(const tctx *c, struct fy_node *at, const char *field,
		      const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 4, 5)))
#endif
	;

static fs_status terr(const tctx *c, struct fy_node *at, const char *field,
		      const char *fmt, ...)
{
	char what[400];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(what, sizeof what, fmt, ap);
	va_end(ap);
	int line, col;
	fs_yaml_node_pos(at, &line, &col);
	if (line < 1)
		line = col = 1;
	return fs_error_at(c->err, FS_ERR_INPUT, field, line, col, "%s:%d:%d: %s: %s",
			   c->path, line, col, field, what);
}

/* The scalar text of n into buf (n bytes); an error naming field when it
 * is not a scalar, is empty or does not fit. */
static fs_status scalar(const tctx *c, struct fy_node *n, const char *field,
			char *buf, size_t cap)
{
	if (!n || fy_node_get_type(n) != FYNT_SCALAR)
		return terr(c, n, field, "expected a text");
	size_t len;
	const char *s = fy_node_get_scalar(n, &len);
	if (!s || !len)
		return terr(c, n, field, "expected a text, not an empty value");
	if (len >= cap)
		return terr(c, n, field, "too long (%zu bytes; at most %zu)", len, cap - 1);
	memcpy(buf, s, len);
	buf[len] = '\0';
	return FS_OK;
}

static const char *const step_keys[] = {"figure", "title", "caption", "preset",
					"set", "screen", "keys", "look", "cli", NULL};

static bool is_file(const char *p)
{
	struct stat sb;
	return stat(p, &sb) == 0 && S_ISREG(sb.st_mode);
}

static fs_status read_sets(const tctx *c, struct fy_node *v, const char *where,
			   fs_tour_step *s)
{
	char field[64];
	snprintf(field, sizeof field, "%s.set", where);
	if (fy_node_get_type(v) != FYNT_SEQUENCE)
		return terr(c, v, field, "expected a list of PATH=VALUE");
	void *it = NULL;
	struct fy_node *e;
	while ((e = fy_node_sequence_iterate(v, &it))) {
		if (s->n_sets == FS_TOUR_MAX_SETS)
			return terr(c, e, field, "at most %d overrides", FS_TOUR_MAX_SETS);
		char *dst = s->sets[s->n_sets];
		fs_status st = scalar(c, e, field, dst, sizeof s->sets[0]);
		if (st)
			return st;
		if (!strchr(dst, '=') || dst[0] == '=')
			return terr(c, e, field, "'%s': expected PATH=VALUE, "
				    "e.g. reference.e=1.002", dst);
		int col;
		fs_yaml_node_pos(e, &s->set_line[s->n_sets], &col);
		s->n_sets++;
	}
	return FS_OK;
}

static fs_status read_step(const tctx *c, struct fy_node *m, int i,
			   const char *dir, const char *const *screens,
			   fs_tour_step *s)
{
	char where[32], field[64];
	snprintf(where, sizeof where, "steps[%d]", i + 1);
	fs_yaml_node_pos(m, &s->line, &s->col);
	if (fy_node_get_type(m) != FYNT_MAPPING)
		return terr(c, m, where, "expected a mapping (figure:, title:, preset:, ...)");
	void *it = NULL;
	struct fy_node_pair *p;
	while ((p = fy_node_mapping_iterate(m, &it))) {
		struct fy_node *k = fy_node_pair_key(p);
		const char *ks = fy_node_get_scalar0(k);
		bool known = false;
		for (int j = 0; ks && step_keys[j]; j++)
			known |= !strcmp(ks, step_keys[j]);
		if (!known) {
			snprintf(field, sizeof field, "%s.%s", where, ks ? ks : "?");
			return terr(c, k, field, "unknown key (one of figure, title, caption, "
				    "preset, set, screen, keys, look, cli)");
		}
	}
	static const struct {
		const char *key;
		size_t off, cap;
		bool required;
	} texts[] = {
		{"figure", offsetof(fs_tour_step, figure), sizeof ((fs_tour_step *)0)->figure, true},
		{"title", offsetof(fs_tour_step, title), sizeof ((fs_tour_step *)0)->title, true},
		{"caption", offsetof(fs_tour_step, caption), sizeof ((fs_tour_step *)0)->caption, false},
		{"preset", offsetof(fs_tour_step, preset_as_written), FS_PATH_MAX, true},
		{"screen", offsetof(fs_tour_step, screen), sizeof ((fs_tour_step *)0)->screen, true},
		{"keys", offsetof(fs_tour_step, keys), sizeof ((fs_tour_step *)0)->keys, true},
		{"look", offsetof(fs_tour_step, look), sizeof ((fs_tour_step *)0)->look, true},
		{"cli", offsetof(fs_tour_step, cli), sizeof ((fs_tour_step *)0)->cli, false},
	};
	for (size_t j = 0; j < sizeof texts / sizeof texts[0]; j++) {
		snprintf(field, sizeof field, "%s.%s", where, texts[j].key);
		struct fy_node *v = fy_node_mapping_lookup_by_string(m, texts[j].key, FY_NT);
		if (!v) {
			if (texts[j].required)
				return terr(c, m, field, "missing (every step needs figure, "
					    "title, preset, screen, keys and look)");
			continue;
		}
		fs_status st = scalar(c, v, field, (char *)s + texts[j].off, texts[j].cap);
		if (st)
			return st;
	}
	struct fy_node *v = fy_node_mapping_lookup_by_string(m, "set", FY_NT);
	if (v) {
		fs_status st = read_sets(c, v, where, s);
		if (st)
			return st;
	}
	struct fy_node *pn = fy_node_mapping_lookup_by_string(m, "preset", FY_NT);
	snprintf(field, sizeof field, "%s.preset", where);
	int len = s->preset_as_written[0] == '/'
		  ? snprintf(s->preset, sizeof s->preset, "%s", s->preset_as_written)
		  : snprintf(s->preset, sizeof s->preset, "%s/%s", dir, s->preset_as_written);
	if (len < 0 || (size_t)len >= sizeof s->preset)
		return terr(c, pn, field, "path too long");
	if (!is_file(s->preset))
		return terr(c, pn, field, "'%s': no such preset file (a path relative to "
			    "the tour file)", s->preset);
	if (screens) {
		bool ok = false;
		char list[256] = "";
		for (int j = 0; screens[j]; j++) {
			ok |= !strcmp(screens[j], s->screen);
			size_t l = strlen(list);
			snprintf(list + l, sizeof list - l, "%s%s", j ? ", " : "", screens[j]);
		}
		if (!ok) {
			snprintf(field, sizeof field, "%s.screen", where);
			return terr(c, fy_node_mapping_lookup_by_string(m, "screen", FY_NT),
				    field, "'%s': not a screen (one of %s)", s->screen, list);
		}
	}
	return FS_OK;
}

static fs_status read_root(const tctx *c, struct fy_node *root,
			   const char *const *screens, fs_tour *t)
{
	if (fy_node_get_type(root) != FYNT_MAPPING)
		return terr(c, root, "tour", "expected a mapping with title: and steps:");
	void *it = NULL;
	struct fy_node_pair *p;
	while ((p = fy_node_mapping_iterate(root, &it))) {
		const char *ks = fy_node_get_scalar0(fy_node_pair_key(p));
		if (!ks || (strcmp(ks, "title") && strcmp(ks, "steps")))
			return terr(c, fy_node_pair_key(p), ks ? ks : "?",
				    "unknown key (a tour has title and steps)");
	}
	struct fy_node *tn = fy_node_mapping_lookup_by_string(root, "title", FY_NT);
	if (!tn)
		return terr(c, root, "title", "missing: the tour's name");
	fs_status st = scalar(c, tn, "title", t->title, sizeof t->title);
	if (st)
		return st;
	struct fy_node *sn = fy_node_mapping_lookup_by_string(root, "steps", FY_NT);
	if (!sn || fy_node_get_type(sn) != FYNT_SEQUENCE || !fy_node_sequence_item_count(sn)) {
		/* an empty list has no position of its own: its key's */
		struct fy_node *at = root;
		it = NULL;
		while ((p = fy_node_mapping_iterate(root, &it)))
			if (fy_node_pair_value(p) == sn)
				at = fy_node_pair_key(p);
		return terr(c, at, "steps", "expected a list of at least one step");
	}
	int n = fy_node_sequence_item_count(sn);
	if (n > FS_TOUR_MAX_STEPS)
		return terr(c, sn, "steps", "%d steps; at most %d", n, FS_TOUR_MAX_STEPS);
	t->steps = calloc((size_t)n, sizeof *t->steps);
	if (!t->steps)
		return fs_error_set(c->err, FS_ERR_NOMEM, "%s: out of memory", c->path);
	char dir[FS_PATH_MAX];
	snprintf(dir, sizeof dir, "%s", t->path);
	char *slash = strrchr(dir, '/');
	if (slash)
		*slash = '\0';
	else
		snprintf(dir, sizeof dir, ".");
	it = NULL;
	struct fy_node *e;
	for (int i = 0; (e = fy_node_sequence_iterate(sn, &it)); i++) {
		st = read_step(c, e, i, dir, screens, &t->steps[i]);
		if (st)
			return st;
		t->n = i + 1;
	}
	return FS_OK;
}

fs_status fs_tour_load(const char *path, const char *const *screens,
		       fs_tour *t, fs_error *err)
{
	memset(t, 0, sizeof *t);
	if (!path || !*path)
		return fs_error_set(err, FS_ERR_INPUT, "tour: no file given");
	if ((size_t)snprintf(t->path, sizeof t->path, "%s", path) >= sizeof t->path)
		return fs_error_set(err, FS_ERR_INPUT, "%s: path too long", path);
	char *text;
	size_t len;
	fs_status st = fs_text_load(path, FS_TOUR_FILE_MAX, &text, &len, err);
	if (st)
		return st;
	struct fy_diag_cfg dc;
	fy_diag_cfg_default(&dc);
	dc.fp = NULL;
	dc.colorize = false;
	struct fy_diag *diag = fy_diag_create(&dc);
	if (diag)
		fy_diag_set_collect_errors(diag, true);
	struct fy_parse_cfg pc = {.flags = FYPCF_QUIET, .diag = diag};
	struct fy_document *doc = fy_document_build_from_malloc_string(&pc, text, len);
	tctx c = {path, err};
	if (!doc || !fy_document_root(doc)) {
		void *it = NULL;
		struct fy_diag_error *e = diag ? fy_diag_errors_iterate(diag, &it) : NULL;
		st = e ? fs_error_set(err, FS_ERR_INPUT, "%s:%d:%d: YAML syntax error: %s",
				      path, e->line, e->column, e->msg)
		       : fs_error_set(err, FS_ERR_INPUT, "%s: empty or unreadable YAML "
				      "document", path);
	} else {
		st = read_root(&c, fy_document_root(doc), screens, t);
	}
	fy_document_destroy(doc);
	fy_diag_destroy(diag);
	if (st)
		fs_tour_clear(t);
	return st;
}

void fs_tour_clear(fs_tour *t)
{
	free(t->steps);
	t->steps = NULL;
	t->n = 0;
}
