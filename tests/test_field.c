/*
 * test_field.c - the field table (src/model/field.c) and everything it drives,
 * row by row: every row's member has its type's size; its default is
 * what fs_config_init sets and inside its range; a preset section reads
 * it; --set sets it; a value outside its type or range is refused naming
 * the field (err->field, as data); a save writes it and a load reads it
 * back; completion and docs/presets.md's tables list it.  A row added to
 * the table is covered with no edit here (docs/hacking.md, "Adding a
 * preset field"; tests/field_recipe.sh adds one and runs this).
 */
#define _XOPEN_SOURCE 700 /* realpath */
#include <limits.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "model/field.h"
#include "model/preset.h"
#include "test-config.h"

#define CH7 FS_PRESETS_DIR "/kroeger-ch7.yaml"
#define CH7_MODEL FS_MODELS_DIR "/kroeger-ch7.yaml"

static const char *const preset_sections[] = {
	"thrust", "stabilizer", "reference", "actuator", "sensors", "run", "live",
	"stability", "intended", NULL};

static bool in_preset(const fs_field *f)
{
	size_t sl = strcspn(f->path, ".");
	if (f->item != FS_FIELD_SCALAR || strchr(f->path + sl + 1, '.'))
		return false;
	for (int i = 0; preset_sections[i]; i++)
		if (strlen(preset_sections[i]) == sl &&
		    !strncmp(preset_sections[i], f->path, sl))
			return true;
	return false;
}

/* A range's finite ends as the table writes them ("(0, 1)", "> -1"). */
static void ends(const char *r, double *lo, double *hi, bool *lo_c, bool *hi_c)
{
	*lo = -INFINITY, *hi = INFINITY, *lo_c = *hi_c = false;
	if (!r)
		return;
	char *e;
	if (r[0] == '(' || r[0] == '[') {
		*lo_c = r[0] == '[';
		*lo = strtod(r + 1, &e);
		*hi = strtod(e + 1, &e);
		*hi_c = *e == ']';
	} else if (r[0] == '>') {
		*lo_c = r[1] == '=';
		*lo = strtod(r + 1 + *lo_c, NULL);
	} else {
		*hi_c = r[1] == '=';
		*hi = strtod(r + 1 + *hi_c, NULL);
	}
}

/* A valid value of row f unlike its default, as text a file would hold. */
static void other_value(const fs_field *f, char *buf, size_t n)
{
	double lo, hi, v = f->def;
	bool lc, hc;
	ends(f->range, &lo, &hi, &lc, &hc);
	switch (f->type) {
	case FS_FIELD_NUM:
	case FS_FIELD_POS:
	case FS_FIELD_NONNEG:
		v = isfinite(lo) && isfinite(hi) ? lo + 0.37 * (hi - lo)
		    : v > 0 ? 1.5 * v : 0.75;
		if (isfinite(hi) && v >= hi)
			v = 0.5 * hi;
		snprintf(buf, n, "%.17g", v);
		return;
	case FS_FIELD_LONG:
	case FS_FIELD_INT:
		snprintf(buf, n, "%ld", (long)v + 1 < hi ? (long)v + 1 : (long)v - 1);
		return;
	case FS_FIELD_BOOL:
		snprintf(buf, n, "%s", f->def ? "false" : "true");
		return;
	case FS_FIELD_ENUM: {
		int k = 0;
		while (f->names[k])
			k++;
		snprintf(buf, n, "%s", f->names[((int)f->def + 1) % k]);
		return;
	}
	case FS_FIELD_MASS:
		snprintf(buf, n, "M3");
		return;
	case FS_FIELD_STR:
		snprintf(buf, n, "probe");
		return;
	case FS_FIELD_PATH:
		snprintf(buf, n, "%s", CH7_MODEL);
		return;
	}
}

/* A value row f refuses: outside its range, else outside its type. */
static void bad_value(const fs_field *f, char *buf, size_t n)
{
	double lo, hi;
	bool lc, hc;
	ends(f->range, &lo, &hi, &lc, &hc);
	if (isfinite(hi))
		snprintf(buf, n, "%.17g", hc ? hi + fmax(1, fabs(hi)) : hi);
	else if (isfinite(lo))
		snprintf(buf, n, "%.17g", lc ? lo - fmax(1, fabs(lo)) : lo);
	else if (f->type == FS_FIELD_POS || f->type == FS_FIELD_NONNEG ||
		 f->type == FS_FIELD_LONG)
		snprintf(buf, n, "-1");
	else if (f->type == FS_FIELD_INT)
		snprintf(buf, n, "0.5");
	else if (f->type == FS_FIELD_PATH)
		snprintf(buf, n, "/nonexistent/probe");
	else if (f->type == FS_FIELD_STR)
		buf[0] = '\0'; /* a string takes any text short enough */
	else
		snprintf(buf, n, "not-a-value");
}

