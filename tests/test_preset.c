/*
 * test_preset.c - unit tests of src/model/preset.c: every bad-input class of
 * tests/preset/ is FS_ERR_INPUT with one line "file:line:col: field: ...",
 * every shipped preset loads with the Chapter VII / Appendix B numbers,
 * --set overrides by dotted path work and reject bad paths and values, and
 * truncated or byte-mutated presets never crash the loader.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "test-config.h"
#include "model/preset.h"
#include "test-util.h"

#define FS_PRESET_TEST_DIR FS_SOURCE_ROOT "/tests/preset"

/* ---- helpers ------------------------------------------------------------ */

static const char *fixture(const char *name)
{
	return fs_test_path(FS_PRESET_TEST_DIR, name);
}

static const char *preset(const char *name)
{
	return fs_test_path(FS_PRESETS_DIR, name);
}


#define assert_contains(haystack, needle)                                     \
	do {                                                                  \
		const char *h_ = (haystack), *n_ = (needle);                  \
		if (!strstr(h_, n_)) {                                        \
			print_error("'%s' does not contain '%s'\n", h_, n_);  \
			fail();                                               \
		}                                                             \
	} while (0)

static fs_config *new_config(void)
{
	fs_config *c = calloc(1, sizeof *c);
	assert_non_null(c);
	return c;
}

static void assert_one_line(const fs_error *err)
{
	assert_true(err->msg[0] != '\0');
	if (strchr(err->msg, '\n') || strchr(err->msg, '\r')) {
		print_error("message has a line break: '%s'\n", err->msg);
		fail();
	}
}

/*
 * Loads fixture `name` and requires FS_ERR_INPUT with a one-line message
 * that starts with `file` (the fixture itself when NULL) followed by
 * ":LINE:COL: " (col_lo <= COL <= col_hi; col_lo = 0: ":LINE: " only, as
 * for CSV tables; line = 0: any position or none) and contains every
 * needle of the NULL-terminated list.
 */
static void expect_bad_in(const char *name, const char *file, int line,
			  int col_lo, int col_hi, const char *const *needles)
{
	const char *path = fixture(name);
	const char *where = file ? file : path;
	static fs_config cfg_; /* static: a failing check does not leak it */
	fs_config *cfg = &cfg_;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_preset_load(path, cfg, &err);
	if (st != FS_ERR_INPUT) {
		print_error("%s: status %d (%s), expected FS_ERR_INPUT; msg '%s'\n",
			    name, st, fs_strerror(st), err.msg);
		fail();
	}
	assert_int_equal(err.status, FS_ERR_INPUT);
	assert_one_line(&err);
	size_t wl = strlen(where);
	if (strncmp(err.msg, where, wl) != 0 || err.msg[wl] != ':') {
		print_error("'%s' does not start with '%s:'\n", err.msg, where);
		fail();
	}
	if (line > 0) {
		int l = 0, c = 0, n = 0;
		const char *rest = err.msg + wl;
		if (col_lo > 0) {
			if (sscanf(rest, ":%d:%d: %n", &l, &c, &n) != 2 || n == 0) {
				print_error("'%s': no :LINE:COL: after the file\n", err.msg);
				fail();
			}
			if (l != line || c < col_lo || c > col_hi) {
				print_error("'%s': at %d:%d, expected %d:%d..%d\n",
					    err.msg, l, c, line, col_lo, col_hi);
				fail();
			}
		} else {
			if (sscanf(rest, ":%d: %n", &l, &n) != 1 || n == 0 || l != line) {
				print_error("'%s': expected :%d: after the file\n",
					    err.msg, line);
				fail();
			}
		}
	}
	for (int i = 0; needles && needles[i]; i++)
		assert_contains(err.msg, needles[i]);
}

#define NEEDLES(...) ((const char *const[]){__VA_ARGS__, NULL})

/* A bad fixture reported in itself at LINE:COL. */
#define BAD_AT(fn, name, line, col, ...)                                      \
	static void fn(void **state)                                          \
	{                                                                     \
		(void)state;                                                  \
		expect_bad_in(name, NULL, line, col, col, NEEDLES(__VA_ARGS__)); \
	}

/* ---- bad fixtures: one per input class ---------------------------------- */

BAD_AT(unknown_top_level_key_is_reported_at_its_key, "unknown-key-top.yaml",
       4, 1, "colour", "unknown key", "thrust")
