/*
 * tui.c - `flightstand tui`: argument parsing, the one main loop and the
 * chrome around the screens (tab bar, status line, help, quit prompt,
 * "terminal too small").  The loop is the only place that draws and the
 * only place that handles KEY_RESIZE: it asks the current screen to update
 * (recompute from the core when the configuration changed), draws
 * everything from LINES/COLS, then blocks in getch -- with a timeout only
 * while a screen has background work, so an idle TUI uses no CPU.
 *
 * Scripted mode (--keys FILE [--dump FILE]): the same loop on a virtual
 * terminal, fed from the script; before each key it waits for background
 * work to finish, so that a dump is deterministic.
 */
#include <langinfo.h>
#include <limits.h>
#include <locale.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "common/overrides.h"
#include "base/safefile.h"
#include "model/preset.h"
#include "tui/term.h"
#include "tui/tui.h"

#define FS_TUI_TOUR_DEFAULT "tour/kroeger.yaml"
#define TAG_SAVE (-1)
#define TAG_PLOT (-2)
#define TAG_OPEN (-3)

typedef struct {
	fs_tui_opts o;
	const char *preset, *profile;
} options;

void tui_msg(tui_app *app, bool error, const char *fmt, ...)
{
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(app->msg, sizeof app->msg, fmt, ap);
	va_end(ap);
	app->msg_error = error;
}

void tui_confirm(tui_app *app, void (*fn)(tui_app *app, void *st), void *st,
		 const char *fmt, ...)
{
	char q[sizeof app->msg - 8];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(q, sizeof q, fmt, ap);
	va_end(ap);
	tui_msg(app, false, "%s (y/n)", q);
	app->confirm_fn = fn;
	app->confirm_st = st;
}

