/*
 * commands.c - the command table of the flightstand binary and everything
 * that reads it (as git's `struct cmd_struct commands[]` in git.c or
 * Redis's command table): dispatch, `flightstand --help`, `help CMD` and
 * `CMD --help`, suggestions for a mistyped command or option, --version,
 * and the one parser of the options several commands share (--set, --json,
 * --csv, --mode, --threads, ...), so every command spells and checks them
 * alike and every error names the option the user typed.  The usage lines
 * come from each command's option rows (opts.c), and so do --help, the
 * man page and the completion.
 *
 * A new command is its cmd_NAME.c (handler, its option rows and its const
 * cli_cmd row), its name in CLI_COMMAND_LIST below and its file in
 * meson.build.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "plot/plot.h"
#include "model/preset.h"
#include "sim/run.h"
#include "tui/term.h"
#include "tui/tui.h"

#ifndef FS_VERSION
#define FS_VERSION "unknown"
#endif

/* The commands in the order `flightstand --help` lists them.  Each X(name)
 * is a `const cli_cmd cli_cmd_name` defined beside its handler. */
#define CLI_COMMAND_LIST(X) \
	X(tui) X(run) X(check) X(modes) X(fidelity) X(routh) X(sweep) X(mc) X(tune) X(psd) \
	X(margins) X(bode) X(nyquist) X(nichols) X(rlocus) X(pzmap) X(step) X(thrust) X(tsti) X(fit) X(tour) \
	X(stabilizer) X(identify) X(live) X(rig) X(log) X(help)

#define CLI_DECLARE(name) extern const cli_cmd cli_cmd_##name;
CLI_COMMAND_LIST(CLI_DECLARE)
#undef CLI_DECLARE

#define CLI_ROW(name) &cli_cmd_##name,
const cli_cmd *const cli_commands[] = { CLI_COMMAND_LIST(CLI_ROW) NULL };
#undef CLI_ROW

/* The shared options: one row each, for parsing, help and completion. */
static int set_cb(void *co, const char *opt, const char *v);
static int motor_cb(void *co, const char *opt, const char *v);
static int mode_cb(void *co, const char *opt, const char *v);
static int plot_cb(void *co, const char *opt, const char *v);
static int plot_size_cb(void *co, const char *opt, const char *v);

static int plot_size_cb(void *base, const char *o, const char *v);

static const cli_opt common_opts[] = {
	{ .name = "--set", .type = CLI_T_CALLBACK, .arg = "PATH=VALUE", .cb = set_cb,
	  .flags = CLI_F_REPEAT, .help = "override a preset field, e.g. --set "
	  "strut.k=5e5 (repeatable)" },
	CLI_CALLBACK("--mode", "stand|flight|analog", mode_cb, "the run mode "
		     "(default: the preset's run.mode)"),
	{ .name = "--motor", .type = CLI_T_CALLBACK, .arg = "NAME", .cb = motor_cb,
	  .flags = CLI_F_ONCE, .help = "the motor of a multi-motor thrust file "
	  "(.eng), as --set thrust.motor=NAME (default: the preset's, else the "
	  "file's first)" },
	CLI_INT("--threads", cli_common, threads, "N", 1, 256, CLI_F_QUOTE,
		"expected a whole number from 1 to 256", "worker threads, 1 ... 256 "
		"(default: one per core)"),
	CLI_ENUM("--integrator", cli_common, integrator, "discrete|cvode", "exact "
		 "fixed-rate stepper or adaptive CVODE (default: the preset's "
		 "run.integrator, discrete)"),
	{ .name = "--csv", .type = CLI_T_STRING, .target = CLI_AT(cli_common, csv, const char *),
	  .arg = "FILE", .flags = CLI_F_ONCE, .help = "write the results as CSV ('-': stdout)" },
	CLI_CALLBACK("--plot", "FILE.svg|png|pdf", plot_cb, "draw the results as a "
		     "figure (PLplot; the format from the extension)"),
	CLI_CALLBACK("--plot-size", "WxH", plot_size_cb, "with --plot: the page, "
		     "pixels (points for .svg, .pdf), e.g. 1600x1000 (default 900x700)"),
	CLI_NUMBER("--font-scale", cli_common, font_scale, "F", 0.25, 8, CLI_F_QUOTE,
		   "expected a number from 0.25 to 8", "with --plot: every text's "
		   "size times F, e.g. 1.6 for a projector"),
	{ .name = "--json", .type = CLI_T_STRING, .target = CLI_AT(cli_common, json, const char *),
	  .arg = "FILE", .flags = CLI_F_ONCE, .help = "write the results as JSON ('-': stdout)" },
	CLI_END
};
static const unsigned common_bits[] = {
	CLI_O_SET, CLI_O_MODE, CLI_O_MOTOR, CLI_O_THREADS, CLI_O_INTEGRATOR, CLI_O_CSV,
	CLI_O_PLOT, CLI_O_PLOT, CLI_O_PLOT, CLI_O_JSON
};
#define N_COMMON (sizeof common_bits / sizeof common_bits[0])
_Static_assert(N_COMMON + 1 == sizeof common_opts / sizeof common_opts[0],
	       "one CLI_O_* bit per common row");

