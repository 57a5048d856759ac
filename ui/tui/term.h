/*
 * term.h - the terminal under the TUI: the real one, or a virtual one (a
 * pseudo-terminal of a fixed size that nobody watches) for the scripted
 * mode; the key script that drives the scripted mode; and the dump of the
 * screen as plain UTF-8 text, read back from the ncurses window.
 */
#ifndef FS_TUI_TERM_H
#define FS_TUI_TERM_H

#include <stdbool.h>
#include <stddef.h>

typedef struct tui_term tui_term;

/* Opens curses on the process's terminal (stdin/stdout): raw keys (so that
 * Ctrl-S and Ctrl-C reach the TUI), no echo, keypad, colours when
 * has_colors() and NO_COLOR is unset (*color).  NULL when the terminal
 * cannot be set up (message in err). */
tui_term *tui_term_open(bool *color /* OUT */, char *err, size_t n);

/* Opens curses on a new pseudo-terminal of cols x lines whose output is
 * read and discarded by a thread, so that nothing blocks and no real
 * terminal is needed.  NULL on failure (message in err). */
tui_term *tui_term_open_virtual(int cols, int lines, bool *color /* OUT */,
				char *err, size_t n);

/* Changes the size of a virtual terminal (resize_term); the caller then
 * handles it as a KEY_RESIZE. */
void tui_term_resize(tui_term *t, int cols, int lines);

/* Ends curses (the terminal is restored) and frees *t; *t = NULL. */
void tui_term_close(tui_term **t);

/* Writes stdscr's characters to path as UTF-8 text, one line per row,
 * trailing blanks removed.  Returns false (errno set) if it cannot. */
bool tui_term_dump(const char *path);

/* ------------------------------------------------------------ script */

typedef enum { TUI_STEP_KEY, TUI_STEP_RESIZE, TUI_STEP_WAIT } tui_step_kind;

typedef struct {
	tui_step_kind kind;
	int key;          /* curses key code                             */
	int cols, lines;  /* resize                                      */
} tui_step;

typedef struct {
	tui_step *steps;
	size_t n, pos;
} tui_script;

/* Reads a key script: one key name per line (keymap.c names: F2, Enter,
 * Down, Tab, Ctrl-S, q, ...), "text:STRING" for literal text,
 * "resize:COLSxLINES", "wait"; '#' comments and blank lines ignored.
 * false with "FILE:LINE: ..." in err on a bad line or unreadable file. */
bool tui_script_load(const char *path, tui_script *s /* OUT */, char *err,
		     size_t n);
/* Releases what the value owns and zeroes it (NULL-safe contents; a value
 * the caller holds takes T *, handles are freed with T ** and set NULL). */
void tui_script_clear(tui_script *s);

/* Parses "COLSxLINES" with 1 <= COLS <= TUI_MAX_COLS and 1 <= LINES <=
 * TUI_MAX_LINES; false (with why in err) otherwise. */
bool tui_size_parse(const char *s, int *cols, int *lines, char *err, size_t n);

#endif