BAD_AT(unknown_thrust_key_names_thrust_dot_key, "unknown-key-thrust.yaml",
       6, 3, "thrust.peek", "unknown key", "peak")
BAD_AT(unknown_mass_item_key_names_the_item_and_key, "unknown-key-mass.yaml",
       7, 25, "vehicle.masses[1].mas", "unknown key", "weight")
BAD_AT(missing_thrust_section_is_named, "missing-thrust.yaml",
       2, 1, "missing field 'thrust'")
BAD_AT(missing_model_is_named, "missing-model.yaml",
       2, 1, "missing field 'model'")
BAD_AT(mass_without_m_or_weight_is_reported_at_the_item, "missing-mass-m.yaml",
       6, 10, "vehicle.masses[1]", "'m'", "'weight'")
BAD_AT(link_without_k_names_links_index_dot_k, "missing-link-k.yaml",
       8, 10, "vehicle.links[0].k", "missing field 'k'")
BAD_AT(vehicle_without_attach_names_the_field, "missing-attach.yaml",
       4, 5, "vehicle", "missing field 'attach'")
BAD_AT(thrust_as_a_list_is_a_wrong_type, "wrong-type-thrust-list.yaml",
       3, 10, "thrust", "wrong type", "expected a mapping", "got a list")
BAD_AT(peak_as_a_mapping_is_a_wrong_type, "wrong-type-peak-map.yaml",
       5, 10, "thrust.peak", "wrong type", "got a mapping")
BAD_AT(zero_mass_is_rejected_at_its_value, "mass-zero.yaml",
       5, 23, "vehicle.masses[0].m", "positive finite", "'0'")
BAD_AT(negative_mass_is_rejected_at_its_value, "mass-negative.yaml",
       5, 23, "vehicle.masses[0].m", "positive finite", "'-1.5'")
BAD_AT(infinite_mass_is_rejected_at_its_value, "mass-inf.yaml",
       6, 23, "vehicle.masses[1].m", "finite", "'.inf'")
BAD_AT(nan_mass_is_rejected_at_its_value, "mass-nan.yaml",
       6, 23, "vehicle.masses[1].m", "finite", "'.nan'")
BAD_AT(zero_stiffness_is_rejected_at_its_value, "stiffness-zero.yaml",
       8, 34, "vehicle.links[0].k", "positive finite", "'0'")
BAD_AT(negative_stiffness_is_rejected_at_its_value, "stiffness-negative.yaml",
       8, 34, "vehicle.links[0].k", "positive finite", "'-2.0e5'")
BAD_AT(link_to_unknown_mass_names_the_mass_and_the_choices,
       "link-unknown-mass.yaml", 8, 20, "vehicle.links[0].b",
       "unknown mass 'M9'", "M1, M2, ground")
BAD_AT(stabilizer_on_unknown_mass_names_the_mass_and_the_choices,
       "stabilizer-unknown-mass.yaml", 6, 11, "stabilizer.attach",
       "unknown mass", "M9", "M1, M2, M3, M4, M5")
BAD_AT(unknown_thrust_shape_lists_the_shapes, "unknown-shape.yaml",
       4, 10, "thrust.shape", "square", "step, pulse, trapezoid, table")
BAD_AT(unknown_check_metric_lists_the_metrics, "unknown-metric.yaml",
       5, 14, "checks[0].metric", "unknown metric 'x0_peak'", "x0_pp")
/* libfyaml reports the error at the ':' of "run:" (line 4, column 4); the
 * loader must not shift libfyaml's 1-based position by one more. */
BAD_AT(yaml_syntax_error_is_reported_at_libfyamls_position,
       "syntax-error.yaml", 4, 4, "YAML syntax error")
/* The missing model file is the preset's fault: its 'model' value. */
BAD_AT(missing_model_file_is_reported_at_the_model_value,
       "missing-model-file.yaml", 2, 8, "model", "no-such-model.yaml")

/* A null value has no token of its own: the position is its key's. */
BAD_AT(null_thrust_is_a_wrong_type_reported_at_its_key,
       "wrong-type-thrust-null.yaml", 3, 1, "thrust", "wrong type")

static void missing_table_file_is_input_error_naming_it(void **state)
{
	(void)state;
	/* a bad thrust table is bad input (preset.h), not an I/O failure */
	expect_bad_in("table-missing-file.yaml", NULL, 3, 30, 30,
		      NEEDLES("thrust.file", "no-such-table.csv", "cannot open"));
}