const cli_opt *cli_common_options(void)
{
	return common_opts;
}

unsigned cli_common_bit(const cli_opt *o)
{
	size_t i = (size_t)(o - common_opts);
	return o >= common_opts && i < N_COMMON ? common_bits[i] : 0;
}

static const cli_opt help_opt = { .name = "--help", .short_name = 'h',
	.type = CLI_T_FLAG, .help = "print this help and exit" };

static const cli_exit_code exit_codes[] = {
#define CLI_EXIT_ROW(name, code, text) { code, text },
	CLI_EXIT_LIST(CLI_EXIT_ROW)
#undef CLI_EXIT_ROW
};

const cli_exit_code *cli_exit_codes(size_t *n)
{
	*n = sizeof exit_codes / sizeof exit_codes[0];
	return exit_codes;
}

const cli_cmd *cli_command_find(const char *name)
{
	for (int i = 0; cli_commands[i]; i++)
		if (!strcmp(cli_commands[i]->name, name))
			return cli_commands[i];
	return NULL;
}

/* ---- suggestions ------------------------------------------------------ */

/* Edit distance (insert, delete, substitute, swap neighbours) of a and b,
 * capped at 9 to keep the table small. */
static int distance(const char *a, const char *b)
{
	enum { MAX = 40 };
	size_t n = strlen(a), m = strlen(b);
	if (n >= MAX || m >= MAX)
		return 9;
	int d[MAX + 1][MAX + 1];
	for (size_t i = 0; i <= n; i++)
		d[i][0] = (int)i;
	for (size_t j = 0; j <= m; j++)
		d[0][j] = (int)j;
	for (size_t i = 1; i <= n; i++)
		for (size_t j = 1; j <= m; j++) {
			int best = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
			if (d[i - 1][j] + 1 < best)
				best = d[i - 1][j] + 1;
			if (d[i][j - 1] + 1 < best)
				best = d[i][j - 1] + 1;
			if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
			    d[i - 2][j - 2] + 1 < best)
				best = d[i - 2][j - 2] + 1;
			d[i][j] = best;
		}
	return d[n][m] > 9 ? 9 : d[n][m];
}

/* How close a candidate is: 0 for a prefix the user stopped short of,
 * else the edit distance; worse than 2 (or than half the word) is no
 * suggestion. */
static int closeness(const char *typed, const char *cand)
{
	size_t n = strlen(typed);
	if (n >= 2 && !strncmp(typed, cand, n))
		return 0;
	int d = distance(typed, cand);
	return d <= 2 && (size_t)d * 2 <= strlen(cand) ? d : 99;
}

/* Appends "; did you mean 'x'?" (or 'x' or 'y') for the closest names. */
static void suggest(char *buf, size_t cap, const char *typed,
		    const char *const *names, int n)
{
	int best = 99;
	for (int i = 0; i < n; i++) {
		int c = closeness(typed, names[i]);
		best = c < best ? c : best;
	}
	if (best == 99)
		return;
	size_t len = strlen(buf);
	int shown = 0;
	for (int i = 0; i < n && len < cap; i++) {
		if (closeness(typed, names[i]) != best)
			continue;
		len += (size_t)snprintf(buf + len, cap - len, "%s'%s'",
					shown ? " or " : "; did you mean ", names[i]);
		shown++;
	}
	if (len < cap)
		snprintf(buf + len, cap - len, "?");
}