static double now_ms(void)
{
	struct timespec ts;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* ----------------------------------------------------------- chrome */

static bool too_small(void)
{
	return COLS < TUI_MIN_COLS || LINES < TUI_MIN_LINES ||
	       COLS > TUI_MAX_COLS || LINES > TUI_MAX_LINES;
}

static void draw_tabs(tui_app *app)
{
	attr_t bar = tui_color(app, TUI_C_TAB);
	move(0, 0);
	attron(bar);
	for (int x = 0; x < COLS; x++)
		addch(' ');
	attroff(bar);
	/* the tabs first: the title only when they all fit beside it */
	int need = 0;
	for (int i = 0; i < app->n_screens; i++)
		need += (int)strlen(app->screens[i]->name) + 4;
	int x = need + 13 <= COLS ? 13 : 0;
	if (x)
		tui_print(0, 0, 13, bar | A_BOLD, " flightstand");
	for (int i = 0; i < app->n_screens; i++) {
		char tab[32];
		snprintf(tab, sizeof tab, " %d %s ", i + 1, app->screens[i]->name);
		attr_t a = i == app->cur ? (A_REVERSE | A_BOLD) : bar;
		tui_print(0, x, COLS - x, a, "%s", tab);
		x += (int)strlen(tab);
	}
	char keys[32];
	snprintf(keys, sizeof keys, "F2-F%d ", app->n_screens + 1);
	int kw = (int)strlen(keys);
	if (COLS - x > kw + 6)
		tui_print(0, COLS - kw - 1, kw + 1, bar, "%s", keys);
}

static void draw_status(tui_app *app)
{
	int y = LINES - 1;
	if (app->edit.active) {
		tui_edit_draw(app, y);
		return;
	}
	attr_t bar = tui_color(app, TUI_C_STATUS);
	move(y, 0);
	attron(bar);
	for (int x = 0; x < COLS; x++)
		addch(' ');
	attroff(bar);
	const char *base = strrchr(app->path, '/');
	base = base ? base + 1 : app->path;
	char left[FS_PATH_MAX + 8];
	snprintf(left, sizeof left, " %s%s ", base, app->modified ? " [+]" : "");
	tui_print(y, 0, COLS, bar | A_BOLD, "%s", left);
	int x = (int)strlen(left) + 1;
	attr_t ma = app->msg_error ? (A_BOLD | tui_color(app, TUI_C_ERROR)) : bar;
	if (app->quit_ask || app->confirm_fn)
		ma = A_BOLD | A_REVERSE;
	if (app->msg_error && !app->color)
		ma = A_BOLD;
	const char *hint = "? help  q quit ";
	int room = COLS - x - (int)strlen(hint) - 1;
	char full[sizeof app->msg + 8];
	snprintf(full, sizeof full, "%s%s", app->msg_error ? "error: " : "", app->msg);
	if ((int)strlen(full) <= room) {
		tui_print(y, x, room, ma, "%s", full);
	} else {
		/* a long message (the core's, say) gets the two rows above,
		 * wrapped at words */
		int w = COLS - 2, rows = tui_wrap_rows(w, full);
		rows = rows > 2 ? 2 : rows;
		for (int k = 0; k < rows; k++) {
			move(y - rows + k, 0);
			clrtoeol();
		}
		tui_print_wrap(y - rows, 1, w, rows, ma, full);
		tui_print(y, x, room, ma, "%s", app->msg_error ? "error: see above" : "see above");
	}
	tui_print(y, COLS - (int)strlen(hint), (int)strlen(hint), bar, "%s", hint);
}

static void draw_help(tui_app *app, tui_rect body)
{
	tui_rect r = {body.y + 1, body.x + 2, body.h - 2, body.w - 4};
	for (int y = r.y; y < r.y + r.h; y++) {
		move(y, r.x);
		for (int x = 0; x < r.w; x++)
			addch(' ');
	}
	tui_box(app, r, "Help");
	tui_keymap_draw_help(app, app->cur, (tui_rect){r.y + 1, r.x + 2, r.h - 2, r.w - 4});
}

static void draw_too_small(void)
{
	char a[80], b[80];
	bool big = COLS > TUI_MAX_COLS || LINES > TUI_MAX_LINES;
	snprintf(a, sizeof a, "terminal too %s: %dx%d", big ? "large" : "small",
		 COLS, LINES);
	if (big)
		snprintf(b, sizeof b, "lays out at most %dx%d (q quits)",
			 TUI_MAX_COLS, TUI_MAX_LINES);
	else
		snprintf(b, sizeof b, "needs at least %dx%d (q quits)",
			 TUI_MIN_COLS, TUI_MIN_LINES);
	int y = LINES / 2 - 1;
	tui_print(y < 0 ? 0 : y, (COLS - (int)strlen(a)) / 2 > 0 ? (COLS - (int)strlen(a)) / 2 : 0,
		  COLS, A_BOLD, "%s", a);
	tui_print(y + 1, (COLS - (int)strlen(b)) / 2 > 0 ? (COLS - (int)strlen(b)) / 2 : 0,
		  COLS, 0, "%s", b);
}

/* Draws everything from LINES/COLS (the one drawing place). */
static void draw_all(tui_app *app)
{
	erase();
	app->cursor_y = -1;
	if (too_small()) {
		draw_too_small();
	} else {
		tui_rect body = {1, 0, LINES - 2, COLS};
		draw_tabs(app);
		int th = tui_tour_height(app, body.h);
		body.h -= th;
		app->screens[app->cur]->draw(app, app->st[app->cur], body);
		if (th)
			tui_tour_draw(app, (tui_rect){body.y + body.h, 0, th, COLS});
		if (app->help)
			draw_help(app, body);
		draw_status(app);
	}
	if (app->cursor_y >= 0) {
		curs_set(1);
		move(app->cursor_y, app->cursor_x);
	} else {
		curs_set(0);
	}
	wnoutrefresh(stdscr);
	doupdate();
}

/* --------------------------------------------------------- actions */

/* Whether path is an existing preset shipped with flightstand: a file in
 * a presets/ directory beside a models/ one, the layout of the source
 * tree and of the installed data directory (PREFIX/share/flightstand). */
static bool shipped_preset(const char *path)
{
	char real[PATH_MAX], models[PATH_MAX + 16];
	struct stat st;
	if (!realpath(path, real) || stat(real, &st) || !S_ISREG(st.st_mode))
		return false;
	char *slash = strrchr(real, '/');
	if (!slash)
		return false;
	*slash = '\0'; /* its directory */
	char *dir = strrchr(real, '/');
	if (!dir || strcmp(dir + 1, "presets"))
		return false;
	*dir = '\0';
	snprintf(models, sizeof models, "%s/models", real);
	return stat(models, &st) == 0 && S_ISDIR(st.st_mode);
}

static void save_write(tui_app *app, const char *path);

static void save_confirmed(tui_app *app, void *st)
{
	(void)st;
	save_write(app, app->save_ask);
	app->save_ask[0] = '\0';
}

static void save_to(tui_app *app, const char *path)
{
	if (!*path) {
		tui_msg(app, true, "save: no file name given");
		return;
	}
	if (shipped_preset(path)) { /* a copy is what one usually wants */
		snprintf(app->save_ask, sizeof app->save_ask, "%s", path);
		tui_confirm(app, save_confirmed, NULL, "%s is a shipped preset: overwrite it?",
			    path);
		return;
	}
	save_write(app, path);
}

/* Writes the preset to path, keeping the comments of the file it replaces
 * (fs_preset_save). */
static void save_write(tui_app *app, const char *path)
{
	fs_error err;
	fs_error_clear(&err);
	if (fs_preset_save(&app->cfg, path, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return;
	}
	snprintf(app->path, sizeof app->path, "%s", path);
	app->modified = false;
	tui_mark_saved(app);
	tui_msg(app, false, "saved %s", path);
}

/* The current screen's chart into path (plot.h); a message either way. */
static void plot_to(tui_app *app, const char *path)
{
	const tui_screen_ops *ops = app->screens[app->cur];
	plot_figure fig = {0};
	if (!ops->plot || !ops->plot(app, app->st[app->cur], &fig)) {
		tui_msg(app, true, "plot: the %s screen has no chart to write", ops->name);
		return;
	}
	char msg[512];
	if (plot_write(&fig, path, msg, sizeof msg))
		tui_msg(app, true, "%s", msg);
	else
		tui_msg(app, false, "wrote %s", path);
}

/* "NAME-screen.svg" beside nothing: the preset's base name, no .yaml. */
static void plot_default(const tui_app *app, char *buf, size_t n)
{
	const char *base = strrchr(app->path, '/');
	base = base ? base + 1 : app->path;
	size_t len = strcspn(base, ".");
	char screen[32];
	snprintf(screen, sizeof screen, "%s", app->screens[app->cur]->name);
	for (char *c = screen; *c; c++)
		*c = (char)(*c >= 'A' && *c <= 'Z' ? *c - 'A' + 'a' : *c);
	snprintf(buf, n, "%.*s-%s.svg", (int)len, base, screen);
}

/* The editor's accepted text when it was the TUI's own (tag < 0). */
int tui_global_edit_done(tui_app *app, int tag, const char *text)
{
	if (tag == TAG_SAVE)
		save_to(app, text);
	else if (tag == TAG_PLOT)
		plot_to(app, text);
	else if (tag == TAG_OPEN && !*text)
		tui_msg(app, true, "open: no file name given");
	else if (tag == TAG_OPEN && app->modified)
		tui_msg(app, true, "open %s: save or undo this preset's edits first", text);
	else if (tag == TAG_OPEN)
		tui_load_preset(app, text, NULL, 0, NULL);
	return TUI_REDRAW;
}

static int global_action(tui_app *app, tui_action a, int key)
{
	switch (a) {
	case ACT_SCREEN:
		app->cur = tui_screen_for_key(key);
		return TUI_REDRAW;
	case ACT_HELP:
		app->help = true;
		return TUI_REDRAW;
	case ACT_SAVE:
		tui_edit_begin(app, TAG_SAVE, app->path, tui_complete_path,
			       "save preset to");
		return TUI_REDRAW;
	case ACT_PLOT: {
		const tui_screen_ops *ops = app->screens[app->cur];
		if (!ops->plot) {
			tui_msg(app, true, "plot: the %s screen has no chart", ops->name);
			return TUI_REDRAW;
		}
		char def[FS_PATH_MAX];
		plot_default(app, def, sizeof def);
		tui_edit_begin(app, TAG_PLOT, def, tui_complete_path,
			       "write the chart to (.svg .png .pdf)");
		return TUI_REDRAW;
	}
	case ACT_UNDO:
		tui_undo(app);
		return TUI_REDRAW;
	case ACT_REDO:
		tui_redo(app);
		return TUI_REDRAW;
	case ACT_QUIT:
		if (!app->modified)
			return TUI_QUIT;
		app->quit_ask = true;
		tui_msg(app, false, "unsaved changes: quit without saving? (y/n)");
		return TUI_REDRAW;
	case ACT_REDRAW:
		clearok(curscr, TRUE);
		return TUI_REDRAW;
	case ACT_OPEN_PRESET: {
		/* the directory of the preset on show, for Tab to complete in */
		char dir[FS_PATH_MAX];
		snprintf(dir, sizeof dir, "%s", app->path);
		char *slash = strrchr(dir, '/');
		if (slash)
			slash[1] = '\0';
		else
			dir[0] = '\0';
		tui_recent_load(app);
		/* the first Up goes past the preset on show */
		char here[PATH_MAX];
		app->recent_at = app->n_recent && realpath(app->path, here) &&
				 !strcmp(here, app->recent[0]) ? 0 : -1;
		tui_edit_begin(app, TAG_OPEN, dir, tui_complete_path, "%s",
			       app->n_recent ? "open preset (Up Down: recent)"
			       : "open preset");
		return TUI_REDRAW;
	}
	default:
		return 0;
	}
}

static int dispatch(tui_app *app, int key)
{
	if (key == KEY_RESIZE)
		return TUI_RESIZE | TUI_REDRAW;
	if (app->quit_ask) {
		app->quit_ask = false;
		if (key == 'y' || key == 'Y')
			return TUI_QUIT;
		tui_msg(app, false, "quit cancelled");
		return TUI_REDRAW;
	}
	if (app->help) {
		app->help = false;
		if (key == 't' && !app->tour) {
			const char *tf = getenv("FS_TOUR");
			char path[FS_PATH_MAX];
			snprintf(path, sizeof path, "%s", app->tour_path[0] ? app->tour_path
				 : tf && *tf ? tf : FS_TUI_TOUR_DEFAULT);
			tui_tour_start(app, path, 1);
		}
		return TUI_REDRAW;
	}
	if (app->confirm_fn) {
		void (*fn)(tui_app *, void *) = app->confirm_fn;
		app->confirm_fn = NULL;
		if (key == 'y' || key == 'Y')
			fn(app, app->confirm_st);
		else
			tui_msg(app, false, "cancelled");
		return TUI_REDRAW;
	}
	if (app->edit.active && app->edit.tag == TAG_OPEN && app->n_recent &&
	    (key == KEY_UP || key == KEY_DOWN)) { /* the recent presets */
		int at = app->recent_at + (key == KEY_UP ? 1 : -1);
		if (at >= app->n_recent)
			at = app->n_recent - 1;
		app->recent_at = at < -1 ? -1 : at;
		tui_edit *e = &app->edit;
		snprintf(e->buf, sizeof e->buf, "%s", app->recent_at >= 0
			 ? app->recent[app->recent_at] : "");
		e->len = e->cur = (int)strlen(e->buf);
		tui_msg(app, false, app->recent_at >= 0 ? "recent %d of %d"
			: "recent: none chosen", app->recent_at + 1, app->n_recent);
		return TUI_REDRAW;
	}
	if (app->edit.active)
		return tui_edit_key(app, key);
	if (app->tour) {
		int m = tui_tour_key(app, key);
		if (m >= 0)
			return m;
	}
	tui_action a = tui_keymap_lookup(app->cur, key);
	if (a == ACT_NONE)
		return 0;
	if (a <= ACT_OPEN_PRESET)
		return global_action(app, a, key);
	if (too_small())
		return 0;
	return app->screens[app->cur]->action(app, app->st[app->cur], a);
}

/* ------------------------------------------------------------ loop */

static bool any_busy(tui_app *app)
{
	for (int i = 0; i < app->n_screens; i++)
		if (app->screens[i]->busy && app->screens[i]->busy(app->st[i]))
			return true;
	return false;
}

static int poll_all(tui_app *app)
{
	int mask = 0;
	for (int i = 0; i < app->n_screens; i++)
		if (app->screens[i]->poll)
			mask |= app->screens[i]->poll(app, app->st[i]);
	return mask;
}

typedef struct {
	tui_term *term;
	tui_script *script; /* NULL: interactive                         */
	FILE *profile;      /* per-key timings, or NULL                  */
} loop_io;

#define KEY_NONE (-2)
#define KEY_EOF (-3)

/* The next key: from the terminal (blocking, or 100 ms while busy), or
 * from the script once every background job has finished. */
static int next_key(tui_app *app, loop_io *io)
{
	if (!io->script) {
		timeout(any_busy(app) ? 100 : -1);
		int ch = getch();
		return ch == ERR ? KEY_NONE : ch;
	}
	if (any_busy(app)) {
		usleep(10000);
		return KEY_NONE;
	}
	if (io->script->pos >= io->script->n)
		return KEY_EOF;
	tui_step st = io->script->steps[io->script->pos++];
	if (st.kind == TUI_STEP_WAIT)
		return KEY_NONE;
	if (st.kind == TUI_STEP_RESIZE) {
		tui_term_resize(io->term, st.cols, st.lines);
		return KEY_RESIZE;
	}
	return st.key;
}

static void update_current(tui_app *app)
{
	const tui_screen_ops *ops = app->screens[app->cur];
	if (ops->update && !too_small())
		ops->update(app, app->st[app->cur]);
}

static void run_loop(tui_app *app, loop_io *io)
{
	int mask = TUI_REDRAW;
	for (;;) {
		update_current(app);
		if (mask & (TUI_REDRAW | TUI_RESIZE))
			draw_all(app);
		int key = next_key(app, io);
		if (key == KEY_EOF)
			break;
		if (key == KEY_NONE) {
			mask = poll_all(app);
			continue;
		}
		double t0 = now_ms();
		mask = dispatch(app, key);
		if (mask & TUI_QUIT)
			break;
		if (io->profile) {
			update_current(app);
			draw_all(app);
			fprintf(io->profile, "key %d screen %s %.2f ms\n", key,
				app->screens[app->cur]->name, now_ms() - t0);
			mask = 0;
		}
	}
}

/* ----------------------------------------------------------- setup */

void fs_tui_opts_default(fs_tui_opts *o)
{
	*o = (fs_tui_opts){ .cols = 100, .lines = 30 };
}

static int check_opts(const fs_tui_opts *in, options *o)
{
	o->o = *in;
	if (o->o.dump && !o->o.keys)
		return fprintf(stderr, "flightstand: tui: --dump needs --keys\n"), FS_EXIT_BAD_INPUT;
	o->preset = in->preset ? in->preset : "presets/kroeger-ch7.yaml";
	o->profile = getenv("FS_TUI_PROFILE");
	return FS_EXIT_OK;
}

static bool utf8_locale(void)
{
	const char *cs = nl_langinfo(CODESET);
	return cs && (!strcmp(cs, "UTF-8") || !strcmp(cs, "utf8"));
}

static bool create_screens(tui_app *app)
{
	app->n_screens = tui_screen_count();
	for (int i = 0; i < app->n_screens; i++) {
		app->screens[i] = tui_screens[i];
		app->st[i] = tui_screens[i]->create(app);
		if (!app->st[i])
			return false;
	}
	return true;
}

static void destroy_screens(tui_app *app)
{
	for (int i = 0; i < app->n_screens; i++)
		if (app->screens[i] && app->st[i])
			app->screens[i]->destroy(app->st[i]);
}

int tui_screen_find(const char *name)
{
	for (int i = 0; tui_screens[i]; i++)
		if (!strcmp(tui_screens[i]->name, name))
			return i;
	return -1;
}

bool tui_load_preset(tui_app *app, const char *path, const char *const *sets,
		     int n, const char *save_as)
{
	if (any_busy(app)) {
		tui_msg(app, true, "%s: wait for the work running to finish (or cancel it)",
			path);
		return false;
	}
	fs_config *cfg = malloc(sizeof *cfg);
	if (!cfg) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	fs_error err;
	fs_error_clear(&err);
	fs_overrides ov = {sets, n, NULL, NULL};
	if (fs_overrides_load(path, &ov, cfg, &err)) {
		tui_msg(app, true, "%s", err.msg);
		free(cfg);
		return false;
	}
	destroy_screens(app);
	memset(app->st, 0, sizeof app->st);
	app->cfg = *cfg;
	free(cfg);
	snprintf(app->path, sizeof app->path, "%s", save_as ? save_as : path);
	app->modified = false;
	app->gen++;
	tui_mark_saved(app);
	tui_undo_clear(app);
	app->n_undo = app->n_redo = 0;
	if (!create_screens(app)) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	tui_msg(app, false, "%s", app->cfg.name[0] ? app->cfg.name : path);
	if (!save_as && !tui_recent_add(app, path, &err))
		tui_msg(app, true, "%s (recent presets not kept: %s)",
			app->cfg.name[0] ? app->cfg.name : path, err.msg);
	return true;
}

/* Loads the preset, the script and the screens; an exit code or 0. */
static int prepare(tui_app *app, const options *o, tui_script *script)
{
	fs_error err;
	fs_error_clear(&err);
	fs_overrides ov = { o->o.sets, o->o.n_sets, NULL, o->o.integrator };
	fs_status st = fs_overrides_load(o->preset, &ov, &app->cfg, &err);
	if (st)
		return fprintf(stderr, "flightstand: %s\n", err.msg), fs_status_exit_code(st);
	snprintf(app->path, sizeof app->path, "%s", o->preset);
	tui_mark_saved(app);
	char msg[600];
	if (o->o.keys && !tui_script_load(o->o.keys, script, msg, sizeof msg))
		return fprintf(stderr, "flightstand: %s\n", msg), FS_EXIT_BAD_INPUT;
	app->ascii = o->o.ascii || !utf8_locale();
	tui_draw_set_ascii(app->ascii);
	app->scripted = o->o.keys != NULL;
	tui_msg(app, false, "%s%s", app->cfg.name[0] ? app->cfg.name : "preset loaded",
		app->ascii && !o->o.ascii ? " (not a UTF-8 locale: ASCII charts)" : "");
	if (!tui_recent_add(app, o->preset, &err))
		tui_msg(app, true, "recent presets not kept: %s", err.msg);
	if (!create_screens(app))
		return fprintf(stderr, "flightstand: out of memory\n"), FS_EXIT_FAILURE;
	if (o->o.tour && !tui_tour_start(app, o->o.tour, o->o.tour_step))
		return fprintf(stderr, "flightstand: %s\n", app->msg), FS_EXIT_BAD_INPUT;
	return FS_EXIT_OK;
}

static int run_tui(tui_app *app, const options *o, tui_script *script)
{
	char msg[256];
	loop_io io = {NULL, o->o.keys ? script : NULL, NULL};
	io.term = o->o.keys ? tui_term_open_virtual(o->o.cols, o->o.lines, &app->color, msg, sizeof msg)
			  : tui_term_open(&app->color, msg, sizeof msg);
	if (!io.term)
		return fprintf(stderr, "flightstand: tui: %s\n", msg), FS_EXIT_FAILURE;
	/* the profile log is appended to through the safe write too */
	fs_safefile *prof = NULL;
	fs_error perr;
	if (o->profile && fs_safefile_open(o->profile, FS_SAFEFILE_APPEND, &prof, &perr) == FS_OK)
		io.profile = fs_safefile_stream(prof);
	run_loop(app, &io);
	bool dumped = !o->o.dump || tui_term_dump(o->o.dump);
	tui_term_close(&io.term);
	bool logged = !o->profile || (prof && fs_safefile_commit(&prof, &perr) == FS_OK);
	if (!logged)
		return fprintf(stderr, "flightstand: %s\n", perr.msg), 3;
	if (!dumped)
		return fprintf(stderr, "flightstand: %s: cannot write the dump\n", o->o.dump), FS_EXIT_FAILURE;
	return FS_EXIT_OK;
}

int fs_tui_run(const fs_tui_opts *in)
{
	options o;
	int rc = check_opts(in, &o);
	if (rc)
		return rc;
	setlocale(LC_ALL, "");
	tui_app *app = calloc(1, sizeof *app);
	tui_script script = {NULL, 0, 0};
	if (!app)
		return fprintf(stderr, "flightstand: out of memory\n"), FS_EXIT_FAILURE;
	rc = prepare(app, &o, &script);
	if (!rc)
		rc = run_tui(app, &o, &script);
	destroy_screens(app);
	tui_tour_free(app);
	tui_undo_clear(app);
	free(app->saved);
	tui_script_clear(&script);
	free(app);
	return rc;
}
