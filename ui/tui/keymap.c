/*
 * keymap.c - the key bindings as data: the global key table and each
 * screen's own (tui_screen_ops.keys) both bind keys to actions
 * (tui_keymap_lookup) and write the help screen, the screens table gives
 * the screen keys, and the key names the scripted mode reads
 * (tui_key_parse) live here, so that a script, the help and the
 * dispatcher can never disagree.
 */
#include <stdio.h>
#include <string.h>

#include "tui/tui.h"

#define CTRL(c) ((c) & 0x1f)

/* The keys every screen shares; each screen's own keys are in its file
 * (tui_screen_ops.keys), and F2... / 1... select the screens of the
 * screens table (tui_screen_for_key). */
static const tui_binding global_keys[] = {
	{'?', ACT_HELP, "this help (any key closes it)"},
	{KEY_F(1), ACT_HELP, NULL},
	{CTRL('s'), ACT_SAVE, "save the preset (asks the file name)"},
	{'o', ACT_OPEN_PRESET, "open a preset (Tab completes)"},
	{CTRL('o'), ACT_OPEN_PRESET, NULL},
	{'p', ACT_PLOT, "write the chart to .svg/.png/.pdf"},
	{'u', ACT_UNDO, "undo the last change"},
	{CTRL('r'), ACT_REDO, "redo what was undone"},
	{'q', ACT_QUIT, "quit (asks if there are unsaved edits)"},
	{CTRL('c'), ACT_QUIT, NULL},
	{CTRL('l'), ACT_REDRAW, "redraw the terminal"},
	{0, ACT_NONE, NULL}
};

static tui_action find(const tui_binding *t, int key)
{
	for (; t && t->action != ACT_NONE; t++)
		if (t->key == key)
			return t->action;
	return ACT_NONE;
}

tui_action tui_keymap_lookup(int screen, int key)
{
	tui_action a = find(tui_screens[screen]->keys, key);
	if (a == ACT_NONE && tui_screen_for_key(key) >= 0)
		a = ACT_SCREEN;
	return a != ACT_NONE ? a : find(global_keys, key);
}

/* ------------------------------------------------------------ names */

typedef struct {
	const char *name;
	int key;
} key_entry;

static const key_entry names[] = {
	{"Enter", '\n'}, {"Tab", '\t'}, {"BTab", KEY_BTAB}, {"Esc", 27},
	{"Space", ' '}, {"Up", KEY_UP}, {"Down", KEY_DOWN}, {"Left", KEY_LEFT},
	{"Right", KEY_RIGHT}, {"Home", KEY_HOME}, {"End", KEY_END},
	{"PgUp", KEY_PPAGE}, {"PgDn", KEY_NPAGE}, {"Insert", KEY_IC},
	{"Delete", KEY_DC}, {"Backspace", KEY_BACKSPACE},
};
#define N_NAMES (sizeof names / sizeof names[0])

bool tui_key_parse(const char *name, int *key)
{
	for (size_t i = 0; i < N_NAMES; i++)
		if (!strcmp(name, names[i].name))
			return (*key = names[i].key), true;
	int n;
	if (name[0] == 'F' && sscanf(name + 1, "%d", &n) == 1 && n >= 1 && n <= 12) {
		*key = KEY_F(n);
		return true;
	}
	if (!strncmp(name, "Ctrl-", 5) && name[5] && !name[6]) {
		*key = CTRL(name[5]);
		return true;
	}
	if (name[0] && !name[1]) {
		*key = (unsigned char)name[0];
		return true;
	}
	return false;
}

/* A key's name for the help screen. */
static void key_label(int key, char *buf, size_t n)
{
	for (size_t i = 0; i < N_NAMES; i++)
		if (names[i].key == key) {
			snprintf(buf, n, "%s", names[i].name);
			return;
		}
	if (key == '\r' || key == KEY_ENTER)
		snprintf(buf, n, "Enter");
	else if (key >= KEY_F(1) && key <= KEY_F(12))
		snprintf(buf, n, "F%d", key - KEY_F(0));
	else if (key >= 1 && key < 27)
		snprintf(buf, n, "Ctrl-%c", 'A' + key - 1);
	else
		snprintf(buf, n, "%c", key);
}

/* The keys of entry t[0] and its continuation lines ("Up Down"), each name
 * once; returns the entry after them. */
static const tui_binding *entry_keys(const tui_binding *t, char *buf, size_t n)
{
	buf[0] = '\0';
	do {
		char k[16], pad[20], hay[96];
		key_label(t->key, k, sizeof k);
		snprintf(pad, sizeof pad, " %s ", k);
		snprintf(hay, sizeof hay, " %s ", buf);
		if (!strstr(hay, pad)) {
			size_t l = strlen(buf);
			snprintf(buf + l, n - l, "%s%s", l ? " " : "", k);
		}
		t++;
	} while (t->action != ACT_NONE && !t->help);
	return t;
}