/* ---- help ------------------------------------------------------------- */

/* The length of the word at p; a bracketed group "[--csv FILE]" is one. */
static size_t word_len(const char *p)
{
	int depth = 0;
	size_t w = 0;
	for (; p[w] && (depth > 0 || p[w] != ' '); w++)
		depth += (p[w] == '[' || p[w] == '(') - (p[w] == ']' || p[w] == ')');
	return w;
}

/* Writes text on fp from column col, wrapped before width; continuation
 * lines start at column indent. */
static void wrap(FILE *fp, const char *text, int col, int indent, int width)
{
	const char *p = text;
	while (*p) {
		size_t w = word_len(p);
		if (col > indent && col + 1 + (int)w > width) {
			fprintf(fp, "\n%*s", indent, "");
			col = indent;
		} else if (col > indent) {
			fputc(' ', fp);
			col++;
		}
		fprintf(fp, "%.*s", (int)w, p);
		col += (int)w;
		p += w;
		p += strspn(p, " ");
	}
	fputc('\n', fp);
}

static void print_opt(FILE *fp, const cli_opt *o)
{
	char head[96];
	snprintf(head, sizeof head, "  %s%s%s", o->name, o->arg ? " " : "",
		 o->arg ? o->arg : "");
	enum { COL = 26 };
	fputs(head, fp);
	int col = (int)strlen(head);
	if (col + 2 > COL) {
		fprintf(fp, "\n%*s", COL, "");
	} else {
		fprintf(fp, "%*s", COL - col, "");
	}
	wrap(fp, o->help, COL, COL, 79);
}

void cli_command_help(const cli_cmd *c, FILE *fp)
{
	char head[64], syn[2048];
	snprintf(head, sizeof head, "usage: flightstand %s", c->name);
	cli_synopsis(c, syn, sizeof syn);
	fputs(head, fp);
	if (syn[0]) {
		fputc(' ', fp);
		wrap(fp, syn, (int)strlen(head) + 1, (int)strlen(head) + 1, 79);
	} else {
		fputc('\n', fp);
	}
	fprintf(fp, "\n%c%s.\n\noptions:\n", c->summary[0] - ('a' <= c->summary[0] &&
		c->summary[0] <= 'z' ? 'a' - 'A' : 0), c->summary + 1);
	for (const cli_opt *o = c->options; o && o->name; o++)
		print_opt(fp, o);
	for (size_t i = 0; i < N_COMMON; i++)
		if (c->common & common_bits[i])
			print_opt(fp, &common_opts[i]);
	print_opt(fp, &help_opt);
}

static void print_usage(FILE *fp)
{
	fputs("usage: flightstand COMMAND [ARGS]\n"
	      "       flightstand            (on a terminal: the TUI on "
	      "presets/kroeger-ch7.yaml)\n"
	      "       flightstand --version\n\ncommands:\n", fp);
	for (int i = 0; cli_commands[i]; i++) {
		fprintf(fp, "  %-12s", cli_commands[i]->name);
		wrap(fp, cli_commands[i]->summary, 14, 14, 79);
	}
	fputs("\n`flightstand help COMMAND` or `flightstand COMMAND --help` shows a\n"
	      "command's options; --opt=VALUE is the same as --opt VALUE.  FILE '-'\n"
	      "is standard output.\n\nexit status:\n", fp);
	for (size_t i = 0; i < sizeof exit_codes / sizeof exit_codes[0]; i++) {
		fprintf(fp, "  %-5d", exit_codes[i].code);
		wrap(fp, exit_codes[i].text, 7, 7, 79);
	}
}

static int unknown_command(const char *name)
{
	const char *names[64];
	int n = 0;
	for (; cli_commands[n] && n < 64; n++)
		names[n] = cli_commands[n]->name;
	char msg[256] = "";
	suggest(msg, sizeof msg, name, names, n);
	fprintf(stderr, "flightstand: unknown command '%s'%s (flightstand --help "
		"lists them)\n", name, msg);
	return CLI_BAD_INPUT;
}

/* ---- the man page and the bash completion, from the table ------------ */

