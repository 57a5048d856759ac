/*
 * test_save.c - fs_preset_save writes a preset that loads back to the same
 * configuration (every preset in presets/), so a TUI Ctrl-S loses nothing:
 * the saved file runs to the same x0 as the original.
 */
#include <dirent.h>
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

#include "model/preset.h"
#include "sim/run.h"
#include "test-config.h"
#include "test-util.h"

static void same_model(const fs_model *a, const fs_model *b)
{
	assert_int_equal(a->n_masses, b->n_masses);
	assert_int_equal(a->n_links, b->n_links);
	assert_int_equal(a->attach, b->attach);
	for (int i = 0; i < a->n_masses; i++) {
		assert_string_equal(a->masses[i].name, b->masses[i].name);
		assert_true(a->masses[i].m == b->masses[i].m);
	}
	for (int i = 0; i < a->n_links; i++)
		assert_true(a->links[i].a == b->links[i].a && a->links[i].b == b->links[i].b &&
			    a->links[i].k == b->links[i].k && a->links[i].c == b->links[i].c);
	assert_true(a->kom == b->kom && a->kao == b->kao && a->cao == b->cao &&
		    a->kam == b->kam && a->cam == b->cam && a->g == b->g);
	assert_true(a->motor.m0 == b->motor.m0 && a->motor.kind == b->motor.kind &&
		    a->motor.isp_s == b->motor.isp_s);
}

static void same_config(const fs_config *a, const fs_config *b)
{
	same_model(&a->model, &b->model);
	assert_int_equal(a->thrust.shape, b->thrust.shape);
	assert_true(a->thrust.peak == b->thrust.peak && a->thrust.rise_s == b->thrust.rise_s &&
		    a->thrust.impulse == b->thrust.impulse && a->thrust.start_s == b->thrust.start_s);
	assert_true(a->stabilizer.kind == b->stabilizer.kind &&
		    a->stabilizer.enabled == b->stabilizer.enabled &&
		    a->stabilizer.attach == b->stabilizer.attach &&
		    a->stabilizer.omega == b->stabilizer.omega && a->stabilizer.sk == b->stabilizer.sk);
	assert_true(a->reference.e == b->reference.e && a->reference.f == b->reference.f);
	assert_true(a->run.mode == b->run.mode && a->run.duration_s == b->run.duration_s &&
		    a->run.rtol == b->run.rtol && a->run.output_rate_hz == b->run.output_rate_hz);
	assert_true(a->sensors.seed == b->sensors.seed && a->actuator.kind == b->actuator.kind);
	assert_int_equal(a->n_checks, b->n_checks);
	assert_int_equal(a->sweep.n_params, b->sweep.n_params);
}

static void every_preset_round_trips_through_save(void **state)
{
	(void)state;
	DIR *d = opendir(FS_PRESETS_DIR);
	assert_non_null(d);
	struct dirent *e;
	char tmpl[] = "/tmp/fs-save-XXXXXX";
	assert_non_null(mkdtemp(tmpl));
	char out[600];
	snprintf(out, sizeof out, "%s/saved.yaml", tmpl);
	int n = 0;
	static fs_config a, b;
	while ((e = readdir(d))) {
		if (!strstr(e->d_name, ".yaml"))
			continue;
		fs_error err;
		if (fs_preset_load(fs_test_path(FS_PRESETS_DIR, e->d_name), &a, &err))
			fail_msg("%s", err.msg);
		if (fs_preset_save(&a, out, &err))
			fail_msg("%s", err.msg);
		if (fs_preset_load(out, &b, &err))
			fail_msg("%s: saved copy does not load: %s", e->d_name, err.msg);
		same_config(&a, &b);
		n++;
	}
	closedir(d);
	unlink(out);
	rmdir(tmpl);
	assert_true(n >= 10);
}

