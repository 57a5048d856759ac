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

#include "tui.h"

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

/* One help row: keys in bold, then what they do. */
static void help_row(tui_app *app, tui_rect r, int y, const char *keys,
		     const char *help)
{
	int kw = r.w > 44 ? 12 : 10;
	tui_print(y, r.x, kw - 1, A_BOLD | tui_color(app, TUI_C_TITLE), "%s", keys);
	tui_print(y, r.x + kw, r.w - kw, 0, "%s", help);
}

/* Draws the entries of a key table in column r from row *y. */
static void help_table(tui_app *app, const tui_binding *t, tui_rect r, int *y)
{
	while (t && t->action != ACT_NONE && *y < r.y + r.h) {
		if (!t->help) {
			t++;
			continue;
		}
		char keys[64];
		const tui_binding *next = entry_keys(t, keys, sizeof keys);
		help_row(app, r, (*y)++, keys, t->help);
		t = next;
	}
}

/* The screen keys, one row a screen of the screens table. */
static void help_screens(tui_app *app, tui_rect r, int *y)
{
	for (int i = 0; tui_screens[i] && *y < r.y + r.h; i++) {
		char keys[32], what[48];
		snprintf(keys, sizeof keys, "F%d %d", i + 2, i + 1);
		snprintf(what, sizeof what, "%s screen", tui_screens[i]->name);
		help_row(app, r, (*y)++, keys, what);
	}
}

void tui_keymap_draw_help(tui_app *app, int screen, tui_rect r)
{
	int half = r.w / 2;
	tui_rect left = {r.y, r.x, r.h - 2, half - 1};
	tui_rect right = {r.y, r.x + half + 1, r.h - 2, r.w - half - 1};
	int y = left.y;
	tui_print(y++, left.x, left.w, A_BOLD, "On the %s screen", tui_screens[screen]->name);
	help_table(app, tui_screens[screen]->keys, left, &y);
	y = right.y;
	tui_print(y++, right.x, right.w, A_BOLD, "Everywhere");
	help_screens(app, right, &y);
	help_table(app, global_keys, right, &y);
	if (y < right.y + right.h)
		help_row(app, right, y++, "? t", "the guided tour (> < T Esc)");
	tui_print(r.y + r.h - 1, r.x, r.w, 0, "Editor: Enter accepts, Esc cancels, Tab "
		  "completes, Left/Right/Home/End move, Ctrl-U clears.");
}