/* text for roff: backslashes doubled, '-' as \-, a leading '.' or '\'' guarded. */
static void roff(FILE *fp, const char *text)
{
	if (*text == '.' || *text == '\'')
		fputs("\\&", fp);
	for (const char *p = text; *p; p++) {
		if (*p == '\\')
			fputs("\\e", fp);
		else if (*p == '-')
			fputs("\\-", fp);
		else
			fputc(*p, fp);
	}
}

static void man_opt(FILE *fp, const cli_opt *o)
{
	fputs(".TP\n.B ", fp);
	roff(fp, o->name);
	if (o->arg) {
		fputs(" \"\\fI", fp);
		roff(fp, o->arg);
		fputs("\\fR\"", fp);
	}
	fputc('\n', fp);
	roff(fp, o->help);
	fputs("\n", fp);
}

static void print_man(FILE *fp)
{
	fprintf(fp, ".\\\" flightstand.1, generated from the command table by "
		"`flightstand help --man`\n.TH FLIGHTSTAND 1 \"\" \"flightstand %s\" "
		"\"User Commands\"\n.SH NAME\nflightstand \\- a workbench for active "
		"thrust stands (Kroeger 1964)\n.SH SYNOPSIS\n.B flightstand\n"
		".I COMMAND\n[\\fIARGS\\fR]\n.br\n.B flightstand\n\\-\\-help | "
		"\\-\\-version\n.SH DESCRIPTION\nWith no arguments on a terminal, the "
		"interactive workbench on presets/kroeger\\-ch7.yaml; otherwise one of the "
		"commands below.  FILE \\(aq\\-\\(aq is standard output.  An option's "
		"value follows it as the next argument or after an equals sign "
		"(\\-\\-rate=20000).\n"
		".SH COMMANDS\n", FS_VERSION);
	for (int i = 0; cli_commands[i]; i++) {
		const cli_cmd *c = cli_commands[i];
		char syn[2048];
		cli_synopsis(c, syn, sizeof syn);
		fprintf(fp, ".SS \"%s\"\n.B flightstand %s\n", c->name, c->name);
		roff(fp, syn);
		fputs("\n.PP\n", fp);
		roff(fp, c->summary);
		fputs(".\n", fp);
		for (const cli_opt *o = c->options; o && o->name; o++)
			man_opt(fp, o);
		for (size_t k = 0; k < N_COMMON; k++)
			if (c->common & common_bits[k])
				man_opt(fp, &common_opts[k]);
	}
	fputs(".SH EXIT STATUS\n", fp);
	for (size_t i = 0; i < sizeof exit_codes / sizeof exit_codes[0]; i++) {
		fprintf(fp, ".TP\n.B %d\n", exit_codes[i].code);
		roff(fp, exit_codes[i].text);
		fputs(".\n", fp);
	}
	fputs(".SH SEE ALSO\nREADME.md, docs/cli.md, docs/tui.md, "
	      "docs/presets.md, docs/physics.md, docs/hacking.md in the source tree.\n", fp);
}

/* The words an option's value can take when its arg lists them
 * ("stand|flight|analog"), into buf; false when it is free text or a file. */
static bool value_words(const char *arg, char *buf, size_t n)
{
	if (!arg || !strchr(arg, '|') || strchr(arg, ' ') || strchr(arg, '='))
		return false;
	snprintf(buf, n, "%s", arg);
	for (char *p = buf; *p; p++)
		if (*p == '|')
			*p = ' ';
	return !strstr(buf, "FILE");
}

static bool value_is_file(const char *arg)
{
	return arg && (strstr(arg, "FILE") || strstr(arg, "PRESET") || !strcmp(arg, "P"));
}

static void complete_values(FILE *fp, const cli_opt *o)
{
	char w[256];
	if (!strcmp(o->name, "--set")) /* the preset's fields, then the value */
		fprintf(fp, "\t\t--set) COMPREPLY=($(compgen -S = -W \"%s\" -- \"$cur\"));"
			" compopt -o nospace 2>/dev/null; return;;\n", fs_preset_paths());
	else if (!strcmp(o->name, "--metric") || !strcmp(o->name, "--objective"))
		fprintf(fp, "\t\t%s) COMPREPLY=($(compgen -W \"%s stable\" -- \"$cur\")); return;;\n",
			o->name, fs_summary_metric_names());
	else if (value_words(o->arg, w, sizeof w))
		fprintf(fp, "\t\t%s) COMPREPLY=($(compgen -W \"%s\" -- \"$cur\")); return;;\n",
			o->name, w);
	else if (value_is_file(o->arg))
		fprintf(fp, "\t\t%s) COMPREPLY=($(compgen -f -- \"$cur\")); return;;\n", o->name);
	else if (o->arg)
		fprintf(fp, "\t\t%s) return;;\n", o->name);
}

