/*
 * cmd_tour.c - `flightstand tour`: the guided walk through the seed's
 * results (docs/tour.md).  Without options it opens the TUI on the tour's
 * first step (or --step N); --list prints every step with its seed figure,
 * checking that each step's preset loads with its overrides; --step N
 * --dump prints step N as a handout.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "common/overrides.h"
#include "files/tour.h"
#include "tui/tui.h"

#define TOUR_DEFAULT "tour/kroeger.yaml"
#define HANDOUT_WIDTH 76

typedef struct {
	bool list, dump, ascii;
	int step;
} tour_args;

static const cli_opt tour_options[] = {
	CLI_FLAG("--list", tour_args, list, "list every step with its seed figure "
		 "(each step's preset loaded to check it)"),
	CLI_INT("--step", tour_args, step, "N", 1, FS_TOUR_MAX_STEPS, 0,
		"a step number of the tour", "start at step N (with --dump: print it)"),
	CLI_FLAG("--dump", tour_args, dump, "with --step: print the step as a handout"),
	CLI_FLAG("--ascii", tour_args, ascii, "the TUI in plain ASCII"),
	CLI_END
};

static int cmd_tour(int argc, char **argv, const cli_common *co);

const cli_cmd cli_cmd_tour = {
	"tour", cmd_tour, "[TOUR.yaml] [{--list} | {--step} [{--dump}]]",
	"a guided walk through Kroeger's figures, a preset a step",
	tour_options, 0, 0
};

/* The TUI's screen names, NULL-terminated, into names (capacity n). */
static void screen_names(const char **names, int n)
{
	int k = 0;
	for (int i = 0; tui_screens[i] && k < n - 1; i++)
		names[k++] = tui_screens[i]->name;
	names[k] = NULL;
}

/* Loads step s's preset with its overrides; a failure names the tour's
 * line of the override (or of the step). */
static int check_step(const fs_tour *t, int i)
{
	const fs_tour_step *s = &t->steps[i];
	const char *sets[FS_TOUR_MAX_SETS];
	for (int j = 0; j < s->n_sets; j++)
		sets[j] = s->sets[j];
	fs_overrides ov = {sets, s->n_sets, NULL, NULL};
	fs_config *cfg = calloc(1, sizeof *cfg);
	if (!cfg)
		return cli_fail(FS_ERR_NOMEM, "tour: out of memory");
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_overrides_load(s->preset, &ov, cfg, &err);
	free(cfg);
	if (!st)
		return CLI_OK;
	int line = s->line;
	for (int j = 0; j < s->n_sets; j++)
		if (strstr(err.msg, s->sets[j]) || (err.field[0] &&
		    !strncmp(s->sets[j], err.field, strlen(err.field))))
			line = s->set_line[j];
	fprintf(stderr, "flightstand: %s:%d: steps[%d]: %s\n", t->path, line, i + 1, err.msg);
	return fs_status_exit_code(st);
}

/* path with each "DIR/../" dropped: the file as the working directory
 * sees it (tour/../presets/x.yaml is presets/x.yaml). */
static void shown_path(const char *path, char *buf, size_t n)
{
	snprintf(buf, n, "%s", path);
	char *p;
	while ((p = strstr(buf, "/../"))) {
		char *start = p;
		while (start > buf && start[-1] != '/')
			start--;
		if (p - start == 2 && !strncmp(start, "..", 2))
			break;
		memmove(start, p + 4, strlen(p + 4) + 1);
	}
}

static int list(const fs_tour *t)
{
	printf("%s (%s, %d steps)\n", t->title, t->path, t->n);
	for (int i = 0; i < t->n; i++) {
		int rc = check_step(t, i);
		if (rc)
			return rc;
		const fs_tour_step *s = &t->steps[i];
		printf("%3d  %-34s %s\n", i + 1, s->figure, s->title);
		char shown[FS_PATH_MAX];
		shown_path(s->preset, shown, sizeof shown);
		printf("     %-34s %s", s->screen, shown);
		for (int j = 0; j < s->n_sets; j++)
			printf(" --set %s", s->sets[j]);
		printf("\n");
	}
	return CLI_OK;
}

