/*
 * tui.h - the ncurses workbench (docs/tui.md): the application record shared by
 * the main loop and the screens, the screen vtable, the key actions, and the
 * drawing, form, chart and editor helpers the screens use.
 *
 * Shape (docs/design.md §7, "The TUI"): every screen is a const tui_screen_ops in its
 * own file; its handlers return a TUI_* bitmask and never draw; the one main
 * loop in tui.c recomputes (update), draws and handles KEY_RESIZE.  The
 * screens are the rows of one table (screens.c); each carries its own key
 * table, and keymap.c adds the global keys; the tab bar, the screen keys
 * and the help all come from these tables.
 * The TUI computes nothing itself: every number comes from libflightstand.
 */
#ifndef FS_TUI_H
#define FS_TUI_H

#ifndef NCURSES_WIDECHAR
#define NCURSES_WIDECHAR 1
#endif
#include <curses.h>
#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "plot/plot.h"
#include "base/status.h"

/* The options of `flightstand tui` (the CLI's rows fill them). */
#define FS_TUI_MAX_SETS 64
typedef struct {
	const char *preset;      /* NULL: presets/kroeger-ch7.yaml          */
	const char *keys, *dump; /* --keys FILE [--dump FILE]: scripted      */
	const char *integrator;  /* discrete|cvode; NULL: the preset's       */
	bool ascii;
	int cols, lines;         /* the scripted terminal (default 100x30)  */
	const char *sets[FS_TUI_MAX_SETS]; /* --set PATH=VALUE, in order    */
	int n_sets;
	const char *tour;        /* a tour file (tour.h) to walk, or NULL   */
	int tour_step;           /* its step to start at, from 1            */
} fs_tui_opts;

/* The defaults into *o (OUT). */
void fs_tui_opts_default(fs_tui_opts *o);

/* Runs the workbench with o.  Returns a CLI exit code: 0 after a normal
 * quit, 2 for bad options or a preset that does not load (message on
 * stderr, before the terminal is touched), 3 when the terminal cannot be
 * set up. */
int fs_tui_run(const fs_tui_opts *o);

/* ------------------------------------------------------------ masks */

enum {
	TUI_REDRAW = 1 << 0, /* draw the screen again                      */
	TUI_RESIZE = 1 << 1, /* the layout changed (LINES/COLS)            */
	TUI_QUIT = 1 << 2    /* leave the main loop                        */
};

#define TUI_MIN_COLS 80
#define TUI_MIN_LINES 24
/* At most this many screens: F2 ... F10 and the digits 1 ... 9 select them. */
#define TUI_MAX_SCREENS 9
/* The largest terminal the TUI lays out (scripted sizes past these are
 * refused; a real terminal past them shows "terminal too large"). */
#define TUI_MAX_COLS 1000
#define TUI_MAX_LINES 500

/* ---------------------------------------------------------- actions */

/* What a key does: the global table in keymap.c and each screen's own key
 * table map keys to these.  A screen with actions no other screen has may
 * number them from ACT_SCREEN_OWN up in its own file. */
typedef enum {
	ACT_NONE = 0,
	/* global (the screen keys F2... and 1... come from the screens table) */
	ACT_SCREEN, ACT_HELP, ACT_SAVE, ACT_PLOT, ACT_UNDO, ACT_REDO, ACT_QUIT,
	ACT_REDRAW, ACT_OPEN_PRESET, /* the last global one */
	/* shared by screens */
	ACT_UP, ACT_DOWN, ACT_LEFT, ACT_RIGHT, ACT_PGUP, ACT_PGDN, ACT_HOME, ACT_END,
	ACT_NEXT, ACT_PREV, ACT_EDIT, ACT_INSERT, ACT_DELETE,
	/* run */
	ACT_RUN, ACT_E_DOWN, ACT_E_UP, ACT_F_DOWN, ACT_F_UP, ACT_STEP, ACT_MODE,
	ACT_ZOOM_IN, ACT_ZOOM_OUT, ACT_ZOOM_RESET, ACT_CH_ADD, ACT_CH_DEL,
	/* sweep, thrust, stability */
	ACT_CANCEL, ACT_LOAD, ACT_OPEN, ACT_TOGGLE,
	ACT_SCREEN_OWN = 64
} tui_action;

