/*
 * commands.c - the command table of the flightstand binary and everything
 * that reads it (as git's `struct cmd_struct commands[]` in git.c or
 * Redis's command table): dispatch, `flightstand --help`, `help CMD` and
 * `CMD --help`, suggestions for a mistyped command or option, --version,
 * and the one parser of the options several commands share (--set, --json,
 * --csv, --mode, --threads), so every command spells and checks them alike
 * and every error names the option the user typed.
 *
 * A new command is its cmd_NAME.c (handler plus its const cli_cmd row), its
 * name in CLI_COMMAND_LIST below and its file in meson.build.
 */
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "plot.h"
#include "preset.h"
#include "run.h"
#include "tui.h"

#ifndef FS_VERSION
#define FS_VERSION "unknown"
#endif

/* The commands in the order `flightstand --help` lists them.  Each X(name)
 * is a `const cli_cmd cli_cmd_name` defined beside its handler. */
#define CLI_COMMAND_LIST(X) \
	X(tui) X(run) X(check) X(modes) X(fidelity) X(routh) X(sweep) X(mc) X(tune) X(psd) \
	X(margins) X(nichols) X(rlocus) X(thrust) X(tsti) X(fit) \
	X(stabilizer) X(live) X(rig) X(log) X(help)

#define CLI_DECLARE(name) extern const cli_cmd cli_cmd_##name;
CLI_COMMAND_LIST(CLI_DECLARE)
#undef CLI_DECLARE

#define CLI_ROW(name) &cli_cmd_##name,
const cli_cmd *const cli_commands[] = { CLI_COMMAND_LIST(CLI_ROW) NULL };
#undef CLI_ROW

/* The shared options: one row each, for help, parsing and completion. */
static const struct {
	unsigned bit;
	cli_opt opt;
} common_opts[] = {
	{ CLI_O_SET, { "--set", "PATH=VALUE", "override a preset field, e.g. "
		       "--set strut.k=5e5 (repeatable)" } },
	{ CLI_O_MODE, { "--mode", "stand|flight|analog", "the run mode "
			"(default: the preset's run.mode)" } },
	{ CLI_O_THREADS, { "--threads", "N", "worker threads, 1 ... 256 "
			   "(default: one per core)" } },
	{ CLI_O_INTEGRATOR, { "--integrator", "discrete|cvode", "exact fixed-rate "
			      "stepper or adaptive CVODE (default: the preset's "
			      "run.integrator, discrete)" } },
	{ CLI_O_CSV, { "--csv", "FILE", "write the results as CSV ('-': stdout)" } },
	{ CLI_O_PLOT, { "--plot", "FILE.svg|png|pdf", "draw the results as a figure "
			"(PLplot; the format from the extension)" } },
	{ CLI_O_JSON, { "--json", "FILE", "write the results as JSON ('-': stdout)" } },
};
#define N_COMMON (sizeof common_opts / sizeof common_opts[0])

