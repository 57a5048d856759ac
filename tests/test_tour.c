/*
 * test_tour.c - the tour file (src/files/tour.c, docs/tour.md): the shipped
 * tour/kroeger.yaml names every result the classroom tour promises (Figures
 * 7-11 to 7-17, Appendix B, Chapter VI, eq. 8.2, stand against flight, a
 * live firing), each with a preset that is there; a bad file is refused
 * with file:line:col, the key and what would be right.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "test-config.h"
#include "files/tour.h"

static const char *const screens[] = {"Model", "Stabilizer", "Thrust", "Run",
				      "Sweep", "Stability", "Live", NULL};

static void test_shipped(void **state)
{
	(void)state;
	fs_tour t;
	fs_error err;
	assert_int_equal(fs_tour_load(FS_SOURCE_ROOT "/tour/kroeger.yaml", screens, &t, &err), FS_OK);
	static const char *const want[] = {"Figure 7-11", "Figure 7-12", "Figure 7-13",
		"Figure 7-14", "Figure 7-15", "Figure 7-16", "Figure 7-17", "Figure B-3",
		"Figures B-5 to B-7", "Figures B-11, B-12", "Chapter VI", "eq. 8.2",
		"Figure 7-15, stand against flight", "Figure 7-15, live", NULL};
	for (int k = 0; want[k]; k++) {
		bool found = false;
		for (int i = 0; i < t.n; i++)
			found |= !strncmp(t.steps[i].figure, want[k], strlen(want[k]));
		if (!found)
			fail_msg("no step for %s", want[k]);
	}
	for (int i = 0; i < t.n; i++) {
		assert_int_equal(access(t.steps[i].preset, R_OK), 0);
		assert_true(t.steps[i].look[0] && t.steps[i].keys[0] && t.steps[i].line > 0);
	}
	/* the eq. 8.2 step samples the loop below the critical period */
	bool sampled = false;
	for (int i = 0; i < t.n; i++)
		if (!strcmp(t.steps[i].figure, "eq. 8.2"))
			sampled = t.steps[i].n_sets == 1 && !strcmp(t.steps[i].sets[0], "stability.ts=0.0003");
	assert_true(sampled);
	fs_tour_clear(&t);
}

/* Writes text to a scratch file; its path into path. */
static void scratch(char *path, size_t n, const char *text)
{
	snprintf(path, n, "%s/fs-tour-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	int fd = mkstemp(path);
	assert_true(fd >= 0);
	FILE *fp = fdopen(fd, "w");
	fputs(text, fp);
	fclose(fp);
}

static void expect_error(const char *text, const char *where, const char *what)
{
	char path[256], want[300];
	scratch(path, sizeof path, text);
	fs_tour t;
	fs_error err;
	fs_error_clear(&err);
	assert_int_equal(fs_tour_load(path, screens, &t, &err), FS_ERR_INPUT);
	snprintf(want, sizeof want, "%s:%s", path, where);
	if (strncmp(err.msg, want, strlen(want)) || !strstr(err.msg, what))
		fail_msg("got '%s', want '%s...%s'", err.msg, want, what);
	assert_null(t.steps);
	unlink(path);
}

#define STEP "  - {figure: F, title: t, preset: " FS_PRESETS_DIR "/kroeger-ch7.yaml, " \
	     "screen: Run, keys: r, look: x0"

static void test_errors(void **state)
{
	(void)state;
	expect_error("title: t\nsteps:\n" STEP "}\n" STEP ", colour: red}\n",
		     "4:", "steps[2].colour: unknown key");
	expect_error("title: t\nsteps:\n" STEP ", screen: Plots}\n", "3:", "duplicate");
	expect_error("title: t\nsteps:\n  - {figure: F, title: t, preset: " FS_PRESETS_DIR
		     "/kroeger-ch7.yaml, screen: Plots, keys: r, look: x}\n", "3:",
		     "steps[1].screen: 'Plots': not a screen (one of Model, Stabilizer");
	expect_error("title: t\nsteps:\n  - {figure: F, title: t, preset: nowhere.yaml, "
		     "screen: Run, keys: r, look: x}\n", "3:", "steps[1].preset:");
	expect_error("title: t\nsteps:\n" STEP ", set: [reference.e]}\n", "3:",
		     "steps[1].set: 'reference.e': expected PATH=VALUE");
	expect_error("steps:\n" STEP "}\n", "1:", "title: missing");
	expect_error("title: t\nsteps: []\n", "2:", "steps: expected a list of at least one step");
	expect_error("title: t\nsteps: [\n", "", "YAML syntax error");
}

int main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_shipped),
		cmocka_unit_test(test_errors),
	};
	return cmocka_run_group_tests(tests, NULL, NULL);
}