static void duration_as_a_string_is_rejected_at_its_value(void **state)
{
	(void)state;
	/* col 13 is the opening quote, libfyaml marks the content at 14 */
	expect_bad_in("wrong-type-duration.yaml", NULL, 5, 13, 14,
		      NEEDLES("run.duration", "number", "'fast'"));
}

static void nonincreasing_table_time_is_reported_at_the_csv_line(void **state)
{
	(void)state;
	expect_bad_in("table-nonincreasing.yaml", fixture("table-nonincreasing.csv"),
		      4, 0, 0, NEEDLES("0.4", "increase"));
}

static void empty_file_is_rejected_naming_the_file(void **state)
{
	(void)state;
	expect_bad_in("empty.yaml", NULL, 0, 0, 0, NEEDLES("empty"));
}

static void nonexistent_preset_is_input_error_naming_it(void **state)
{
	(void)state;
	expect_bad_in("no-such-preset.yaml", NULL, 0, 0, 0, NEEDLES("cannot open"));
}

/* ---- good presets -------------------------------------------------------- */

static int is_yaml(const char *n)
{
	size_t l = strlen(n);
	return l > 5 && strcmp(n + l - 5, ".yaml") == 0;
}

static void every_shipped_preset_loads(void **state)
{
	(void)state;
	DIR *d = opendir(FS_PRESETS_DIR);
	assert_non_null(d);
	struct dirent *e;
	int n = 0;
	fs_config *cfg = new_config();
	while ((e = readdir(d))) {
		if (!is_yaml(e->d_name))
			continue;
		fs_error err;
		fs_error_clear(&err);
		fs_status st = fs_preset_load(preset(e->d_name), cfg, &err);
		if (st != FS_OK) {
			print_error("%s: %s\n", e->d_name, err.msg);
			fail();
		}
		assert_true(cfg->model.n_masses >= 1);
		assert_true(cfg->name[0] != '\0');
		n++;
	}
	closedir(d);
	free(cfg);
	assert_true(n >= 8);
}

static void inline_model_fixture_loads(void **state)
{
	(void)state;
	fs_config *cfg = new_config();
	fs_error err;
	assert_int_equal(fs_preset_load(fixture("good-inline.yaml"), cfg, &err), FS_OK);
	assert_int_equal(cfg->model.n_masses, 2);
	assert_int_equal(cfg->model.n_links, 1);
	assert_int_equal(cfg->model.attach, 1);
	assert_string_equal(cfg->model_path, "");
	assert_rel(cfg->model.kom, 7.06e5, 1e-12);
	free(cfg);
}

static void ch7_preset_gives_table_7_1_strut_and_analog_link(void **state)
{
	(void)state;
	fs_config *cfg = new_config();
	fs_error err;
	fs_status st = fs_preset_load(preset("kroeger-ch7.yaml"), cfg, &err);
	if (st)
		print_error("%s\n", err.msg);
	assert_int_equal(st, FS_OK);
	const fs_model *m = &cfg->model;
	assert_rel(m->kom, 7.0588e5, 1e-4);
	assert_rel(m->kao, 17.142e5, 1e-4);
	assert_rel(m->cao, 176.3, 1e-3);
	assert_rel(m->kam, 5.0e5, 1e-12);
	assert_rel(m->cam, 15, 1e-12);
	assert_int_equal(m->n_masses, 5);
	assert_int_equal(m->n_links, 4);
	assert_string_equal(m->masses[4].name, "M5");
	assert_int_equal(m->attach, 4);
	assert_rel(m->masses[0].m, 1.554, 1e-12);
	assert_rel(fs_model_vehicle_mass(m), 5.18, 1e-12);
	assert_rel(m->links[3].k, 5.0e5, 1e-12);
	assert_rel(m->motor.m0, 0.518, 1e-12);
	assert_int_equal(m->motor.kind, FS_DEPLETE_ISP);
	assert_rel(m->g, 386.0, 1e-12);
	assert_int_equal(cfg->thrust.shape, FS_THRUST_TRAPEZOID);
	assert_rel(cfg->thrust.peak, 2800, 1e-12);
	assert_rel(cfg->thrust.rise_s, 0.001, 1e-12);
	assert_rel(cfg->thrust.impulse, 2800, 1e-12);
	assert_int_equal(cfg->stabilizer.attach, 1);
	assert_rel(cfg->stabilizer.omega, 20, 1e-12);
	assert_rel(cfg->reference.e, 0.998, 1e-12);
	assert_rel(cfg->reference.f, 1.0, 1e-12);
	assert_int_equal(cfg->run.mode, FS_MODE_STAND);
	assert_rel(cfg->run.duration_s, 3.0, 1e-12);
	assert_rel(cfg->run.output_rate_hz, 10000, 1e-12);
	assert_int_equal(cfg->n_checks, 1);
	assert_string_equal(cfg->checks[0].metric, "x0_pp");
	assert_false(cfg->checks[0].has_min);
	assert_true(cfg->checks[0].has_max);
	assert_rel(cfg->checks[0].max, 0.04, 1e-12);
	assert_int_equal(cfg->checks[0].line, 25);
	assert_non_null(strstr(cfg->model_path, "kroeger-ch7.yaml"));
	free(cfg);
}

