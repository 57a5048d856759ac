/*
 * keymap.c - the key bindings as data: one table that both binds keys to
 * actions (tui_keymap_lookup) and writes the help screen, plus the key
 * names the scripted mode reads (tui_key_parse), so that a script, the help
 * and the dispatcher can never disagree.
 */
#include <stdio.h>
#include <string.h>

#include "tui.h"

#define CTRL(c) ((c) & 0x1f)

typedef struct {
	int key;
	int scope;        /* screen index or TUI_SCOPE_GLOBAL               */
	tui_action action;
	const char *help; /* NULL: a second key of the entry before        */
} binding;

/* Screen indices: 0 model, 1 stabilizer, 2 thrust, 3 run, 4 sweep,
 * 5 stability (the order of tui.c's screen list). */
static const binding bindings[] = {
	{KEY_F(2), TUI_SCOPE_GLOBAL, ACT_SCREEN1, "Model screen"},
	{'1', TUI_SCOPE_GLOBAL, ACT_SCREEN1, NULL},
	{KEY_F(3), TUI_SCOPE_GLOBAL, ACT_SCREEN2, "Stabilizer screen"},
	{'2', TUI_SCOPE_GLOBAL, ACT_SCREEN2, NULL},
	{KEY_F(4), TUI_SCOPE_GLOBAL, ACT_SCREEN3, "Thrust screen"},
	{'3', TUI_SCOPE_GLOBAL, ACT_SCREEN3, NULL},
	{KEY_F(5), TUI_SCOPE_GLOBAL, ACT_SCREEN4, "Run screen"},
	{'4', TUI_SCOPE_GLOBAL, ACT_SCREEN4, NULL},
	{KEY_F(6), TUI_SCOPE_GLOBAL, ACT_SCREEN5, "Sweep screen"},
	{'5', TUI_SCOPE_GLOBAL, ACT_SCREEN5, NULL},
	{KEY_F(7), TUI_SCOPE_GLOBAL, ACT_SCREEN6, "Stability screen"},
	{'6', TUI_SCOPE_GLOBAL, ACT_SCREEN6, NULL},
	{'?', TUI_SCOPE_GLOBAL, ACT_HELP, "this help (any key closes it)"},
	{KEY_F(1), TUI_SCOPE_GLOBAL, ACT_HELP, NULL},
	{CTRL('s'), TUI_SCOPE_GLOBAL, ACT_SAVE, "save the preset (asks the file name)"},
	{'q', TUI_SCOPE_GLOBAL, ACT_QUIT, "quit (asks if there are unsaved edits)"},
	{CTRL('c'), TUI_SCOPE_GLOBAL, ACT_QUIT, NULL},
	{CTRL('l'), TUI_SCOPE_GLOBAL, ACT_REDRAW, "redraw the terminal"},

	{KEY_UP, 0, ACT_UP, "move the cursor"},
	{KEY_DOWN, 0, ACT_DOWN, NULL},
	{KEY_LEFT, 0, ACT_LEFT, NULL},
	{KEY_RIGHT, 0, ACT_RIGHT, NULL},
	{'\t', 0, ACT_NEXT, "next table (masses, links, motor/strut)"},
	{KEY_BTAB, 0, ACT_PREV, "previous table"},
	{'\n', 0, ACT_EDIT, "edit the cell (Esc cancels)"},
	{'\r', 0, ACT_EDIT, NULL},
	{KEY_ENTER, 0, ACT_EDIT, NULL},
	{KEY_IC, 0, ACT_INSERT, "add a mass (linked to this one) or a link"},
	{KEY_DC, 0, ACT_DELETE, "delete the row"},

	{KEY_UP, 1, ACT_UP, "select a field"},
	{KEY_DOWN, 1, ACT_DOWN, NULL},
	{'\n', 1, ACT_EDIT, "edit the field"},
	{'\r', 1, ACT_EDIT, NULL},
	{KEY_ENTER, 1, ACT_EDIT, NULL},

	{KEY_UP, 2, ACT_UP, "select a field"},
	{KEY_DOWN, 2, ACT_DOWN, NULL},
	{'\n', 2, ACT_EDIT, "edit the field"},
	{'\r', 2, ACT_EDIT, NULL},
	{KEY_ENTER, 2, ACT_EDIT, NULL},
	{'o', 2, ACT_OPEN, "open a CSV/RASP file (Tab completes)"},

	{'r', 3, ACT_RUN, "run again"},
	{'e', 3, ACT_E_DOWN, "e down one step"},
	{'E', 3, ACT_E_UP, "e up one step"},
	{'f', 3, ACT_F_DOWN, "f down one step"},
	{'F', 3, ACT_F_UP, "f up one step"},
	{'s', 3, ACT_STEP, "step: fine 0.001 / coarse 0.01"},
	{'m', 3, ACT_MODE, "stand, flight, both overlaid"},
	{'+', 3, ACT_ZOOM_IN, "zoom in (time)"},
	{'=', 3, ACT_ZOOM_IN, NULL},
	{'-', 3, ACT_ZOOM_OUT, "zoom out"},
	{'z', 3, ACT_ZOOM_RESET, "whole run"},
	{KEY_LEFT, 3, ACT_LEFT, "pan in time"},
	{KEY_RIGHT, 3, ACT_RIGHT, NULL},
	{KEY_UP, 3, ACT_UP, "select a strip"},
	{KEY_DOWN, 3, ACT_DOWN, NULL},
	{'a', 3, ACT_CH_ADD, "add a channel (Tab completes)"},
	{'x', 3, ACT_CH_DEL, "remove the selected strip"},
	{'\n', 3, ACT_EDIT, "type e and f (\"0.998 1\")"},
	{'\r', 3, ACT_EDIT, NULL},
	{KEY_ENTER, 3, ACT_EDIT, NULL},

	{KEY_UP, 4, ACT_UP, "select a field / grid point"},
	{KEY_DOWN, 4, ACT_DOWN, NULL},
	{KEY_LEFT, 4, ACT_LEFT, NULL},
	{KEY_RIGHT, 4, ACT_RIGHT, NULL},
	{'\t', 4, ACT_NEXT, "fields / results"},
	{'\n', 4, ACT_EDIT, "edit the field"},
	{'\r', 4, ACT_EDIT, NULL},
	{KEY_ENTER, 4, ACT_EDIT, NULL},
	{'r', 4, ACT_RUN, "run the sweep (on all cores)"},
	{'c', 4, ACT_CANCEL, "cancel the sweep"},
	{27, 4, ACT_CANCEL, NULL},
	{'l', 4, ACT_LOAD, "load the selected grid point"},

	{KEY_UP, 5, ACT_UP, "select a field"},
	{KEY_DOWN, 5, ACT_DOWN, NULL},
	{'\n', 5, ACT_EDIT, "edit the field (toggles ZOH)"},
	{'\r', 5, ACT_EDIT, NULL},
	{KEY_ENTER, 5, ACT_EDIT, NULL},
	{'z', 5, ACT_TOGGLE, "toggle the zero-order hold"},
};
#define N_BINDINGS (sizeof bindings / sizeof bindings[0])

