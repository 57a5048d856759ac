/*
 * term.c - curses on the real terminal or on a virtual one (a pseudo-
 * terminal opened with posix_openpt, its size set with TIOCSWINSZ, its
 * output drained by a thread), the key script of the scripted mode, and the
 * screen dump read back from stdscr with mvin_wch (never by scraping the
 * terminal's output).
 */
#include "base/lines.h"
#include "base/safefile.h"
#include "tui/term.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <unistd.h>
#include <wchar.h>

#include "tui/tui.h"

struct tui_term {
	SCREEN *scr;
	FILE *out, *in;
	int master;       /* virtual: the pty master, -1 otherwise       */
	pthread_t drain;
	bool has_drain;
};

/* The common curses setup of both kinds of terminal. */
static void setup_modes(bool *color)
{
	raw();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	set_escdelay(25);
	curs_set(0);
	*color = has_colors() && !getenv("NO_COLOR");
	if (!*color)
		return;
	start_color();
	use_default_colors();
	init_pair(TUI_C_TAB, COLOR_BLACK, COLOR_CYAN);
	init_pair(TUI_C_STATUS, COLOR_BLACK, COLOR_WHITE);
	init_pair(TUI_C_ERROR, COLOR_RED, -1);
	init_pair(TUI_C_OK, COLOR_GREEN, -1);
	init_pair(TUI_C_TITLE, COLOR_CYAN, -1);
	init_pair(TUI_C_S1, COLOR_GREEN, -1);
	init_pair(TUI_C_S2, COLOR_YELLOW, -1);
	init_pair(TUI_C_S3, COLOR_MAGENTA, -1);
	init_pair(TUI_C_S4, COLOR_CYAN, -1);
	init_pair(TUI_C_MARK, COLOR_RED, -1);
	static const short heat[TUI_HEAT_LEVELS] = {COLOR_BLUE, COLOR_CYAN,
		COLOR_GREEN, COLOR_YELLOW, COLOR_MAGENTA, COLOR_RED};
	for (int i = 0; i < TUI_HEAT_LEVELS; i++)
		init_pair((short)(TUI_C_HEAT0 + i), heat[i], -1);
}

tui_term *tui_term_open(bool *color, char *err, size_t n)
{
	tui_term *t = calloc(1, sizeof *t);
	if (!t)
		return snprintf(err, n, "out of memory"), NULL;
	t->master = -1;
	t->scr = newterm(NULL, stdout, stdin);
	if (!t->scr) {
		snprintf(err, n, "cannot open the terminal (TERM=%s)",
			 getenv("TERM") ? getenv("TERM") : "unset");
		free(t);
		return NULL;
	}
	set_term(t->scr);
	setup_modes(color);
	return t;
}

static void *drain_main(void *arg)
{
	int fd = *(int *)arg;
	char buf[4096];
	for (;;) {
		ssize_t r = read(fd, buf, sizeof buf);
		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			return NULL;
	}
}

/* Opens the pty pair; false with a message. */
static bool open_pty(tui_term *t, int cols, int lines, int *slave, char *err,
		     size_t n)
{
	t->master = posix_openpt(O_RDWR | O_NOCTTY);
	if (t->master < 0 || grantpt(t->master) || unlockpt(t->master)) {
		snprintf(err, n, "posix_openpt: %s", strerror(errno));
		return false;
	}
	*slave = open(ptsname(t->master), O_RDWR | O_NOCTTY);
	if (*slave < 0) {
		snprintf(err, n, "open pty: %s", strerror(errno));
		return false;
	}
	struct winsize ws = {.ws_row = (unsigned short)lines, .ws_col = (unsigned short)cols};
	ioctl(*slave, TIOCSWINSZ, &ws);
	return true;
}

tui_term *tui_term_open_virtual(int cols, int lines, bool *color, char *err,
				size_t n)
{
	tui_term *t = calloc(1, sizeof *t);
	int slave = -1;
	if (!t)
		return snprintf(err, n, "out of memory"), NULL;
	if (!open_pty(t, cols, lines, &slave, err, n))
		goto fail;
	t->out = fdopen(slave, "w");
	t->in = fdopen(dup(slave), "r");
	if (!t->out || !t->in) {
		snprintf(err, n, "fdopen: %s", strerror(errno));
		goto fail;
	}
	t->has_drain = pthread_create(&t->drain, NULL, drain_main, &t->master) == 0;
	/* the pty's size, not the caller's environment, decides */
	unsetenv("LINES");
	unsetenv("COLUMNS");
	static const char *const types[] = {"xterm-256color", "xterm", "ansi", "vt100"};
	for (size_t i = 0; i < 4 && !t->scr; i++)
		t->scr = newterm(types[i], t->out, t->in);
	if (!t->scr) {
		snprintf(err, n, "no usable terminfo entry (xterm, ansi, vt100)");
		goto fail;
	}
	set_term(t->scr);
	setup_modes(color);
	return t;
fail:
	tui_term_close(&t);
	return NULL;
}

void tui_term_resize(tui_term *t, int cols, int lines)
{
	if (t->master >= 0 && t->out) {
		struct winsize ws = {.ws_row = (unsigned short)lines,
				     .ws_col = (unsigned short)cols};
		ioctl(fileno(t->out), TIOCSWINSZ, &ws);
	}
	resize_term(lines, cols);
}

void tui_term_close(tui_term **pt)
{
	tui_term *t = *pt;
	if (!t)
		return;
	if (t->scr) {
		endwin();
		delscreen(t->scr);
	}
	if (t->out) fclose(t->out);
	if (t->in) fclose(t->in);
	if (t->master >= 0) {
		if (t->has_drain) {
			/* the slave is closed: the reader sees EIO and ends */
			pthread_join(t->drain, NULL);
		}
		close(t->master);
	}
	free(t);
	*pt = NULL;
}