static void appb_preset_gives_figure_b8_masses_from_weights(void **state)
{
	(void)state;
	fs_config *cfg = new_config();
	fs_error err;
	fs_status st = fs_preset_load(preset("kroeger-appb-stand.yaml"), cfg, &err);
	if (st)
		print_error("%s\n", err.msg);
	assert_int_equal(st, FS_OK);
	const fs_model *m = &cfg->model;
	assert_int_equal(m->n_masses, 2);
	assert_string_equal(m->masses[0].name, "M1");
	assert_rel(m->masses[0].m, 1800.0 / 386.0, 1e-12);
	assert_rel(m->masses[1].m, 200.0 / 386.0, 1e-12);
	assert_rel(m->motor.m0, 200.0 / 386.0, 1e-12);
	assert_int_equal(m->motor.kind, FS_DEPLETE_NONE);
	assert_int_equal(m->n_links, 1);
	assert_rel(m->links[0].k, 5.0e5, 1e-12);
	assert_rel(m->links[0].c, 15, 1e-12);
	assert_int_equal(m->attach, 1);
	assert_rel(m->kom, 7.06e5, 1e-12);
	assert_rel(m->kao, 17.15e5, 1e-12);
	assert_rel(m->cao, 15, 1e-12);
	/* flight link from eq. 7.7: 1/K_am = 1/K_aO + 1/K_om, about 5.0e5 */
	assert_rel(m->kam, 1.0 / (1.0 / 17.15e5 + 1.0 / 7.06e5), 1e-12);
	assert_rel(m->kam, 5.0e5, 1e-3);
	assert_int_equal(cfg->stabilizer.attach, 0);
	assert_int_equal(cfg->thrust.shape, FS_THRUST_STEP);
	assert_rel(cfg->run.output_rate_hz, 5000, 1e-12);
	assert_int_equal(cfg->n_checks, 0);
	free(cfg);
}

/* ---- fs_preset_set -------------------------------------------------------- */

static fs_config *parsed_ch7(void)
{
	fs_config *cfg = new_config();
	fs_error err;
	assert_int_equal(fs_preset_parse(preset("kroeger-ch7.yaml"), cfg, &err), FS_OK);
	return cfg;
}

static void set_ok(fs_config *cfg, const char *a)
{
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_preset_set(cfg, a, &err);
	if (st)
		print_error("--set %s: %s\n", a, err.msg);
	assert_int_equal(st, FS_OK);
}

static void finish_ok(fs_config *cfg)
{
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_preset_finish(cfg, &err);
	if (st)
		print_error("finish: %s\n", err.msg);
	assert_int_equal(st, FS_OK);
}

static void set_changes_numeric_enum_mass_and_bool_fields(void **state)
{
	(void)state;
	fs_config *cfg = parsed_ch7();
	set_ok(cfg, "reference.e=0.998");
	set_ok(cfg, "reference.f=0.95");
	set_ok(cfg, "thrust.shape=step");
	set_ok(cfg, "stabilizer.attach=M1");
	set_ok(cfg, "run.mode=flight");
	set_ok(cfg, "run.max_steps=500");
	finish_ok(cfg);
	assert_rel(cfg->reference.e, 0.998, 1e-15);
	assert_rel(cfg->reference.f, 0.95, 1e-15);
	assert_int_equal(cfg->thrust.shape, FS_THRUST_STEP);
	assert_int_equal(cfg->stabilizer.attach, 0);
	assert_int_equal(cfg->run.mode, FS_MODE_FLIGHT);
	assert_int_equal(cfg->run.max_steps, 500);
	set_ok(cfg, "stabilizer.enabled=false");
	finish_ok(cfg);
	assert_false(cfg->stabilizer.enabled);
	set_ok(cfg, "stabilizer.enabled=true");
	assert_true(cfg->stabilizer.enabled);
	free(cfg);
}