/* One key binding of a key table (a screen's own, or the global one). */
typedef struct {
	int key;
	tui_action action;
	const char *help; /* NULL: a second key of the entry before         */
} tui_binding;

/* ---------------------------------------------------------- geometry */

typedef struct {
	int y, x, h, w;
} tui_rect;

/* ------------------------------------------------------------ editor */

struct tui_app;

/* Completion: given the text typed, replace it in buf (capacity n) with
 * the longest unambiguous extension; may set the app message to list the
 * candidates.  st is the current screen's state. */
typedef void (*tui_complete_fn)(struct tui_app *app, void *st, char *buf,
				size_t n);

#define TUI_EDIT_MAX 256
#define TUI_RECENT_MAX 8

typedef struct {
	bool active;
	char prompt[200];
	char buf[TUI_EDIT_MAX];
	int len, cur;
	int tag;                 /* screen's meaning of the edit           */
	tui_complete_fn complete;
} tui_edit;

/* ------------------------------------------------------------ screen */

typedef struct tui_screen_ops {
	const char *name;  /* tab label                                   */
	/* The screen's own keys, looked up before the global ones and
	 * listed first in its help; ends with { 0, ACT_NONE, NULL }. */
	const tui_binding *keys;
	/* Allocates the screen's state (NULL on failure). */
	void *(*create)(struct tui_app *app);
	void (*destroy)(void *st);
	/* Recomputes from the core when the configuration changed (app->gen)
	 * or the screen's own inputs did; never draws. */
	void (*update)(struct tui_app *app, void *st);
	/* Draws into r of stdscr; no computation beyond formatting. */
	void (*draw)(struct tui_app *app, void *st, tui_rect r);
	/* A bound key; returns a TUI_* mask. */
	int (*action)(struct tui_app *app, void *st, tui_action a);
	/* The editor's text as typed (NULL: no live preview) and accepted. */
	void (*edit_change)(struct tui_app *app, void *st, int tag, const char *text);
	int (*edit_done)(struct tui_app *app, void *st, int tag, const char *text);
	/* The chart on show as a figure for the plot key (NULL: no chart);
	 * fills *fig, whose data stay the screen's until its next update;
	 * false when there is nothing to draw yet.  title is the preset's. */
	bool (*plot)(struct tui_app *app, void *st, plot_figure *fig);
	/* Background work: busy (NULL = never) and a poll returning a mask. */
	bool (*busy)(void *st);
	int (*poll)(struct tui_app *app, void *st);
} tui_screen_ops;

/* The screens table (screens.c), in tab order, NULL-terminated: the tab
 * bar, the screen keys (F2 + i, '1' + i), the help and the main loop all
 * read it.  A new screen is its screen_NAME.c (a const tui_screen_ops
 * tui_screen_NAME with its key table) plus its row there. */
extern const tui_screen_ops *const tui_screens[];

/* How many rows tui_screens has. */
int tui_screen_count(void);

/* The screen a key selects (F2 + i or '1' + i), or -1. */
int tui_screen_for_key(int key);

/* ------------------------------------------------------------- app */

#define TUI_UNDO_MAX 32

/* One step of the undo or redo history: the configuration before (undo)
 * or after (redo) a change, and what the change was. */
typedef struct {
	fs_config *cfg;
	char what[160];
} tui_undo_step;

typedef struct tui_app {
	fs_config cfg;              /* the configuration being edited       */
	char path[FS_PATH_MAX];     /* the preset it came from              */
	bool modified;
	unsigned long gen;          /* bumped by every accepted change      */
	char msg[320];              /* last message (status line)           */
	bool msg_error;
	bool ascii, color, scripted;
	int cur;                    /* current screen                       */
	int n_screens;              /* rows of tui_screens                  */
	const tui_screen_ops *screens[TUI_MAX_SCREENS];
	void *st[TUI_MAX_SCREENS];
	tui_edit edit;
	bool help, quit_ask;
	/* a yes/no question (tui_confirm): y calls confirm_fn(app, confirm_st) */
	void (*confirm_fn)(struct tui_app *app, void *st);
	void *confirm_st;
	tui_undo_step undo[TUI_UNDO_MAX], redo[TUI_UNDO_MAX];
	int n_undo, n_redo;
	int cursor_y, cursor_x;     /* where the editor wants the cursor    */
	struct tui_tour *tour;      /* the guided tour on show, or NULL     */
	char tour_path[FS_PATH_MAX]; /* the last tour opened ("": none)     */
	fs_config *saved;           /* the configuration as loaded or last
				       saved: an undo back to it is unmodified */
	char save_ask[FS_PATH_MAX]; /* a save waiting for its y (a shipped
				       preset it would replace)            */
	/* the presets opened last, newest first (recent.c), for the open
	   prompt's Up and Down; recent_at: the one in the editor, -1 none */
	char recent[TUI_RECENT_MAX][FS_PATH_MAX];
	int n_recent, recent_at;
} tui_app;