bool tui_term_dump(const char *path)
{
	fs_safefile *sf;
	if (fs_safefile_open(path, FS_SAFEFILE_REPLACE, &sf, NULL))
		return false;
	FILE *fp = fs_safefile_stream(sf);
	for (int y = 0; y < LINES; y++) {
		char line[8192];
		size_t len = 0, keep = 0;
		for (int x = 0; x < COLS && len + 16 < sizeof line; x++) {
			cchar_t cc;
			wchar_t wc[CCHARW_MAX + 1] = {0};
			attr_t a;
			short pair;
			if (mvin_wch(y, x, &cc) == ERR || getcchar(&cc, wc, &a, &pair, NULL) == ERR)
				wc[0] = L' ';
			mbstate_t ms;
			memset(&ms, 0, sizeof ms);
			for (int k = 0; k < CCHARW_MAX && wc[k]; k++) {
				size_t m = wcrtomb(line + len, wc[k], &ms);
				len += m == (size_t)-1 ? 0 : m;
			}
			if (!wc[0])
				line[len++] = ' ';
			if (wc[0] != L' ')
				keep = len;
		}
		fprintf(fp, "%.*s\n", (int)keep, line);
	}
	return fs_safefile_commit(&sf, NULL) == FS_OK;
}

/* ------------------------------------------------------------ script */

static bool push(tui_script *s, size_t *cap, tui_step st)
{
	if (s->n == *cap) {
		size_t nc = *cap ? 2 * *cap : 64;
		tui_step *p = realloc(s->steps, nc * sizeof *p);
		if (!p)
			return false;
		s->steps = p, *cap = nc;
	}
	s->steps[s->n++] = st;
	return true;
}

/* One script line into steps; false when it is not understood. */
bool tui_size_parse(const char *s, int *cols, int *lines, char *err, size_t n)
{
	char *x, *end;
	errno = 0;
	long c = strtol(s, &x, 10);
	long l = x != s && *x == 'x' ? strtol(x + 1, &end, 10) : 0;
	if (x == s || *x != 'x' || end == x + 1 || *end || errno) {
		snprintf(err, n, "expected COLSxLINES, e.g. 100x30");
		return false;
	}
	if (c < 1 || c > TUI_MAX_COLS || l < 1 || l > TUI_MAX_LINES) {
		snprintf(err, n, "%ldx%ld: give 1 ... %d columns and 1 ... %d lines",
			 c, l, TUI_MAX_COLS, TUI_MAX_LINES);
		return false;
	}
	*cols = (int)c;
	*lines = (int)l;
	return true;
}

static bool parse_line(char *line, tui_script *s, size_t *cap, char *why,
		       size_t nwhy)
{
	int key, c, l;
	if (!strncmp(line, "text:", 5)) {
		for (const char *p = line + 5; *p; p++)
			if (!push(s, cap, (tui_step){TUI_STEP_KEY, (unsigned char)*p, 0, 0}))
				return false;
		return true;
	}
	if (!strncmp(line, "resize:", 7)) {
		if (!tui_size_parse(line + 7, &c, &l, why, nwhy))
			return false;
		return push(s, cap, (tui_step){TUI_STEP_RESIZE, 0, c, l});
	}
	if (!strcmp(line, "wait"))
		return push(s, cap, (tui_step){TUI_STEP_WAIT, 0, 0, 0});
	if (tui_key_parse(line, &key))
		return push(s, cap, (tui_step){TUI_STEP_KEY, key, 0, 0});
	return false;
}

bool tui_script_load(const char *path, tui_script *s, char *err, size_t n)
{
	memset(s, 0, sizeof *s);
	fs_lines lr;
	fs_error ferr;
	if (fs_lines_open(&lr, path, &ferr)) {
		snprintf(err, n, "%s", ferr.msg);
		return false;
	}
	char *line;
	size_t cap = 0;
	bool ok = true;
	fs_status rs = FS_OK;
	while (ok && (line = fs_lines_next(&lr, 0, &rs, &ferr))) {
		long lineno = lr.line;
		bool text = !strncmp(line, "text:", 5);
		char *p = line;
		while (!text && (*p == ' ' || *p == '\t'))
			p++;
		size_t l = strlen(p);
		while (!text && l > 0 && (p[l - 1] == ' ' || p[l - 1] == '\t'))
			p[--l] = '\0';
		if (!*p || (!text && *p == '#' && p[1]))
			continue; /* blank or comment; "#" alone is the key */
		char why[160] = "";
		if (!parse_line(p, s, &cap, why, sizeof why)) {
			long col = (long)(p - line) + 1;
			if (why[0])
				snprintf(err, n, "%s:%ld:%ld: %s: %s", path, lineno, col,
					 "resize", why);
			else
				snprintf(err, n, "%s:%ld:%ld: unknown key '%.40s' (names: "
					 "F1-F12, Enter, Tab, BTab, Esc, Space, Up, Down, Left, "
					 "Right, Home, End, PgUp, PgDn, Insert, Delete, "
					 "Backspace, Ctrl-X, one character, text:STRING, "
					 "resize:COLSxLINES, wait)", path, lineno, col, p);
			ok = false;
		}
	}
	if (ok && rs) {
		snprintf(err, n, "%s", ferr.msg);
		ok = false;
	}
	fs_lines_close(&lr);
	if (!ok)
		tui_script_clear(s);
	return ok;
}

void tui_script_clear(tui_script *s)
{
	free(s->steps);
	memset(s, 0, sizeof *s);
}