static void set_changes_vehicle_mass_and_link_by_name(void **state)
{
	(void)state;
	fs_config *cfg = parsed_ch7();
	set_ok(cfg, "vehicle.masses.M1.m=2.0");
	set_ok(cfg, "vehicle.links.M1-M2.k=1e5");
	set_ok(cfg, "vehicle.links.M3-M2.c=20"); /* either order of the masses */
	finish_ok(cfg);
	assert_rel(cfg->model.masses[0].m, 2.0, 1e-15);
	assert_rel(cfg->model.links[0].k, 1e5, 1e-15);
	assert_rel(cfg->model.links[1].c, 20, 1e-15);
	free(cfg);
}

static void set_motor_link_is_rederived_by_finish(void **state)
{
	(void)state;
	fs_config *cfg = parsed_ch7();
	set_ok(cfg, "motor.link.k=4e5");
	finish_ok(cfg);
	assert_rel(cfg->model.kam, 4e5, 1e-15);
	assert_rel(cfg->model.kao, 1.0 / (1.0 / 4e5 - 1.0 / cfg->model.kom), 1e-12);
	free(cfg);
}

static void set_rejects(fs_config *cfg, const char *a, const char *needle)
{
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_preset_set(cfg, a, &err);
	if (st != FS_ERR_INPUT) {
		print_error("--set %s: status %d, expected FS_ERR_INPUT\n", a, st);
		fail();
	}
	assert_one_line(&err);
	assert_contains(err.msg, needle);
}

static void set_rejects_unknown_paths_bad_values_and_names(void **state)
{
	(void)state;
	fs_config *cfg = parsed_ch7();
	fs_config before = *cfg;
	set_rejects(cfg, "bogus.path=1", "bogus.path");
	set_rejects(cfg, "bogus.path=1", "unknown field");
	set_rejects(cfg, "reference=1", "reference");
	set_rejects(cfg, "reference.e=abc", "reference.e");
	set_rejects(cfg, "reference.e=", "reference.e");
	set_rejects(cfg, "reference.e=1.0x", "reference.e");
	set_rejects(cfg, "reference.e=nan", "reference.e");
	set_rejects(cfg, "thrust.peak=inf", "thrust.peak");
	set_rejects(cfg, "thrust.peak=-5", "thrust.peak");
	set_rejects(cfg, "run.duration=0", "run.duration");
	set_rejects(cfg, "run.max_steps=2.5", "run.max_steps");
	set_rejects(cfg, "thrust.shape=square", "thrust.shape");
	set_rejects(cfg, "run.mode=orbit", "run.mode");
	set_rejects(cfg, "stabilizer.enabled=maybe", "stabilizer.enabled");
	set_rejects(cfg, "stabilizer.attach=M9", "stabilizer.attach");
	set_rejects(cfg, "stabilizer.attach=M9", "M9");
	set_rejects(cfg, "vehicle.masses.M9.m=2", "vehicle.masses.M9.m");
	set_rejects(cfg, "vehicle.masses.M9.m=2", "unknown mass 'M9'");
	set_rejects(cfg, "vehicle.masses.M1.m=0", "vehicle.masses.M1.m");
	set_rejects(cfg, "vehicle.masses.M1.m=-1", "vehicle.masses.M1.m");
	set_rejects(cfg, "vehicle.links.M1-M5.k=1e5", "vehicle.links.M1-M5.k");
	set_rejects(cfg, "vehicle.links.M1-M9.k=1e5", "vehicle.links.M1-M9.k");
	set_rejects(cfg, "vehicle.links.M1-M2.k=0", "vehicle.links.M1-M2.k");
	set_rejects(cfg, "vehicle.links.M1-M2.c=-1", "vehicle.links.M1-M2.c");
	set_rejects(cfg, "reference.e", "reference.e");       /* no '=' */
	set_rejects(cfg, "reference.e", "PATH=VALUE");
	set_rejects(cfg, "=0.998", "PATH=VALUE");
	set_rejects(cfg, "", "PATH=VALUE");
	/* none of the rejected overrides changed the configuration */
	assert_memory_equal(&before.model, &cfg->model, sizeof before.model);
	assert_memory_equal(&before.reference, &cfg->reference, sizeof before.reference);
	assert_memory_equal(&before.run, &cfg->run, sizeof before.run);
	assert_int_equal(before.thrust.shape, cfg->thrust.shape);
	assert_rel(before.thrust.peak, cfg->thrust.peak, 0);
	assert_int_equal(before.stabilizer.attach, cfg->stabilizer.attach);
	free(cfg);
}