static void print_completion(FILE *fp)
{
	fputs("# bash completion for flightstand, generated from its command table by\n"
	      "# `flightstand help --completion`.\n_flightstand() {\n"
	      "\tlocal cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}\n"
	      "\tCOMPREPLY=()\n\tif [ \"$COMP_CWORD\" -eq 1 ]; then\n"
	      "\t\tCOMPREPLY=($(compgen -W \"", fp);
	for (int i = 0; cli_commands[i]; i++)
		fprintf(fp, "%s ", cli_commands[i]->name);
	fputs("--help --version\" -- \"$cur\"))\n\t\treturn\n\tfi\n"
	      "\tlocal opts=\"\"\n\tcase ${COMP_WORDS[1]} in\n", fp);
	for (int i = 0; cli_commands[i]; i++) {
		const cli_cmd *c = cli_commands[i];
		fprintf(fp, "\t%s)\n\t\tcase $prev in\n", c->name);
		for (const cli_opt *o = c->options; o && o->name; o++)
			complete_values(fp, o);
		for (size_t k = 0; k < N_COMMON; k++)
			if (c->common & common_bits[k])
				complete_values(fp, &common_opts[k]);
		fputs("\t\tesac\n\t\topts=\"", fp);
		for (const cli_opt *o = c->options; o && o->name; o++)
			fprintf(fp, "%s ", o->name);
		for (size_t k = 0; k < N_COMMON; k++)
			if (c->common & common_bits[k])
				fprintf(fp, "%s ", common_opts[k].name);
		fputs("--help\";;\n", fp);
	}
	fputs("\tesac\n\tif [ \"${COMP_WORDS[1]}\" = help ]; then\n\t\tCOMPREPLY=($(compgen -W \"", fp);
	for (int i = 0; cli_commands[i]; i++)
		fprintf(fp, "%s ", cli_commands[i]->name);
	fputs("$opts\" -- \"$cur\"))\n\telif [[ $cur == -* ]]; then\n"
	      "\t\tCOMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n\telse\n"
	      "\t\tCOMPREPLY=($(compgen -f -- \"$cur\"))\n\tfi\n}\n"
	      "complete -o filenames -F _flightstand flightstand\n", fp);
}

/* `flightstand help [COMMAND]`; `help --list` prints NAME<TAB>SYNOPSIS a
 * line, for scripts and tests that loop over the table; --man and
 * --completion print the man page and the bash completion (the build
 * writes them from these). */
typedef struct {
	bool list, man, completion;
} help_args;

static const cli_opt help_options[] = {
	CLI_FLAG("--list", help_args, list, "one line per command: its name, a tab, "
		 "its synopsis"),
	CLI_FLAG("--man", help_args, man, "the man page, flightstand(1), in roff"),
	CLI_FLAG("--completion", help_args, completion, "the bash completion script"),
	CLI_END
};

static int cmd_help(int argc, char **argv, const cli_common *co);

const cli_cmd cli_cmd_help = {
	"help", cmd_help, "[COMMAND | {--list} | {--man} | {--completion}]",
	"the command list, or one command's options",
	help_options, 0, 0
};

static int cmd_help(int argc, char **argv, const cli_common *co)
{
	(void)co;
	help_args a = { 0 };
	cli_list ops;
	int rc = cli_parse(&cli_cmd_help, argc, argv, &a, &ops);
	if (rc)
		return rc;
	if (a.list) {
		for (int i = 0; cli_commands[i]; i++) {
			char syn[2048];
			cli_synopsis(cli_commands[i], syn, sizeof syn);
			printf("%s\t%s\n", cli_commands[i]->name, syn);
		}
	} else if (a.man) {
		print_man(stdout);
	} else if (a.completion) {
		print_completion(stdout);
	} else if (ops.n) {
		const cli_cmd *c = cli_command_find(ops.v[0]);
		if (!c)
			return unknown_command(ops.v[0]);
		cli_command_help(c, stdout);
	} else {
		print_usage(stdout);
	}
	return CLI_OK;
}