/* The value of row i of c, as a preset writes it (a path resolved). */
static void value_of(const fs_config *c, int i, char *buf, size_t n)
{
	fs_field_id id = {i, -1};
	char text[FS_PATH_MAX + 8], real[PATH_MAX];
	assert_true(fs_field_value_text(c, id, text, sizeof text, NULL));
	if (fs_field_row(i)->type == FS_FIELD_PATH && realpath(text, real))
		snprintf(buf, n, "%s", real);
	else
		snprintf(buf, n, "%s", text);
}

/* The same number or text, written either way ("0.75" and "0.75000"). */
static void assert_same_value(const fs_field *f, const char *got, const char *want)
{
	if (f->type == FS_FIELD_NUM || f->type == FS_FIELD_POS ||
	    f->type == FS_FIELD_NONNEG || f->type == FS_FIELD_LONG ||
	    f->type == FS_FIELD_INT) {
		if (strtod(got, NULL) != strtod(want, NULL))
			fail_msg("%s: got %s, want %s", f->path, got, want);
		return;
	}
	char real[PATH_MAX];
	if (f->type == FS_FIELD_PATH && realpath(want, real))
		want = real;
	if (strcmp(got, want))
		fail_msg("%s: got '%s', want '%s'", f->path, got, want);
}

static void members_have_their_types_size(void **state)
{
	(void)state;
	assert_true(fs_field_count() > 90);
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		size_t want = 0;
		switch (f->type) {
		case FS_FIELD_NUM: case FS_FIELD_POS: case FS_FIELD_NONNEG:
			want = sizeof(double);
			break;
		case FS_FIELD_LONG: case FS_FIELD_INT:
			want = sizeof(long);
			break;
		case FS_FIELD_BOOL:
			want = sizeof(bool);
			break;
		case FS_FIELD_ENUM: case FS_FIELD_MASS:
			want = sizeof(int);
			break;
		case FS_FIELD_STR: case FS_FIELD_PATH:
			want = f->size > 1 ? f->size : 2;
			break;
		}
		if (f->size != want || f->off + f->size > sizeof(fs_config))
			fail_msg("%s: member of %zu bytes at %zu, want %zu", f->path,
				 f->size, f->off, want);
		if (!f->meaning || strlen(f->meaning) < 8 || strchr(f->meaning, '\n'))
			fail_msg("%s: its meaning is one line of text", f->path);
		assert_true((f->type == FS_FIELD_ENUM) == (f->names != NULL));
		if (f->item == FS_FIELD_SCALAR)
			assert_int_equal(fs_field_find(f->path), i);
	}
}

/* fs_config_init sets every row's default, and the defaults pass
 * fs_field_check; a few the docs state (config.h, Figure 6-7's S_k 1.5,
 * Chapter VII's Omega 20). */
static void defaults_come_from_the_table(void **state)
{
	(void)state;
	static fs_config c;
	fs_error err;
	fs_config_init(&c);
	assert_int_equal(fs_field_check(&c, &err), FS_OK);
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		fs_field_id id = {i, -1};
		double v;
		if (f->item == FS_FIELD_SCALAR && fs_field_get_num(&c, id, &v) &&
		    v != f->def)
			fail_msg("%s: default %g, table %g", f->path, v, f->def);
	}
	assert_true(c.run.rtol == 1e-5 && c.run.atol == 1e-9 && c.run.max_steps == 1000000);
	assert_true(c.stabilizer.sk == 1.5 && c.stabilizer.omega == 20 && c.stabilizer.enabled);
	assert_true(c.live.rate_hz == 20000 && c.live.cpu == -1 && c.live.ring_samples == 131072);
	assert_true(c.model.g == FS_G_IN_PER_S2 && c.model.attach == -1 &&
		    c.stabilizer.attach == -1 && c.stability.hold == 1);
}