static void set_of_a_very_long_path_is_rejected(void **state)
{
	(void)state;
	fs_config *cfg = parsed_ch7();
	char a[600];
	memset(a, 'x', 500);
	snprintf(a + 500, sizeof a - 500, "=1");
	fs_error err;
	assert_int_equal(fs_preset_set(cfg, a, &err), FS_ERR_INPUT);
	assert_one_line(&err);
	memset(a, 'x', sizeof a);
	memcpy(a, "vehicle.masses.", 15);
	snprintf(a + 400, sizeof a - 400, ".m=1");
	assert_int_equal(fs_preset_set(cfg, a, &err), FS_ERR_INPUT);
	assert_one_line(&err);
	free(cfg);
}

static void paths_list_names_every_documented_override(void **state)
{
	(void)state;
	const char *p = fs_preset_paths();
	assert_contains(p, "reference.e");
	assert_contains(p, "thrust.shape");
	assert_contains(p, "stabilizer.attach");
	assert_contains(p, "run.mode");
	assert_contains(p, "motor.link.k");
	assert_contains(p, "vehicle.masses.NAME.m");
	assert_contains(p, "vehicle.links.A-B.k");
}

/* ---- robustness: truncations and mutations -------------------------------- */

typedef struct {
	char dir[64];
	char file[128];
	char model[128];
	long ok, bad;
} scratch;

static void scratch_open(scratch *s)
{
	snprintf(s->dir, sizeof s->dir, "/tmp/fs-test-preset-XXXXXX");
	assert_non_null(mkdtemp(s->dir));
	snprintf(s->file, sizeof s->file, "%s/p.yaml", s->dir);
	snprintf(s->model, sizeof s->model, "%s/m.yaml", s->dir);
	s->ok = s->bad = 0;
}

static void scratch_close(scratch *s)
{
	unlink(s->file);
	unlink(s->model);
	assert_int_equal(rmdir(s->dir), 0);
}

static char *slurp(const char *path, size_t *len)
{
	FILE *fp = fopen(path, "rb");
	assert_non_null(fp);
	fseek(fp, 0, SEEK_END);
	long n = ftell(fp);
	fseek(fp, 0, SEEK_SET);
	assert_true(n >= 0);
	char *buf = malloc((size_t)n + 1);
	assert_non_null(buf);
	assert_int_equal(fread(buf, 1, (size_t)n, fp), (size_t)n);
	fclose(fp);
	buf[n] = '\0';
	*len = (size_t)n;
	return buf;
}

static void spit(const char *path, const char *data, size_t n)
{
	FILE *fp = fopen(path, "wb");
	assert_non_null(fp);
	assert_int_equal(fwrite(data, 1, n, fp), n);
	assert_int_equal(fclose(fp), 0);
}

/* The preset text with "model: ../models/X" made absolute, so that it loads
 * from the scratch directory. */
static char *absolute_model(const char *text, size_t *len)
{
	static const char rel[] = "../models/";
	const char *p = strstr(text, rel);
	size_t n = strlen(text), al = strlen(FS_MODELS_DIR "/");
	char *out = malloc(n + al + 1);
	assert_non_null(out);
	if (!p) {
		memcpy(out, text, n + 1);
	} else {
		size_t head = (size_t)(p - text);
		memcpy(out, text, head);
		memcpy(out + head, FS_MODELS_DIR "/", al);
		memcpy(out + head + al, p + sizeof rel - 1, n - head - (sizeof rel - 1) + 1);
	}
	*len = strlen(out);
	return out;
}