/* Prints text after a label, wrapped at words to HANDOUT_WIDTH. */
static void wrapped(const char *label, const char *text)
{
	int indent = (int)strlen(label), col = indent;
	printf("%s", label);
	const char *p = text;
	while (*p) {
		while (*p == ' ')
			p++;
		size_t w = strcspn(p, " ");
		if (!w)
			break;
		if (col > indent && col + 1 + (int)w > HANDOUT_WIDTH) {
			printf("\n%*s", indent, "");
			col = indent;
		}
		printf("%s%.*s", col > indent ? " " : "", (int)w, p);
		col += (col > indent ? 1 : 0) + (int)w;
		p += w;
	}
	printf("\n");
}

static int dump(const fs_tour *t, int i)
{
	int rc = check_step(t, i);
	if (rc)
		return rc;
	const fs_tour_step *s = &t->steps[i];
	int screen_key = 0;
	for (int k = 0; tui_screens[k]; k++)
		if (!strcmp(tui_screens[k]->name, s->screen))
			screen_key = k + 1;
	char head[320];
	snprintf(head, sizeof head, "Step %d of %d: %s, %s", i + 1, t->n, s->figure, s->title);
	printf("%s\n%.*s\n", head, (int)strlen(head) > 200 ? 200 : (int)strlen(head),
	       "======================================================================"
	       "======================================================================"
	       "============================================================");
	if (s->caption[0]) {
		char q[600];
		snprintf(q, sizeof q, "\"%s\"", s->caption);
		wrapped("Caption:  ", q);
	}
	char preset[FS_PATH_MAX + 16 * 200] = "";
	shown_path(s->preset, preset, sizeof preset);
	for (int j = 0; j < s->n_sets; j++) {
		size_t l = strlen(preset);
		snprintf(preset + l, sizeof preset - l, ", with %s", s->sets[j]);
	}
	wrapped("Preset:   ", preset);
	char scr[64];
	snprintf(scr, sizeof scr, "%s (key %d)", s->screen, screen_key);
	wrapped("Screen:   ", scr);
	wrapped("Keys:     ", s->keys);
	wrapped("Look at:  ", s->look);
	if (s->cli[0])
		wrapped("CLI:      ", s->cli);
	return CLI_OK;
}

static int cmd_tour(int argc, char **argv, const cli_common *co)
{
	(void)co;
	tour_args a = {0};
	cli_list ops;
	int rc = cli_parse(&cli_cmd_tour, argc, argv, &a, &ops);
	if (rc)
		return rc;
	if (ops.n > 1)
		return cli_usage_error(&cli_cmd_tour, "more than one tour file");
	if (a.dump && !a.step)
		return cli_usage_error(&cli_cmd_tour, "--dump needs --step N");
	if (a.list && (a.step || a.dump))
		return cli_usage_error(&cli_cmd_tour, "--list takes no --step or --dump");
	const char *path = ops.n ? ops.v[0] : TOUR_DEFAULT;
	const char *names[TUI_MAX_SCREENS + 1];
	screen_names(names, TUI_MAX_SCREENS + 1);
	fs_tour t;
	fs_error err;
	fs_error_clear(&err);
	fs_status st = fs_tour_load(path, names, &t, &err);
	if (st)
		return cli_fail(st, err.msg);
	if (a.step > t.n) {
		fprintf(stderr, "flightstand: tour: --step %d: %s has %d steps\n", a.step,
			path, t.n);
		fs_tour_clear(&t);
		return CLI_BAD_INPUT;
	}
	if (a.list) {
		rc = list(&t);
	} else if (a.dump) {
		rc = dump(&t, a.step - 1);
	} else {
		fs_tui_opts o;
		fs_tui_opts_default(&o);
		o.ascii = a.ascii;
		o.tour = path;
		o.tour_step = a.step ? a.step : 1;
		o.preset = t.steps[o.tour_step - 1].preset;
		rc = fs_tui_run(&o);
	}
	fs_tour_clear(&t);
	return rc;
}