/* `flightstand tui`: its rows fill the TUI's own options (tui.h). */
static int size_cb(void *args, const char *opt, const char *v);
static int tui_set_cb(void *args, const char *opt, const char *v);
static int cmd_tui(int argc, char **argv, const cli_common *co);

static const cli_opt tui_options[] = {
	CLI_FLAG("--ascii", fs_tui_opts, ascii, "plain ASCII charts and frames (no braille)"),
	CLI_STRING("--keys", fs_tui_opts, keys, "FILE", "replay the keys of FILE headlessly "
		   "(one key a line: F2, Enter, Down, Tab, Ctrl-S, q, text:1.6, resize:70x20)"),
	CLI_STRING("--dump", fs_tui_opts, dump, "FILE", "with --keys: write the final "
		   "screen there as text"),
	CLI_CALLBACK("--size", "COLSxLINES", size_cb, "size of the scripted terminal "
		     "(default 100x30)"),
	/* checked by the loader, whose message names the core's choices */
	CLI_STRING("--integrator", fs_tui_opts, integrator, "discrete|cvode", "the "
		   "firings' integrator (default: the preset's run.integrator)"),
	{ .name = "--set", .type = CLI_T_CALLBACK, .arg = "PATH=VALUE", .cb = tui_set_cb,
	  .flags = CLI_F_REPEAT, .help = "override a preset field before the first "
	  "screen (repeatable; the TUI reads it itself)" },
	CLI_END
};

const cli_cmd cli_cmd_tui = {
	"tui", cmd_tui, "[PRESET] [{--set}]... [{--ascii}] [{--keys} [{--dump}]]",
	"the interactive workbench (scripted with --keys)",
	tui_options, 0, 0
};

static int size_cb(void *args, const char *opt, const char *v)
{
	fs_tui_opts *o = args;
	char why[160];
	if (tui_size_parse(v, &o->cols, &o->lines, why, sizeof why))
		return CLI_OK;
	fprintf(stderr, "flightstand: tui: %s %s: %s\n", opt, v, why);
	return CLI_BAD_INPUT;
}

static int tui_set_cb(void *args, const char *opt, const char *v)
{
	fs_tui_opts *o = args;
	if (o->n_sets == FS_TUI_MAX_SETS) {
		fprintf(stderr, "flightstand tui: %s: more than %d overrides\n", opt,
			FS_TUI_MAX_SETS);
		return CLI_BAD_INPUT;
	}
	o->sets[o->n_sets++] = v;
	return CLI_OK;
}

static int cmd_tui(int argc, char **argv, const cli_common *co)
{
	(void)co;
	fs_tui_opts o;
	fs_tui_opts_default(&o);
	cli_list ops;
	int rc = cli_parse(&cli_cmd_tui, argc, argv, &o, &ops);
	if (rc)
		return rc;
	if (ops.n > 1) {
		fprintf(stderr, "flightstand: tui: unexpected '%s'\n", ops.v[1]);
		return CLI_BAD_INPUT;
	}
	char preset[FS_PATH_MAX + 32], looked[4 * FS_PATH_MAX];
	if (ops.n) {
		o.preset = ops.v[0];
	} else if (cli_default_preset(preset, sizeof preset, looked, sizeof looked)) {
		o.preset = preset;
	} else {
		fprintf(stderr, "flightstand tui: no default preset: looked for %s; "
			"give a PRESET\n", looked);
		return CLI_BAD_INPUT;
	}
	return fs_tui_run(&o);
}

/* ---- the shared options ----------------------------------------------- */

static int bad_opt(const cli_cmd *c, const char *opt, const char *fmt,
		   const char *val)
{
	fprintf(stderr, "flightstand %s: %s: ", c->name, opt);
	fprintf(stderr, fmt, val);
	fputc('\n', stderr);
	return CLI_BAD_INPUT;
}

/* The command being dispatched, for the messages of the callbacks. */
static const cli_cmd *current;

static int set_cb(void *base, const char *o, const char *v)
{
	cli_common *co = base;
	const char *eq = strchr(v, '=');
	if (!eq || eq == v || !eq[1])
		return bad_opt(current, o, "'%s': expected PATH=VALUE, e.g. "
			       "--set strut.k=5e5", v);
	if (co->sets.n == CLI_MAX_SETS)
		return bad_opt(current, o, "more than %s overrides", "64");
	co->sets.v[co->sets.n++] = v;
	return CLI_OK;
}