/* Loads s->file; anything but FS_OK or FS_ERR_INPUT with a one-line
 * message fails. */
static void load_survives(scratch *s, const char *what, size_t arg)
{
	fs_config *cfg = new_config();
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_preset_load(s->file, cfg, &err);
	if (st != FS_OK && st != FS_ERR_INPUT) {
		print_error("%s %zu: status %d (%s): %s\n", what, arg, st,
			    fs_strerror(st), err.msg);
		fail();
	}
	if (st) {
		assert_one_line(&err);
		s->bad++;
	} else {
		s->ok++;
	}
	free(cfg);
}

/* The prefixes worth loading: a cut inside a word behaves like a cut at
 * its end, so only cuts next to YAML structure (line ends, indicators,
 * quotes) and the two ends are tried, plus every 32nd byte.  That keeps
 * each kind of truncation with a quarter of the loads of every prefix,
 * which took 30 s under ASan on a busy machine (docs/robustness.md). */
static bool worth_cutting(const char *text, size_t n, size_t k)
{
	static const char structure[] = "\n:{}[],#\"'-";
	return k == 0 || k == n || k % 32 == 0 ||
	       strchr(structure, text[k - 1]) || strchr(structure, text[k]);
}

static void truncated_presets_and_models_load_or_fail_cleanly(void **state)
{
	(void)state;
	scratch s;
	scratch_open(&s);
	DIR *d = opendir(FS_PRESETS_DIR);
	assert_non_null(d);
	struct dirent *e;
	while ((e = readdir(d))) {
		if (!is_yaml(e->d_name))
			continue;
		size_t n0, n;
		char *raw = slurp(preset(e->d_name), &n0);
		char *text = absolute_model(raw, &n);
		for (size_t k = 0; k <= n; k++) {
			if (!worth_cutting(text, n, k))
				continue;
			spit(s.file, text, k);
			load_survives(&s, e->d_name, k);
		}
		free(raw);
		free(text);
	}
	closedir(d);
	/* the complete files loaded */
	assert_true(s.ok >= 8);
	/* truncated models, under an otherwise good preset */
	static const char *const models[] = {"kroeger-ch7.yaml", "kroeger-appb.yaml"};
	char head[512];
	snprintf(head, sizeof head, "model: %s\nthrust: {shape: step, peak: 2800}\n"
		 "stabilizer: {attach: M1}\n", s.model);
	spit(s.file, head, strlen(head));
	for (int i = 0; i < 2; i++) {
		char mp[FS_PATH_MAX];
		snprintf(mp, sizeof mp, "%s/%s", FS_MODELS_DIR, models[i]);
		size_t n;
		char *text = slurp(mp, &n);
		for (size_t k = 0; k <= n; k++) {
			if (!worth_cutting(text, n, k))
				continue;
			spit(s.model, text, k);
			load_survives(&s, models[i], k);
		}
		free(text);
	}
	/* truncated inline-model fixture */
	size_t n;
	char *text = slurp(fixture("good-inline.yaml"), &n);
	for (size_t k = 0; k <= n; k++) {
		if (!worth_cutting(text, n, k))
			continue;
		spit(s.file, text, k);
		load_survives(&s, "good-inline.yaml", k);
	}
	free(text);
	scratch_close(&s);
	assert_true(s.bad > 100);
}

static uint64_t rng_state = 0x9E3779B97F4A7C15u;

static uint32_t rnd(void) /* xorshift64*, fixed seed: reproducible */
{
	rng_state ^= rng_state >> 12;
	rng_state ^= rng_state << 25;
	rng_state ^= rng_state >> 27;
	return (uint32_t)((rng_state * 0x2545F4914F6CDD1Du) >> 32);
}