/* Colour pairs (used only when app->color). */
enum {
	TUI_C_TAB = 1, TUI_C_STATUS, TUI_C_ERROR, TUI_C_OK, TUI_C_TITLE,
	TUI_C_S1, TUI_C_S2, TUI_C_S3, TUI_C_S4, TUI_C_MARK,
	TUI_C_HEAT0 /* .. TUI_C_HEAT0 + TUI_HEAT_LEVELS - 1 */
};
#define TUI_HEAT_LEVELS 6

/* ---------------------------------------------------- tui.c helpers */

/* Sets the status message (printf-style); error marks it as a refusal. */
void tui_msg(tui_app *app, bool error, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 3, 4)))
#endif
	;

/* Asks a yes/no question on the status line (printf-style, "(y/n)" is
 * added); y calls fn(app, st), any other key cancels. */
void tui_confirm(tui_app *app, void (*fn)(tui_app *app, void *st), void *st,
		 const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 4, 5)))
#endif
	;

/* The editor's accepted text for the TUI's own edits (tag < 0: the save
 * prompt); returns a TUI_* mask. */
int tui_global_edit_done(tui_app *app, int tag, const char *text);

/* Replaces the configuration with the preset at path and the overrides
 * sets[0..n) (fs_overrides_load), every screen made afresh, the undo
 * history cleared; the preset's saves go to save_as (NULL: path).  Refused
 * with a message while a screen has work running; on a bad preset the old
 * configuration stays.  True when loaded. */
/* The recent presets (recent.c): load the list into app; put preset first
 * (its absolute path) and write the list back, false with err when the
 * write failed.  Nothing when there is no list to use (a scripted TUI
 * without FS_RECENT_FILE). */
void tui_recent_load(tui_app *app);
bool tui_recent_add(tui_app *app, const char *preset, fs_error *err);

bool tui_load_preset(tui_app *app, const char *path, const char *const *sets,
		     int n, const char *save_as);
/* The screen named name (a tab's label), or -1. */
int tui_screen_find(const char *name);

/* ---------------------------------------------------- tui_tour.c */

/* The guided tour (tour.h, docs/tour.md) over the workbench: a panel
 * under the current screen with the step's figure, caption, what to look
 * at and the keys that show it; > and < walk the steps, T replays the
 * step (its preset afresh), Esc leaves the tour.  Each step loads its
 * preset with tui_load_preset, saving to a copy (tour-NN-NAME.yaml in the
 * working directory), never to the shipped file. */
/* Opens the tour at path on step (from 1); false with a message. */
bool tui_tour_start(tui_app *app, const char *path, int step);
/* A key while the tour is on show: a TUI_* mask, or -1 when the key is not
 * the tour's. */
int tui_tour_key(tui_app *app, int key);
/* The panel's rows for a body of h rows (0 without a tour). */
int tui_tour_height(const tui_app *app, int h);
/* Draws the panel into r. */
void tui_tour_draw(tui_app *app, tui_rect r);
/* Frees the tour. */
void tui_tour_free(tui_app *app);

/* ---------------------------------------------------- keymap.c */

/* The action bound to key on screen `screen`: its own key table first,
 * then ACT_SCREEN for a screen key (tui_screen_for_key), then the global
 * table; ACT_NONE when unbound. */
tui_action tui_keymap_lookup(int screen, int key);
/* Parses a script key name ("F2", "Enter", "Ctrl-S", "q", ...) into a
 * curses key code; false when unknown. */
bool tui_key_parse(const char *name, int *key /* OUT */);
/* Draws the help for screen into r: its bindings, then the global ones. */
void tui_keymap_draw_help(tui_app *app, int screen, tui_rect r);