tui_action tui_keymap_lookup(int screen, int key)
{
	for (size_t i = 0; i < N_BINDINGS; i++)
		if (bindings[i].scope == screen && bindings[i].key == key)
			return bindings[i].action;
	for (size_t i = 0; i < N_BINDINGS; i++)
		if (bindings[i].scope == TUI_SCOPE_GLOBAL && bindings[i].key == key)
			return bindings[i].action;
	return ACT_NONE;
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

/* The keys of entry i and its continuation lines ("F2 1"), each name
 * once; returns the index after them. */
static size_t entry_keys(size_t i, char *buf, size_t n)
{
	buf[0] = '\0';
	size_t j = i;
	do {
		char k[16], pad[20], hay[96];
		key_label(bindings[j].key, k, sizeof k);
		snprintf(pad, sizeof pad, " %s ", k);
		snprintf(hay, sizeof hay, " %s ", buf);
		if (!strstr(hay, pad)) {
			size_t l = strlen(buf);
			snprintf(buf + l, n - l, "%s%s", l ? " " : "", k);
		}
		j++;
	} while (j < N_BINDINGS && !bindings[j].help);
	return j;
}

/* Draws the entries of one scope in column r from row *y. */
static void help_scope(tui_app *app, int scope, tui_rect r, int *y)
{
	int kw = r.w > 44 ? 12 : 10;
	for (size_t i = 0; i < N_BINDINGS && *y < r.y + r.h;) {
		if (bindings[i].scope != scope || !bindings[i].help) {
			i++;
			continue;
		}
		char keys[64];
		size_t next = entry_keys(i, keys, sizeof keys);
		tui_print(*y, r.x, kw - 1, A_BOLD | tui_color(app, TUI_C_TITLE), "%s", keys);
		tui_print(*y, r.x + kw, r.w - kw, 0, "%s", bindings[i].help);
		(*y)++;
		i = next;
	}
}

void tui_keymap_draw_help(tui_app *app, int screen, tui_rect r)
{
	int half = r.w / 2;
	tui_rect left = {r.y, r.x, r.h - 2, half - 1};
	tui_rect right = {r.y, r.x + half + 1, r.h - 2, r.w - half - 1};
	int y = left.y;
	tui_print(y++, left.x, left.w, A_BOLD, "On the %s screen", app->screens[screen]->name);
	help_scope(app, screen, left, &y);
	y = right.y;
	tui_print(y++, right.x, right.w, A_BOLD, "Everywhere");
	help_scope(app, TUI_SCOPE_GLOBAL, right, &y);
	tui_print(r.y + r.h - 1, r.x, r.w, 0, "Editor: Enter accepts, Esc cancels, Tab "
		  "completes, Left/Right/Home/End move, Ctrl-U clears.");
}