static const cli_opt help_opt = { "--help", NULL, "print this help and exit" };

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
	char head[64];
	snprintf(head, sizeof head, "usage: flightstand %s", c->name);
	fputs(head, fp);
	if (c->synopsis[0]) {
		fputc(' ', fp);
		wrap(fp, c->synopsis, (int)strlen(head) + 1, (int)strlen(head) + 1, 79);
	} else {
		fputc('\n', fp);
	}
	fprintf(fp, "\n%c%s.\n\noptions:\n", c->summary[0] - ('a' <= c->summary[0] &&
		c->summary[0] <= 'z' ? 'a' - 'A' : 0), c->summary + 1);
	for (const cli_opt *o = c->options; o && o->name; o++)
		print_opt(fp, o);
	for (size_t i = 0; i < N_COMMON; i++)
		if (c->common & common_opts[i].bit)
			print_opt(fp, &common_opts[i].opt);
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
	      "command's options.  FILE '-' is standard output.  Exit: 0 ok, 1 check\n"
	      "failed, 2 bad input, 3 solver or I/O failure, 4 a live interlock\n"
	      "tripped.\n", fp);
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
		"commands below.  FILE \\(aq\\-\\(aq is standard output.\n"
		".SH COMMANDS\n", FS_VERSION);
	for (int i = 0; cli_commands[i]; i++) {
		const cli_cmd *c = cli_commands[i];
		fprintf(fp, ".SS \"%s\"\n.B flightstand %s\n", c->name, c->name);
		roff(fp, c->synopsis);
		fputs("\n.PP\n", fp);
		roff(fp, c->summary);
		fputs(".\n", fp);
		for (const cli_opt *o = c->options; o && o->name; o++)
			man_opt(fp, o);
		for (size_t k = 0; k < N_COMMON; k++)
			if (c->common & common_opts[k].bit)
				man_opt(fp, &common_opts[k].opt);
	}
	fputs(".SH EXIT STATUS\n0 ok, 1 a check failed, 2 bad input (one line on "
	      "standard error naming the file, line, column and field), 3 a solver "
	      "or I/O failure; 130 after Ctrl\\-C stopped a sweep or a tuning (what "
	      "finished is written).\n.SH SEE ALSO\nREADME.md, docs/cli.md, docs/tui.md, "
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
			if (c->common & common_opts[k].bit)
				complete_values(fp, &common_opts[k].opt);
		fputs("\t\tesac\n\t\topts=\"", fp);
		for (const cli_opt *o = c->options; o && o->name; o++)
			fprintf(fp, "%s ", o->name);
		for (size_t k = 0; k < N_COMMON; k++)
			if (c->common & common_opts[k].bit)
				fprintf(fp, "%s ", common_opts[k].opt.name);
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
static int cmd_help(int argc, char **argv, const cli_common *co)
{
	(void)co;
	if (argc < 2) {
		print_usage(stdout);
		return CLI_OK;
	}
	if (!strcmp(argv[1], "--list")) {
		for (int i = 0; cli_commands[i]; i++)
			printf("%s\t%s\n", cli_commands[i]->name, cli_commands[i]->synopsis);
		return CLI_OK;
	}
	if (!strcmp(argv[1], "--man")) {
		print_man(stdout);
		return CLI_OK;
	}
	if (!strcmp(argv[1], "--completion")) {
		print_completion(stdout);
		return CLI_OK;
	}
	const cli_cmd *c = cli_command_find(argv[1]);
	if (!c)
		return unknown_command(argv[1]);
	cli_command_help(c, stdout);
	return CLI_OK;
}

static const cli_opt help_options[] = {
	{ "--list", NULL, "one line per command: its name, a tab, its synopsis" },
	{ "--man", NULL, "the man page, flightstand(1), in roff" },
	{ "--completion", NULL, "the bash completion script" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_help = {
	"help", cmd_help, "[COMMAND | --list | --man | --completion]",
	"the command list, or one command's options",
	help_options, 0
};

static int cmd_tui(int argc, char **argv, const cli_common *co)
{
	(void)co;
	return fs_tui_main(argc, argv);
}

static const cli_opt tui_options[] = {
	{ "--ascii", NULL, "plain ASCII charts and frames (no braille)" },
	{ "--keys", "FILE", "replay the keys of FILE headlessly (one key a line: "
	  "F2, Enter, Down, Tab, Ctrl-S, q, text:1.6, resize:70x20)" },
	{ "--dump", "FILE", "with --keys: write the final screen there as text" },
	{ "--size", "COLSxLINES", "size of the scripted terminal (default 100x30)" },
	{ "--integrator", "discrete|cvode", "the firings' integrator (default: "
	  "the preset's run.integrator)" },
	{ "--set", "PATH=VALUE", "override a preset field before the first screen "
	  "(repeatable; the TUI reads it itself)" },
	{ NULL, NULL, NULL }
};

const cli_cmd cli_cmd_tui = {
	"tui", cmd_tui,
	"[PRESET] [--set PATH=VALUE]... [--ascii] [--keys FILE [--dump FILE]] "
	"[--size COLSxLINES] [--integrator discrete|cvode]",
	"the interactive workbench (scripted with --keys)",
	tui_options, 0
};

/* ---- the shared options ----------------------------------------------- */

static int bad_opt(const cli_cmd *c, const char *opt, const char *fmt,
		   const char *val)
{
	fprintf(stderr, "flightstand %s: %s: ", c->name, opt);
	fprintf(stderr, fmt, val);
	fputc('\n', stderr);
	return CLI_BAD_INPUT;
}

static int set_common(const cli_cmd *c, cli_common *co, const char *o,
		      const char *v)
{
	if (!strcmp(o, "--set")) {
		const char *eq = strchr(v, '=');
		if (!eq || eq == v || !eq[1])
			return bad_opt(c, o, "'%s': expected PATH=VALUE, e.g. "
				       "--set strut.k=5e5", v);
		if (co->n_sets == CLI_MAX_SETS)
			return bad_opt(c, o, "more than %s overrides", "64");
		co->sets[co->n_sets++] = v;
		return CLI_OK;
	}
	if (!strcmp(o, "--mode")) {
		fs_mode m;
		if (!fs_mode_parse(v, &m))
			return bad_opt(c, o, "'%s': expected stand, flight or analog", v);
		co->mode = v;
		return CLI_OK;
	}
	if (!strcmp(o, "--integrator")) {
		if (strcmp(v, "discrete") && strcmp(v, "cvode"))
			return bad_opt(c, o, "'%s': expected discrete or cvode", v);
		co->integrator = v;
		return CLI_OK;
	}
	if (!strcmp(o, "--threads")) {
		char *end;
		long t = strtol(v, &end, 10);
		if (end == v || *end || t < 1 || t > 256)
			return bad_opt(c, o, "'%s': expected a whole number from 1 to 256", v);
		co->threads = (int)t;
		return CLI_OK;
	}
	if (!strcmp(o, "--plot") && !plot_device(v))
		return bad_opt(c, o, "'%s': give a file name ending in .svg, .png or .pdf", v);
	const char **dst = !strcmp(o, "--json") ? &co->json
			 : !strcmp(o, "--plot") ? &co->plot : &co->csv;
	if (*dst)
		return bad_opt(c, o, "given twice (the second is '%s')", v);
	*dst = v;
	return CLI_OK;
}

static const cli_opt *find_opt(const cli_cmd *c, const char *name, bool *common)
{
	*common = false;
	for (const cli_opt *o = c->options; o && o->name; o++)
		if (!strcmp(o->name, name))
			return o;
	*common = true;
	for (size_t i = 0; i < N_COMMON; i++)
		if ((c->common & common_opts[i].bit) && !strcmp(common_opts[i].opt.name, name))
			return &common_opts[i].opt;
	return NULL;
}

static int unknown_option(const cli_cmd *c, const char *o)
{
	const char *names[64];
	int n = 0;
	for (const cli_opt *p = c->options; p && p->name && n < 60; p++)
		names[n++] = p->name;
	for (size_t i = 0; i < N_COMMON; i++)
		if (c->common & common_opts[i].bit)
			names[n++] = common_opts[i].opt.name;
	names[n++] = help_opt.name;
	char msg[256] = "";
	suggest(msg, sizeof msg, o, names, n);
	fprintf(stderr, "flightstand %s: %s: unknown option%s (flightstand %s "
		"--help lists them)\n", c->name, o, msg, c->name);
	return CLI_BAD_INPUT;
}

/* Takes the shared options out of argv into *co, in place, and checks that
 * every other option is the command's and has its value.  *help is set on
 * --help / -h.  Returns a CLI code; *argc is the new count. */
static int parse_common(const cli_cmd *c, int *argc, char **argv,
			cli_common *co, bool *help)
{
	int j = 1;
	for (int i = 1; i < *argc; i++) {
		const char *a = argv[i];
		if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
			*help = true;
			return CLI_OK;
		}
		if (a[0] != '-' || !a[1]) { /* an operand, or "-" */
			argv[j++] = argv[i];
			continue;
		}
		bool common;
		const cli_opt *o = find_opt(c, a, &common);
		if (!o)
			return unknown_option(c, a);
		if (o->arg && i + 1 >= *argc)
			return bad_opt(c, a, "needs a value (%s)", o->arg);
		if (common) {
			int rc = set_common(c, co, a, argv[++i]);
			if (rc)
				return rc;
			continue;
		}
		argv[j++] = argv[i];
		if (o->arg)
			argv[j++] = argv[++i];
	}
	argv[j] = NULL;
	*argc = j;
	return CLI_OK;
}

/* ---- dispatch --------------------------------------------------------- */

int cli_dispatch(int argc, char **argv)
{
	if (argc < 2) {
		print_usage(stderr);
		return CLI_BAD_INPUT;
	}
	const char *name = argv[1];
	if (!strcmp(name, "--help") || !strcmp(name, "-h")) {
		print_usage(stdout);
		return CLI_OK;
	}
	if (!strcmp(name, "--version")) {
		printf("flightstand %s\n", FS_VERSION);
		return CLI_OK;
	}
	const cli_cmd *c = cli_command_find(name);
	if (!c)
		return unknown_command(name);
	cli_common co;
	memset(&co, 0, sizeof co);
	bool help = false;
	int n = argc - 1;
	int rc = parse_common(c, &n, argv + 1, &co, &help);
	if (help) {
		cli_command_help(c, stdout);
		return CLI_OK;
	}
	return rc ? rc : c->run(n, argv + 1, &co);
}

/* ---- --plot ----------------------------------------------------------- */

int cli_plot(const cli_common *co, const plot_figure *fig)
{
	if (!co->plot)
		return CLI_OK;
	char msg[512];
	if (plot_write(fig, co->plot, msg, sizeof msg)) {
		fprintf(stderr, "flightstand: %s\n", msg);
		return CLI_FAILURE;
	}
	return CLI_OK;
}
