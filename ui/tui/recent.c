/*
 * recent.c - the presets the TUI opened last, newest first, for the open
 * prompt's Up and Down keys (docs/tui.md, "Opening a preset").  One path a
 * line in $FS_RECENT_FILE, else $XDG_STATE_HOME/flightstand/recent, else
 * ~/.local/state/flightstand/recent, written through the one safe write.
 * A scripted TUI (--keys) uses the list only when FS_RECENT_FILE names
 * one, so tests and demonstrations never read or change the user's.
 */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/safefile.h"
#include "tui/tui.h"

/* The list's file into buf; false when there is none to use. */
static bool recent_file(const tui_app *app, char *buf, size_t n)
{
	const char *f = getenv("FS_RECENT_FILE");
	if (f && *f)
		return (size_t)snprintf(buf, n, "%s", f) < n;
	if (app->scripted)
		return false;
	const char *st = getenv("XDG_STATE_HOME"), *home = getenv("HOME");
	if (st && *st == '/')
		return (size_t)snprintf(buf, n, "%s/flightstand/recent", st) < n;
	if (home && *home)
		return (size_t)snprintf(buf, n, "%s/.local/state/flightstand/recent",
					home) < n;
	return false;
}

void tui_recent_load(tui_app *app)
{
	app->n_recent = 0;
	char path[FS_PATH_MAX];
	if (!recent_file(app, path, sizeof path))
		return;
	FILE *fp = fopen(path, "r");
	if (!fp)
		return;
	char line[FS_PATH_MAX + 2];
	while (app->n_recent < TUI_RECENT_MAX && fgets(line, sizeof line, fp)) {
		size_t len = strcspn(line, "\n");
		if (len == 0 || len >= FS_PATH_MAX || line[len] != '\n')
			continue; /* blank, or longer than a path */
		memcpy(app->recent[app->n_recent], line, len);
		app->recent[app->n_recent++][len] = '\0';
	}
	fclose(fp);
}

/* mkdir -p of the directory part of path. */
static void make_dirs(const char *path)
{
	char d[FS_PATH_MAX];
	snprintf(d, sizeof d, "%s", path);
	for (char *p = d + 1; *p; p++)
		if (*p == '/') {
			*p = '\0';
			if (mkdir(d, 0755) && errno != EEXIST)
				return;
			*p = '/';
		}
}

bool tui_recent_add(tui_app *app, const char *preset, fs_error *err)
{
	char file[FS_PATH_MAX], abs[PATH_MAX];
	if (!recent_file(app, file, sizeof file))
		return true;
	if (!realpath(preset, abs) || strlen(abs) >= FS_PATH_MAX)
		return true; /* nothing the list could open again */
	tui_recent_load(app);
	char keep[TUI_RECENT_MAX][FS_PATH_MAX];
	int n = 0;
	memcpy(keep[n++], abs, strlen(abs) + 1); /* shorter than FS_PATH_MAX */
	for (int i = 0; i < app->n_recent && n < TUI_RECENT_MAX; i++)
		if (strcmp(app->recent[i], abs))
			memcpy(keep[n++], app->recent[i], FS_PATH_MAX);
	char text[TUI_RECENT_MAX * (FS_PATH_MAX + 1)];
	size_t len = 0;
	for (int i = 0; i < n; i++) {
		memcpy(app->recent[i], keep[i], FS_PATH_MAX);
		len += (size_t)snprintf(text + len, sizeof text - len, "%s\n", keep[i]);
	}
	app->n_recent = n;
	make_dirs(file);
	return fs_safefile_write(file, text, len, err) == FS_OK;
}