static void saved_edit_runs_like_the_override(void **state)
{
	(void)state;
	static fs_config a, b;
	fs_error err;
	assert_int_equal(fs_preset_parse(FS_PRESETS_DIR "/kroeger-ch7.yaml", &a, &err), FS_OK);
	assert_int_equal(fs_preset_set(&a, "vehicle.masses.M1.m=1.6", &err), FS_OK);
	assert_int_equal(fs_preset_set(&a, "run.duration=0.3", &err), FS_OK);
	assert_int_equal(fs_preset_finish(&a, &err), FS_OK);
	char path[] = "/tmp/fs-save-edit-XXXXXX";
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	assert_int_equal(fs_preset_save(&a, path, &err), FS_OK);
	assert_int_equal(fs_preset_load(path, &b, &err), FS_OK);
	unlink(path);
	fs_summary sa, sb;
	fs_run *r;
	assert_int_equal(fs_run_create(&a, a.run.mode, &r, &err), FS_OK);
	assert_int_equal(fs_run_all(r, NULL, &err), FS_OK);
	fs_run_summary(r, &sa);
	fs_run_free(&r);
	assert_int_equal(fs_run_create(&b, b.run.mode, &r, &err), FS_OK);
	assert_int_equal(fs_run_all(r, NULL, &err), FS_OK);
	fs_run_summary(r, &sb);
	fs_run_free(&r);
	assert_true(sa.x0_pp == sb.x0_pp);
}

static void write_file(const char *path, const char *text)
{
	FILE *fp = fopen(path, "w");
	assert_non_null(fp);
	fputs(text, fp);
	fclose(fp);
}

/* A table thrust file given relative to its preset still loads after the
 * preset is saved somewhere else. */
static void saved_table_path_reloads_from_another_directory(void **state)
{
	(void)state;
	char a[] = "/tmp/fs-save-a-XXXXXX", b[] = "/tmp/fs-save-b-XXXXXX";
	assert_non_null(mkdtemp(a));
	assert_non_null(mkdtemp(b));
	char csv[600], pre[600], out[600];
	snprintf(csv, sizeof csv, "%s/thr.csv", a);
	snprintf(pre, sizeof pre, "%s/p.yaml", a);
	snprintf(out, sizeof out, "%s/q.yaml", b);
	write_file(csv, "time,thrust\n0,0\n0.01,100\n0.2,100\n0.21,0\n");
	char text[1024];
	snprintf(text, sizeof text, "model: %s/kroeger-ch7.yaml\nthrust: {shape: table, "
		 "file: thr.csv}\nstabilizer: {attach: M2}\nrun: {duration: 0.1}\n",
		 FS_MODELS_DIR);
	write_file(pre, text);
	static fs_config c1, c2;
	fs_error err;
	if (fs_preset_load(pre, &c1, &err))
		fail_msg("%s", err.msg);
	assert_int_equal(fs_preset_save(&c1, out, &err), FS_OK);
	if (fs_preset_load(out, &c2, &err))
		fail_msg("saved preset does not reload: %s", err.msg);
	unlink(csv), unlink(pre), unlink(out), rmdir(a), rmdir(b);
}

/* A refused override changes nothing (the depletion kind survives). */
static void refused_set_keeps_the_old_value(void **state)
{
	(void)state;
	static fs_config c;
	fs_error err;
	assert_int_equal(fs_preset_load(FS_PRESETS_DIR "/kroeger-ch7.yaml", &c, &err), FS_OK);
	double isp = c.model.motor.isp_s;
	assert_int_equal(fs_preset_set(&c, "motor.burn_rate=-3", &err), FS_ERR_INPUT);
	assert_true(c.model.motor.isp_s == isp);
	assert_int_equal(fs_preset_finish(&c, &err), FS_OK);
	assert_int_equal(c.model.motor.kind, FS_DEPLETE_ISP);
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(every_preset_round_trips_through_save),
		cmocka_unit_test(saved_edit_runs_like_the_override),
		cmocka_unit_test(saved_table_path_reloads_from_another_directory),
		cmocka_unit_test(refused_set_keeps_the_old_value),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