/* ---------------------------------------------------- apply.c */

/* Applies "PATH=VALUE" to a copy of the configuration with fs_preset_set
 * and fs_preset_finish; adopts it on success (modified, gen bumped, a
 * message), otherwise keeps the old configuration and shows the core's
 * message.  Returns true when adopted. */
bool tui_apply_set(tui_app *app, const char *assignment);
/* printf-style tui_apply_set. */
bool tui_apply_setf(tui_app *app, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 2, 3)))
#endif
	;
/* Finishes cand (an edited copy) and adopts it as tui_apply_set does;
 * what names the change for the message.  Every adopted change is one
 * step of the undo history (tui_undo). */
bool tui_apply_config(tui_app *app, fs_config *cand, const char *what);
/* Undoes (redoes) the last change: the configuration before (after) it
 * comes back exactly; a message says which change.  False when there is
 * nothing to undo (redo). */
bool tui_undo(tui_app *app);
bool tui_redo(tui_app *app);
/* Frees the undo and redo history. */
void tui_undo_clear(tui_app *app);
/* Records the configuration as the saved one (after a load or a save). */
void tui_mark_saved(tui_app *app);

/* ---------------------------------------------------- fieldtext.c */

/* The value of a field by its fs_preset_set path, as text (numbers with
 * %.6g, enums by name, masses by name); "?" when unknown. */
void tui_field_text(const fs_config *cfg, const char *path, char *buf, size_t n);
/* As tui_field_text with 15 significant digits: the editor's starting
 * text, so that accepting it unchanged keeps the value. */
void tui_field_edit_text(const fs_config *cfg, const char *path, char *buf,
			 size_t n);
/* The unit of a unit class ("mass", "force", "force/length", "length",
 * ...) in the model's unit system; other strings are returned as given. */
const char *tui_unit(const fs_config *cfg, const char *cls);
/* The enum names a path accepts (NULL-terminated) or NULL. */
const char *const *tui_field_choices(const char *path);
/* " (a|b|c)": the choices of path for a prompt, or of the vehicle's masses
 * (and "ground" with ground) for a mass path; "" when it has none. */
void tui_choices_hint(const fs_config *cfg, const char *path, bool ground,
		      char *buf, size_t n);

/* ---------------------------------------------------- draw.c */

/* Prints at (y, x) within w display columns; a text that does not fit
 * ends in the cut mark (tui_draw_set_ascii) instead of being cut silently,
 * placed after the last blank shown so that no word or number is cut
 * (a text without a blank is cut where it reaches w). */