/* --motor NAME: an override of thrust.motor, in the order of the --set
 * overrides (the one text it needs lives here: --motor is given once). */
static int motor_cb(void *base, const char *o, const char *v)
{
	static char set[FS_PATH_MAX];
	cli_common *co = base;
	if (!v[0])
		return bad_opt(current, o, "'%s': expected a motor's name, as the "
			       "thrust file's header line gives it", v);
	if (co->sets.n == CLI_MAX_SETS)
		return bad_opt(current, o, "more than %s overrides", "64");
	snprintf(set, sizeof set, "thrust.motor=%s", v);
	co->sets.v[co->sets.n++] = set;
	return CLI_OK;
}

static int mode_cb(void *base, const char *o, const char *v)
{
	fs_mode m;
	if (!fs_mode_parse(v, &m))
		return bad_opt(current, o, "'%s': expected stand, flight or analog", v);
	((cli_common *)base)->mode = v;
	return CLI_OK;
}

static int plot_cb(void *base, const char *o, const char *v)
{
	cli_common *co = base;
	if (!plot_device(v))
		return bad_opt(current, o, "'%s': give a file name ending in .svg, .png "
			       "or .pdf", v);
	if (co->plot)
		return bad_opt(current, o, "given twice (the second is '%s')", v);
	co->plot = v;
	return CLI_OK;
}

static int plot_size_cb(void *base, const char *o, const char *v)
{
	cli_common *co = base;
	int w, h, end = 0;
	if (sscanf(v, "%dx%d%n", &w, &h, &end) != 2 || v[end] || w < 200 || h < 150 ||
	    w > 10000 || h > 10000)
		return bad_opt(current, o, "'%s': expected WIDTHxHEIGHT, 200x150 ... "
			       "10000x10000, e.g. 1600x1000", v);
	co->plot_w = w;
	co->plot_h = h;
	return CLI_OK;
}

/* The row of c named by the len bytes at a ("--name", or "-x" for a short
 * name), with *common set for a shared one; NULL if c takes none. */
static const cli_opt *find_opt(const cli_cmd *c, const char *a, size_t len,
			       bool *common)
{
	*common = false;
	if (len == 2 && a[0] == '-' && a[1] != '-') {
		if (a[1] == help_opt.short_name)
			return &help_opt;
		for (const cli_opt *o = c->options; o && o->name; o++)
			if (o->short_name == a[1])
				return o;
		return NULL;
	}
	if (strlen(help_opt.name) == len && !strncmp(help_opt.name, a, len))
		return &help_opt;
	for (const cli_opt *o = c->options; o && o->name; o++)
		if (strlen(o->name) == len && !strncmp(o->name, a, len))
			return o;
	*common = true;
	for (size_t i = 0; i < N_COMMON; i++)
		if ((c->common & common_bits[i]) && strlen(common_opts[i].name) == len &&
		    !strncmp(common_opts[i].name, a, len))
			return &common_opts[i];
	return NULL;
}

int cli_unknown_option(const cli_cmd *c, const char *o)
{
	const char *names[80];
	int n = 0;
	for (const cli_opt *p = c->options; p && p->name && n < 70; p++)
		names[n++] = p->name;
	for (size_t i = 0; i < N_COMMON; i++)
		if (c->common & common_bits[i])
			names[n++] = common_opts[i].name;
	names[n++] = help_opt.name;
	char msg[256] = "";
	suggest(msg, sizeof msg, o, names, n);
	fprintf(stderr, "flightstand %s: %s: unknown option%s (flightstand %s "
		"--help lists them)\n", c->name, o, msg, c->name);
	return CLI_BAD_INPUT;
}

/* Takes the shared options out of argv into *co and writes the rest to
 * out (the operands, and each own option as its row's name and, when it
 * takes one, its value: "--opt=value" becomes two words).  Every option
 * must be c's, with its value.  *help is set on --help / -h.  Returns a
 * CLI code; *argc is the count of out. */