static void byte_mutated_presets_load_or_fail_cleanly(void **state)
{
	(void)state;
	static const char interesting[] = ":{}[],-#&*!|>'\"%@`?\n\t 0123456789.eE+-";
	scratch s;
	scratch_open(&s);
	const char *sources[] = {preset("kroeger-ch7.yaml"),
				 preset("kroeger-appb-stand.yaml"),
				 fixture("good-inline.yaml")};
	rng_state = 0x9E3779B97F4A7C15u;
	for (int c = 0; c < 240; c++) {
		size_t n0, n;
		char *raw = slurp(sources[c % 3], &n0);
		char *text = absolute_model(raw, &n);
		char *buf = malloc(n + 16); /* at most 4 inserts */
		assert_non_null(buf);
		memcpy(buf, text, n);
		int edits = 1 + (int)(rnd() % 4);
		for (int j = 0; j < edits; j++) {
			size_t at = n ? rnd() % n : 0;
			uint32_t r = rnd();
			char ch = r & 1 ? interesting[(r >> 1) % (sizeof interesting - 1)]
				: (char)(r >> 8);
			switch (rnd() % 3) {
			case 0: /* replace */
				if (n)
					buf[at] = ch;
				break;
			case 1: /* insert */
				memmove(buf + at + 1, buf + at, n - at);
				buf[at] = ch;
				n++;
				break;
			default: /* delete */
				if (n) {
					memmove(buf + at, buf + at + 1, n - at - 1);
					n--;
				}
			}
		}
		spit(s.file, buf, n);
		load_survives(&s, "mutation", (size_t)c);
		free(buf);
		free(raw);
		free(text);
	}
	scratch_close(&s);
	/* most mutations still load or are clean errors; both must happen */
	assert_true(s.ok > 0);
	assert_true(s.bad > 0);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(unknown_top_level_key_is_reported_at_its_key),
		cmocka_unit_test(unknown_thrust_key_names_thrust_dot_key),
		cmocka_unit_test(unknown_mass_item_key_names_the_item_and_key),
		cmocka_unit_test(missing_thrust_section_is_named),
		cmocka_unit_test(missing_model_is_named),
		cmocka_unit_test(mass_without_m_or_weight_is_reported_at_the_item),
		cmocka_unit_test(link_without_k_names_links_index_dot_k),
		cmocka_unit_test(vehicle_without_attach_names_the_field),
		cmocka_unit_test(thrust_as_a_list_is_a_wrong_type),
		cmocka_unit_test(peak_as_a_mapping_is_a_wrong_type),
		cmocka_unit_test(duration_as_a_string_is_rejected_at_its_value),
		cmocka_unit_test(null_thrust_is_a_wrong_type_reported_at_its_key),
		cmocka_unit_test(zero_mass_is_rejected_at_its_value),
		cmocka_unit_test(negative_mass_is_rejected_at_its_value),
		cmocka_unit_test(infinite_mass_is_rejected_at_its_value),
		cmocka_unit_test(nan_mass_is_rejected_at_its_value),
		cmocka_unit_test(zero_stiffness_is_rejected_at_its_value),
		cmocka_unit_test(negative_stiffness_is_rejected_at_its_value),
		cmocka_unit_test(link_to_unknown_mass_names_the_mass_and_the_choices),
		cmocka_unit_test(stabilizer_on_unknown_mass_names_the_mass_and_the_choices),
		cmocka_unit_test(nonincreasing_table_time_is_reported_at_the_csv_line),
		cmocka_unit_test(missing_table_file_is_input_error_naming_it),
		cmocka_unit_test(unknown_thrust_shape_lists_the_shapes),
		cmocka_unit_test(yaml_syntax_error_is_reported_at_libfyamls_position),
		cmocka_unit_test(missing_model_file_is_reported_at_the_model_value),
		cmocka_unit_test(unknown_check_metric_lists_the_metrics),
		cmocka_unit_test(empty_file_is_rejected_naming_the_file),
		cmocka_unit_test(nonexistent_preset_is_input_error_naming_it),
		cmocka_unit_test(every_shipped_preset_loads),
		cmocka_unit_test(inline_model_fixture_loads),
		cmocka_unit_test(ch7_preset_gives_table_7_1_strut_and_analog_link),
		cmocka_unit_test(appb_preset_gives_figure_b8_masses_from_weights),
		cmocka_unit_test(set_changes_numeric_enum_mass_and_bool_fields),
		cmocka_unit_test(set_changes_vehicle_mass_and_link_by_name),
		cmocka_unit_test(set_motor_link_is_rederived_by_finish),
		cmocka_unit_test(set_rejects_unknown_paths_bad_values_and_names),
		cmocka_unit_test(set_of_a_very_long_path_is_rejected),
		cmocka_unit_test(paths_list_names_every_documented_override),
		cmocka_unit_test(truncated_presets_and_models_load_or_fail_cleanly),
		cmocka_unit_test(byte_mutated_presets_load_or_fail_cleanly),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