/* A new empty file from a mkstemp template (its path stays in tmpl). */
static void temp_file(char *tmpl)
{
	int fd = mkstemp(tmpl);
	assert_true(fd >= 0);
	close(fd);
}

static void write_file(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	fclose(fp);
}

/* Every preset-section row from "section: {key: value}". */
static void every_row_reads_from_its_section(void **state)
{
	(void)state;
	static fs_config c;
	char path[] = "/tmp/fs-field-XXXXXX";
	temp_file(path);
	int n = 0;
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		if (!in_preset(f))
			continue;
		char v[FS_PATH_MAX], text[2 * FS_PATH_MAX], got[PATH_MAX];
		size_t sl = strcspn(f->path, ".");
		const char *key = f->path + sl + 1;
		other_value(f, v, sizeof v);
		/* thrust is required: its other keys beside the row's own */
		bool thrust = !strncmp(f->path, "thrust.", 7);
		int l = snprintf(text, sizeof text, "model: \"%s\"\nthrust: {", CH7_MODEL);
		if (!thrust || strcmp(key, "shape"))
			l += snprintf(text + l, sizeof text - (size_t)l, "shape: step, ");
		if (!thrust || strcmp(key, "peak"))
			l += snprintf(text + l, sizeof text - (size_t)l, "peak: 100, ");
		if (thrust)
			snprintf(text + l, sizeof text - (size_t)l, "%s: \"%s\"}\n", key, v);
		else
			snprintf(text + l - 2, sizeof text - (size_t)l + 2,
				 "}\n%.*s: {%s: \"%s\"}\n", (int)sl, f->path, key, v);
		write_file(path, text);
		fs_error err;
		if (fs_preset_parse(path, &c, &err))
			fail_msg("%s: %s\n%s", f->path, err.msg, text);
		value_of(&c, i, got, sizeof got);
		assert_same_value(f, got, v);
		n++;
	}
	unlink(path);
	print_message("%d rows read from their sections\n", n);
	assert_true(n >= 80);
}

/* --set, then a save and a load give the value back; a refused value
 * names the field as data (err.field) and in the message. */
static void every_row_sets_saves_and_refuses(void **state)
{
	(void)state;
	static fs_config base, c, back;
	fs_error err;
	assert_int_equal(fs_preset_parse(CH7, &base, &err), FS_OK);
	char out[] = "/tmp/fs-field-save-XXXXXX";
	temp_file(out);
	int saved = 0;
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		if (f->item != FS_FIELD_SCALAR)
			continue;
		char v[FS_PATH_MAX], as[FS_PATH_MAX + 64], got[PATH_MAX];
		other_value(f, v, sizeof v);
		c = base;
		snprintf(as, sizeof as, "%s=%s", f->path, v);
		if (fs_preset_set(&c, as, &err))
			fail_msg("%s: %s", as, err.msg);
		value_of(&c, i, got, sizeof got);
		assert_same_value(f, got, v);
		/* a configuration that finishes (is whole) saves and loads back */
		back = c;
		if (fs_field_is_saved(&c, i) && !fs_preset_finish(&back, &err)) {
			if (fs_preset_save(&back, out, &err) || fs_preset_parse(out, &back, &err))
				fail_msg("%s: %s", as, err.msg);
			value_of(&back, i, got, sizeof got);
			assert_same_value(f, got, v);
			saved++;
		}
		bad_value(f, v, sizeof v);
		if (!v[0])
			continue;
		c = base;
		snprintf(as, sizeof as, "%s=%s", f->path, v);
		fs_error_clear(&err);
		fs_status st = fs_preset_set(&c, as, &err);
		if (!st)
			st = fs_preset_finish(&c, &err);
		if (st != FS_ERR_INPUT || strcmp(err.field, f->path) ||
		    !strstr(err.msg, f->path))
			fail_msg("%s: status %d, field '%s': %s", as, st, err.field, err.msg);
	}
	unlink(out);
	char bak[64];
	snprintf(bak, sizeof bak, "%s~", out);
	unlink(bak);
	print_message("%d rows saved and loaded back\n", saved);
	assert_true(saved >= 70);
}

static bool has_word(const char *list, const char *w)
{
	size_t n = strlen(w);
	for (const char *p = strstr(list, w); p; p = strstr(p + 1, w))
		if ((p == list || p[-1] == ' ') && (p[n] == ' ' || !p[n]))
			return true;
	return false;
}