static int parse_common(const cli_cmd *c, int *argc, char **argv, char **out,
			cli_common *co, bool *help)
{
	int j = 0;
	out[j++] = argv[0];
	for (int i = 1; i < *argc; i++) {
		const char *a = argv[i];
		if (a[0] != '-' || !a[1]) { /* an operand, or "-" */
			out[j++] = argv[i];
			continue;
		}
		const char *eq = a[1] == '-' ? strchr(a, '=') : NULL;
		size_t len = eq ? (size_t)(eq - a) : strlen(a);
		bool common;
		const cli_opt *o = find_opt(c, a, len, &common);
		if (!o) {
			char name[128];
			snprintf(name, sizeof name, "%.*s", (int)(len < 100 ? len : 100), a);
			return cli_unknown_option(c, name);
		}
		if (o == &help_opt) {
			*help = true;
			return CLI_OK;
		}
		if (!o->arg && eq)
			return bad_opt(c, o->name, "takes no value (given '%s')", eq + 1);
		if (o->arg && !eq && i + 1 >= *argc)
			return bad_opt(c, o->name, "needs a value (%s)", o->arg);
		const char *v = !o->arg ? NULL : eq ? eq + 1 : argv[++i];
		if (common) {
			int rc = cli_opt_apply(c, o, co, v);
			if (rc)
				return rc;
			continue;
		}
		out[j++] = (char *)o->name;
		if (v)
			out[j++] = (char *)v;
	}
	out[j] = NULL;
	*argc = j;
	return CLI_OK;
}

/* ---- dispatch --------------------------------------------------------- */

int cli_dispatch(int argc, char **argv)
{
	if (argc < 2) {
		print_usage(stderr);
		char preset[FS_PATH_MAX + 32], looked[4 * FS_PATH_MAX];
		if (cli_default_preset(preset, sizeof preset, looked, sizeof looked))
			fprintf(stderr, "\nOn a terminal, `flightstand` alone opens the TUI "
				"on %s.\n", preset);
		else
			fprintf(stderr, "\nflightstand: no default preset for the TUI: looked "
				"for %s; give a command, or `flightstand tui PRESET`\n", looked);
		return CLI_BAD_INPUT;
	}
	const char *name = argv[1];
	if (!strcmp(name, "--help") || !strcmp(name, "-h")) {
		print_usage(stdout);
		return cli_finish_stdout(CLI_OK);
	}
	if (!strcmp(name, "--version")) {
		printf("flightstand %s\n", FS_VERSION);
		return cli_finish_stdout(CLI_OK);
	}
	const cli_cmd *c = cli_command_find(name);
	if (!c)
		return unknown_command(name);
	cli_common co;
	memset(&co, 0, sizeof co);
	bool help = false;
	int n = argc - 1;
	/* each "--opt=value" may become two words */
	char **out = malloc(sizeof *out * (2 * (size_t)n + 1));
	if (!out)
		return cli_fail(FS_ERR_NOMEM, "out of memory");
	current = c;
	int rc = parse_common(c, &n, argv + 1, out, &co, &help);
	if (help)
		cli_command_help(c, stdout);
	else if (!rc)
		rc = c->run(n, out, &co);
	free(out);
	return cli_finish_stdout(rc);
}

/* ---- --plot ----------------------------------------------------------- */

int cli_plot(const cli_common *co, const plot_figure *fig)
{
	if (!co->plot)
		return CLI_OK;
	plot_figure *f = malloc(sizeof *f);
	if (!f)
		return cli_fail(FS_ERR_NOMEM, "plot: out of memory");
	*f = *fig;
	if (co->plot_w)
		f->width = co->plot_w, f->height = co->plot_h;
	if (co->font_scale > 0)
		f->font_scale = co->font_scale;
	char title[1024];
	if (fig->title && co->sets.n) {
		int len = snprintf(title, sizeof title, "%s, with", fig->title);
		for (int i = 0; i < co->sets.n && len > 0 && (size_t)len < sizeof title; i++)
			len += snprintf(title + len, sizeof title - (size_t)len, "%s %s",
					i ? "," : "", co->sets.v[i]);
		f->title = title;
	}
	char msg[512];
	int bad = plot_write(f, co->plot, msg, sizeof msg);
	free(f);
	if (bad) {
		fprintf(stderr, "flightstand: %s\n", msg);
		return CLI_FAILURE;
	}
	return CLI_OK;
}