/* One entry of the help: its keys and what they do. */
typedef struct {
	char keys[64];
	char help[128];
} help_entry;

#define HELP_MAX 64

/* The entries of a key table appended to e[*n]. */
static void help_collect(const tui_binding *t, help_entry *e, int *n)
{
	while (t && t->action != ACT_NONE && *n < HELP_MAX) {
		if (!t->help) {
			t++;
			continue;
		}
		const char *help = t->help;
		t = entry_keys(t, e[*n].keys, sizeof e[*n].keys);
		snprintf(e[*n].help, sizeof e[*n].help, "%s", help);
		(*n)++;
	}
}

/* The screen keys, one entry a screen of the screens table. */
static void help_screens(help_entry *e, int *n)
{
	for (int i = 0; tui_screens[i] && *n < HELP_MAX; i++, (*n)++) {
		snprintf(e[*n].keys, sizeof e[*n].keys, "F%d %d", i + 2, i + 1);
		snprintf(e[*n].help, sizeof e[*n].help, "%s screen", tui_screens[i]->name);
	}
}

/* The rows an entry takes in a column of width w with keys in kw: both
 * sides wrap at words. */
static int entry_rows(const help_entry *e, int w, int kw)
{
	int a = tui_wrap_rows(kw - 1, e->keys), b = tui_wrap_rows(w - kw, e->help);
	return a > b ? a : b;
}

/* Draws a column of entries from row r.y under its title; entries that do
 * not fit are counted in a "more" row. */
static void help_column(tui_app *app, tui_rect r, const char *title,
			const help_entry *e, int n, int kw)
{
	int y = r.y, end = r.y + r.h;
	tui_print(y++, r.x, r.w, A_BOLD, "%s", title);
	for (int i = 0; i < n; i++) {
		int need = entry_rows(&e[i], r.w, kw);
		int room = end - y - (i < n - 1 ? 1 : 0); /* a row for the mark */
		if (need > room) {
			tui_print(y < end ? y : end - 1, r.x, r.w, 0,
				  "%s %d more keys",
				  app->ascii ? "..." : "\u2026", n - i);
			return;
		}
		tui_print_wrap(y, r.x, kw - 1, need, A_BOLD | tui_color(app, TUI_C_TITLE), e[i].keys);
		tui_print_wrap(y, r.x + kw, r.w - kw, need, 0, e[i].help);
		y += need;
	}
}

/* The keys' column: the widest keys of either column and a blank, at
 * most a third of a column (wider keys wrap). */
static int keys_width(const help_entry *a, int na, const help_entry *b, int nb, int w)
{
	int kw = 10;
	for (int i = 0; i < na + nb; i++) {
		int c = tui_text_cols(i < na ? a[i].keys : b[i - na].keys) + 2;
		kw = c > kw ? c : kw;
	}
	return kw > w / 3 ? w / 3 : kw;
}

void tui_keymap_draw_help(tui_app *app, int screen, tui_rect r)
{
	help_entry own[HELP_MAX], every[HELP_MAX]; /* 24 kB: fine on the stack */
	int n_own = 0, n_every = 0;
	help_collect(tui_screens[screen]->keys, own, &n_own);
	help_screens(every, &n_every);
	help_collect(global_keys, every, &n_every);
	if (n_every < HELP_MAX) {
		snprintf(every[n_every].keys, sizeof every[0].keys, "? t");
		snprintf(every[n_every++].help, sizeof every[0].help, "the guided tour (> < T Esc)");
	}
	const char *editor = "Editor: Enter accepts, Esc cancels, Tab completes, "
			     "Left/Right/Home/End move, Ctrl-U clears.";
	int fh = tui_wrap_rows(r.w, editor);
	fh = fh > 2 ? 2 : fh;
	int half = r.w / 2;
	tui_rect left = {r.y, r.x, r.h - fh - 1, half - 1};
	tui_rect right = {r.y, r.x + half + 1, r.h - fh - 1, r.w - half - 1};
	int kw = keys_width(own, n_own, every, n_every, left.w);
	char title[64];
	snprintf(title, sizeof title, "On the %s screen", tui_screens[screen]->name);
	help_column(app, left, title, own, n_own, kw);
	help_column(app, right, "Everywhere", every, n_every, kw);
	tui_print_wrap(r.y + r.h - fh, r.x, r.w, fh, 0, editor);
}