/* Completion's word list and the docs' tables name every row; an enum
 * offers its names. */
static void every_row_is_listed(void **state)
{
	(void)state;
	char *doc = fs_field_doc_markdown();
	assert_non_null(doc);
	for (int i = 0; i < fs_field_count(); i++) {
		const fs_field *f = fs_field_row(i);
		char cell[128];
		snprintf(cell, sizeof cell, "| `%s` |", f->path);
		if (!strstr(doc, cell))
			fail_msg("docs: no row for %s", f->path);
		if (!has_word(fs_preset_paths(), f->path))
			fail_msg("completion: no %s", f->path);
		if (f->type == FS_FIELD_ENUM)
			assert_ptr_equal(fs_preset_choices(f->path), f->names);
	}
	free(doc);
}

/* The typed setter sets what --set of the value's text sets, marks and
 * messages included; a chained target moves both fields. */
static void typed_set_is_the_set_of_the_text(void **state)
{
	(void)state;
	static fs_config base, a, b;
	fs_error ea, eb;
	assert_int_equal(fs_preset_parse(CH7, &base, &ea), FS_OK);
	static const char *const paths[] = {"reference.e", "thrust.rise=thrust.fall",
		"vehicle.masses.M2.m", "vehicle.links.M4-M5.c", "motor.burn_rate",
		"stabilizer.enabled", "run.max_steps", "thrust.rise"};
	static const double values[] = {0.998, 0.0025, 1.3, 12.5, 0.01, 0, 5000, -1};
	for (int k = 0; k < 8; k++) {
		fs_field_target t;
		char as[128];
		a = base, b = base;
		assert_int_equal(fs_field_target_resolve(&a, paths[k], &t, &ea), FS_OK);
		fs_status sa = fs_field_target_set(&a, &t, values[k], &ea);
		snprintf(as, sizeof as, "%s=%.17g", paths[k], values[k]);
		fs_status sb = fs_preset_set(&b, as, &eb);
		assert_int_equal(sa, sb);
		if (sa)
			assert_string_equal(ea.msg, eb.msg);
		else
			assert_memory_equal(&a, &b, sizeof a);
	}
	fs_field_target t;
	assert_int_equal(fs_field_target_resolve(&base, "reference.q", &t, &ea), FS_ERR_INPUT);
	assert_string_equal(ea.msg, "--set reference.q: unknown field (known: "
			    "reference.e reference.f reference.compensation)");
}

/* An error after parsing is placed by its field (err.field), not by its
 * text: a --set value refused by the range check, and one from the file. */
static void finish_places_errors_by_field(void **state)
{
	(void)state;
	static fs_config c;
	fs_error err;
	assert_int_equal(fs_preset_parse(CH7, &c, &err), FS_OK);
	assert_int_equal(fs_preset_set(&c, "run.rtol=2", &err), FS_OK);
	assert_int_equal(fs_preset_finish(&c, &err), FS_ERR_INPUT);
	assert_string_equal(err.field, "run.rtol");
	assert_string_equal(err.msg, "--set run.rtol=...: must be in (0, 1) (got 2)");
	char path[] = "/tmp/fs-field-mark-XXXXXX";
	temp_file(path);
	char text[512];
	snprintf(text, sizeof text, "model: \"%s\"\nthrust: {shape: step, peak: 1}\n"
		 "live:\n  rate: 1000\n  priority: 120\n", CH7_MODEL);
	write_file(path, text);
	assert_int_equal(fs_preset_load(path, &c, &err), FS_ERR_INPUT);
	assert_string_equal(err.field, "live.priority");
	assert_int_equal(err.line, 5);
	assert_int_equal(err.col, 13);
	char want[256];
	snprintf(want, sizeof want, "%s:5:13: live.priority: must be in [1, 99] (got 120)",
		 path);
	assert_string_equal(err.msg, want);
	unlink(path);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(members_have_their_types_size),
		cmocka_unit_test(defaults_come_from_the_table),
		cmocka_unit_test(every_row_reads_from_its_section),
		cmocka_unit_test(every_row_sets_saves_and_refuses),
		cmocka_unit_test(every_row_is_listed),
		cmocka_unit_test(typed_set_is_the_set_of_the_text),
		cmocka_unit_test(finish_places_errors_by_field),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