/* The cut mark of tui_print: '~' in --ascii mode, else the ellipsis. */
void tui_draw_set_ascii(bool ascii);
void tui_print(int y, int x, int w, attr_t attr, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;
/* A frame with a title; Unicode box lines, or +-| with app->ascii. */
void tui_box(tui_app *app, tui_rect r, const char *title);
/* The inside of a framed rect. */
tui_rect tui_inner(tui_rect r);
/* A colour pair's attribute, or 0 without colours. */
attr_t tui_color(const tui_app *app, int pair);
/* Puts one wide character (a braille cell, a box line). */
void tui_put_wc(int y, int x, wchar_t wc, attr_t attr);
/* Formats v with %.*g and sig significant digits into buf ("-" for NaN). */
const char *tui_num(char *buf, size_t n, double v, int sig);
/* The display columns of a UTF-8 text. */
int tui_text_cols(const char *s);
/* v and its unit (" unit"; none when unit is NULL or "") in at most w
 * display columns: sig significant digits, or as many fewer as it takes to
 * fit (the exponent shortened, "1.5e-4", before a digit goes); when not
 * even one digit fits, the cut mark alone.  Returns buf. */
const char *tui_num_fit(char *buf, size_t n, double v, int sig, const char *unit,
			int w);
/* Draws text from (y, x) in rows of at most w columns, broken at blanks
 * (a word longer than w is split), in at most rows rows; a text that needs
 * more ends its last row in the cut mark.  Returns the rows drawn. */
int tui_print_wrap(int y, int x, int w, int rows, attr_t a, const char *text);
/* The rows text needs wrapped at w columns (tui_print_wrap). */
int tui_wrap_rows(int w, const char *text);
/* A row "label value unit" in w columns, the last one left blank (a row
 * that fills its box is never taken for a cut one): label in lw columns,
 * v (tui_num_fit, sig digits at most) in a column of vw, narrower when
 * the unit would not fit, then the unit. */
void tui_num_row(int y, int x, int w, attr_t a, const char *label, int lw,
		 double v, int sig, const char *unit, int vw);
/* A list of n rows in h rows keeping row sel on show: sets *first and
 * returns how many rows to draw, one fewer than h when they do not all
 * fit, for tui_list_more's mark under them. */
int tui_list_window(int n, int h, int sel, int *first /* OUT */);
/* The "more" mark under a list window (nothing when all n are shown):
 * "... rows a-b of n, more below" (above, above and below). */
void tui_list_more(int y, int x, int w, attr_t a, int first, int shown, int n);

/* A form row: label, value, unit; highlighted when selected. */
typedef struct {
	const char *label;
	const char *path; /* fs_preset_set path, or NULL (screen-local)      */
	const char *unit; /* unit class for tui_unit                         */
} tui_field;

/* Draws fields[0..n-1] in r with values from the configuration (or, for
 * a NULL path, from local[i]); selected is highlighted when focus. */
void tui_form_draw(tui_app *app, tui_rect r, const tui_field *fields, int n,
		   const char *const *local, int selected, bool focus);

/* ---------------------------------------------------- edit.c */

/* Starts the line editor with a prompt and initial text; its keys go to
 * it until Enter (the screen's edit_done) or Esc. */
void tui_edit_begin(tui_app *app, int tag, const char *initial,
		    tui_complete_fn complete, const char *fmt, ...)
#if defined(__GNUC__)
	__attribute__((format(printf, 5, 6)))
#endif
	;
/* One key into the active editor; returns a TUI_* mask. */
int tui_edit_key(tui_app *app, int key);
/* Draws the editor into the status row y. */
void tui_edit_draw(tui_app *app, int y);
/* Completion of file paths (readdir of the typed directory). */
void tui_complete_path(tui_app *app, void *st, char *buf, size_t n);
/* Completion from a word list (NULL-terminated) into buf. */
void tui_complete_words(tui_app *app, char *buf, size_t n,
			const char *const *words);

/* ---------------------------------------------------- chart.c */

typedef struct {
	const double *x, *y; /* n points, x[i * stride], y[i * stride]       */
	size_t n, stride;
	int color;           /* colour pair (TUI_C_S1 ...)                    */
	char glyph;          /* ASCII mode point glyph                        */
} tui_series;

typedef struct {
	double xmin, xmax, ymin, ymax; /* ymin >= ymax: from the data       */
	bool xlog;                     /* log10 x axis (x > 0)               */
	bool x_labels;                 /* tick labels under the plot         */
	const char *ylabel;            /* unit shown above the y labels      */
	const char *xlabel;
} tui_axes;

/* Maps data to cells after tui_chart_lines: plot area and ranges used. */
typedef struct {
	tui_rect plot;
	double xmin, xmax, ymin, ymax;
	bool xlog;
	int sx, sy; /* dots per cell */
} tui_chart_map;

/* Line chart of n series in r (y labels on the left, x labels under it
 * when ax->x_labels); returns the mapping for markers. */
tui_chart_map tui_chart_lines(tui_app *app, tui_rect r, const tui_series *s,
			      int n, const tui_axes *ax);
/* While on, without colours, the line charts draw series 1, 2, ... as
 * their glyphs (series 0 stays braille), so overlaid runs stay apart. */
void tui_chart_glyphs(bool on);
/* The cell of (x, y) in a chart; false when outside. */
bool tui_chart_cell(const tui_chart_map *m, double x, double y, int *cy /* OUT */,
		    int *cx /* OUT */);
/* Heat map of z[iy * nx + ix] in r: rows iy (labelled with yv[iy]) top
 * down, columns ix (xv[ix] under the first and last), NaN shown as '?',
 * the cell (cur_y, cur_x) in reverse video, and a legend of the levels
 * from the smallest to the largest finite z on the last row. */
void tui_heatmap(tui_app *app, tui_rect r, const double *z, int nx, int ny,
		 const double *xv, const double *yv, int cur_y, int cur_x);

#endif
