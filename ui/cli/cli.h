/*
 * cli.h - shared pieces of the headless front end: exit codes, output files
 * ("-" = stdout) and the subcommand entry points.
 */
#ifndef FS_CLI_H
#define FS_CLI_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "model/config.h"
#include "analysis/loop.h"
#include "plot/plot.h"
#include "base/status.h"

/* The exit codes: one row each, which `flightstand --help`, the man page's
 * EXIT STATUS and docs/cli.md print whole.  The first four are the core's
 * (status.h), shared with the TUI. */
#define CLI_EXIT_LIST(X) \
	X(CLI_OK, 0, "success") \
	X(CLI_CHECK_FAIL, 1, "a check failed") \
	X(CLI_BAD_INPUT, 2, "bad input: one line on standard error names the " \
	  "file, line, column and field, or the option") \
	X(CLI_FAILURE, 3, "could not write or run: a solver, system or I/O " \
	  "failure; a write that failed is never exit 0") \
	X(CLI_TRIPPED, 4, "a live interlock tripped") \
	X(CLI_REFUSED, 5, "live refused to arm: a margin, a rig or a preset " \
	  "check said no, and the reason is printed") \
	X(CLI_INTERRUPTED, 130, "interrupted: Ctrl-C stopped a sweep, a Monte " \
	  "Carlo run or a tuning; what finished is written")

#define CLI_EXIT_ENUM(name, code, text) name = code,
enum { CLI_EXIT_LIST(CLI_EXIT_ENUM) };
#undef CLI_EXIT_ENUM

_Static_assert((int)CLI_OK == (int)FS_EXIT_OK &&
	       (int)CLI_CHECK_FAIL == (int)FS_EXIT_CHECK_FAIL &&
	       (int)CLI_BAD_INPUT == (int)FS_EXIT_BAD_INPUT &&
	       (int)CLI_FAILURE == (int)FS_EXIT_FAILURE,
	       "the CLI's exit codes are the core's");

/* One row of the exit-code table. */
typedef struct {
	int code;
	const char *text; /* lower case, no full stop */
} cli_exit_code;

/* The table, in order; *n gets its length. */
const cli_exit_code *cli_exit_codes(size_t *n);

/* Prints "flightstand: msg" on stderr and returns the exit code of s. */
int cli_fail(fs_status s, const char *msg);

/* Opens path for writing ("-" = stdout) through the core's safe write
 * (safefile.h: temp file beside it, checked writes, fsync, rename); NULL
 * with a message on stderr on failure. */
FILE *cli_open_out(const char *path);
/* Finishes a file of cli_open_out: every write checked, fsync, rename (for
 * stdout: flush checked).  Returns CLI_OK, or CLI_FAILURE with "PATH: cannot
 * write: REASON" on stderr; the old file is then intact. */
int cli_close_out(FILE *fp);
/* Flushes stdout and checks every write to it so far (a full disk, a
 * closed descriptor, /dev/full): rc when they all went through, else
 * "standard output: cannot write: REASON" on stderr (once per process) and
 * CLI_FAILURE in place of CLI_OK or CLI_CHECK_FAIL (a trip, a refusal or
 * an interruption keeps its own code).  cli_dispatch calls it last, so no
 * command's output to stdout is ever lost with exit 0. */
int cli_finish_stdout(int rc);
/* Drops a file of cli_open_out unwritten (the old file stays). */
void cli_abort_out(FILE *fp);

/* ---- the command table (commands.c) ---------------------------------- */

#define CLI_MAX_SETS 64
#define CLI_MAX_LIST CLI_MAX_SETS

/* The values of a repeatable option (or the operands), in the order given. */
typedef struct {
	const char *v[CLI_MAX_LIST];
	int n;
} cli_list;

/* ---- options, declared once (git's parse-options) --------------------
 *
 * Every option of a command is one cli_opt row: its name, its type, where
 * its value goes (a member of the command's argument struct, by offset),
 * the name of its value and one line of help.  The dispatcher, the parser
 * (cli_parse), the usage line, --help, the man page and the bash
 * completion all read the rows, so none of them can name an option the
 * command does not take or leave out one it does. */
typedef enum {
	CLI_T_FLAG,     /* bool = true; takes no value                      */
	CLI_T_STRING,   /* const char * = the value                         */
	CLI_T_LIST,     /* cli_list: the value appended (repeatable)        */
	CLI_T_NUMBER,   /* double: a finite number within [lo, hi]          */
	CLI_T_INT,      /* int: a whole number within [lo, hi]              */
	CLI_T_ENUM,     /* const char * = the value, one of arg's "a|b|c"   */
	CLI_T_CALLBACK  /* cb(args, option, value); value NULL when arg is  */
} cli_opt_type;

enum {
	CLI_F_LO_OPEN = 1 << 0,  /* NUMBER: lo itself is refused              */
	CLI_F_HI_OPEN = 1 << 1,  /* NUMBER: hi itself is refused              */
	CLI_F_QUOTE = 1 << 2,    /* a bad value's message starts "'VALUE': "  */
	CLI_F_ONCE = 1 << 3,     /* STRING: refused when given twice          */
	CLI_F_REQUIRED = 1 << 4, /* shown without brackets in the usage line  */
	CLI_F_REPEAT = 1 << 5    /* CALLBACK: "..." after it in the usage     */
};

typedef int (*cli_opt_cb)(void *args, const char *opt, const char *value);

typedef struct cli_opt {
	const char *name;  /* "--rate"; NULL ends a command's list          */
	char short_name;   /* 'h' for -h, or 0                              */
	cli_opt_type type;
	size_t target;     /* offsetof the member in the argument struct    */
	const char *arg;   /* the value's name ("HZ"); NULL: a flag         */
	const char *help;  /* one line                                      */
	double lo, hi;     /* NUMBER, INT: the range (both 0: any value)    */
	unsigned flags;    /* CLI_F_*                                       */
	const char *what;  /* a bad value's message (NULL: the type's own)  */
	cli_opt_cb cb;     /* CALLBACK                                      */
} cli_opt;

/* The offset of member m of T, which must have type `type` (a compile-time
 * check, so a row cannot write a double into a string). */
#define CLI_AT(T, m, type) \
	(offsetof(T, m) + 0 * sizeof(char[_Generic(((T *)0)->m, type: 1)]))

#define CLI_FLAG(n, T, m, h) \
	{ .name = (n), .type = CLI_T_FLAG, .target = CLI_AT(T, m, bool), .help = (h) }
#define CLI_STRING(n, T, m, a, h) \
	{ .name = (n), .type = CLI_T_STRING, .target = CLI_AT(T, m, const char *), \
	  .arg = (a), .help = (h) }
#define CLI_LIST(n, T, m, a, h) \
	{ .name = (n), .type = CLI_T_LIST, .target = CLI_AT(T, m, cli_list), \
	  .arg = (a), .help = (h) }
#define CLI_NUMBER(n, T, m, a, l, u, fl, w, h) \
	{ .name = (n), .type = CLI_T_NUMBER, .target = CLI_AT(T, m, double), \
	  .arg = (a), .help = (h), .lo = (l), .hi = (u), .flags = (fl), .what = (w) }
#define CLI_INT(n, T, m, a, l, u, fl, w, h) \
	{ .name = (n), .type = CLI_T_INT, .target = CLI_AT(T, m, int), \
	  .arg = (a), .help = (h), .lo = (l), .hi = (u), .flags = (fl), .what = (w) }
#define CLI_ENUM(n, T, m, a, h) \
	{ .name = (n), .type = CLI_T_ENUM, .target = CLI_AT(T, m, const char *), \
	  .arg = (a), .help = (h), .flags = CLI_F_QUOTE }
#define CLI_CALLBACK(n, a, fn, h) \
	{ .name = (n), .type = CLI_T_CALLBACK, .arg = (a), .help = (h), .cb = (fn) }
#define CLI_END { .name = NULL }

/* The options several commands share, parsed once for every command by
 * cli_dispatch() from the CLI_O_* bits of the command's row, and removed
 * from argv before the handler runs.  Unset fields are NULL / 0. */
enum {
	CLI_O_SET = 1 << 0,     /* --set PATH=VALUE, repeatable              */
	CLI_O_JSON = 1 << 1,    /* --json FILE                               */
	CLI_O_CSV = 1 << 2,     /* --csv FILE                                */
	CLI_O_MODE = 1 << 3,    /* --mode stand|flight|analog                */
	CLI_O_THREADS = 1 << 4, /* --threads N                               */
	CLI_O_INTEGRATOR = 1 << 5, /* --integrator discrete|cvode            */
	CLI_O_PLOT = 1 << 6,       /* --plot FILE.svg|png|pdf                 */
	CLI_O_MOTOR = 1 << 7       /* --motor NAME: --set thrust.motor=NAME   */
};

typedef struct {
	cli_list sets;          /* "PATH=VALUE", in the order given         */
	const char *json, *csv; /* output files, "-" = stdout               */
	const char *mode;       /* stand, flight or analog                  */
	int threads;            /* 1 ... 256; 0 = one per core              */
	const char *integrator; /* run.integrator, applied after the sets   */
	const char *plot;       /* a figure file, its format by extension   */
	int plot_w, plot_h;     /* --plot-size WxH (0: the figure's own)    */
	double font_scale;      /* --font-scale F (0: 1)                    */
} cli_common;

enum {
	/* a bad value of one of the command's own options is reported with
	   " (usage: flightstand NAME SYNOPSIS)" after it */
	CLI_C_USAGE_IN_ERRORS = 1 << 0
};

/* One row of the command table: dispatch, --help, `help CMD`, the command
 * list, suggestions, the man page and the bash completion all read it.
 * run gets argv[0] = the command's name, its operands and its own options
 * (each "--opt=value" already split in two; the common ones are in *co);
 * it parses them with cli_parse and returns a CLI exit code.
 *
 * synopsis is what the usage line says besides the rows: the operands and
 * how options combine, with {--opt} standing for the row's "--opt ARG".
 * Every row the synopsis does not name is appended to it, as "[--opt
 * ARG]" ("...": repeatable; no brackets: CLI_F_REQUIRED), own rows first
 * and then the common ones, in the order of --help. */
typedef struct cli_cmd {
	const char *name;
	int (*run)(int argc, char **argv, const cli_common *co);
	const char *synopsis; /* operands and groups; {--opt} = a row    */
	const char *summary;  /* one line, lower case, no full stop       */
	const cli_opt *options;
	unsigned common;      /* the CLI_O_* options it takes             */
	unsigned flags;       /* CLI_C_*                                  */
} cli_cmd;

/* Parses the command's own options of argv (as run gets them) into the
 * struct at args by c's rows, and its operands into *operands (in order).
 * A bad value gets one line on stderr naming the option; returns a CLI
 * exit code. */
int cli_parse(const cli_cmd *c, int argc, char **argv, void *args,
	      cli_list *operands);

/* The rows of the options several commands share (--set, --mode, ...),
 * ended by CLI_END, their targets members of cli_common; the CLI_O_* bit
 * of one of them. */
const cli_opt *cli_common_options(void);
unsigned cli_common_bit(const cli_opt *o);

/* Applies value v of option o to the struct at base by o's type; a bad
 * value gets one line on stderr.  Returns a CLI exit code. */
int cli_opt_apply(const cli_cmd *c, const cli_opt *o, void *base, const char *v);

/* "flightstand NAME: --opt: ['VALUE': ]what" on stderr (with the usage
 * after it for an own option of a CLI_C_USAGE_IN_ERRORS command);
 * returns CLI_BAD_INPUT. */
int cli_bad_value(const cli_cmd *c, const cli_opt *o, const char *value,
		  const char *what);

/* "flightstand NAME: OPT: unknown option; did you mean ...?"; returns
 * CLI_BAD_INPUT. */
int cli_unknown_option(const cli_cmd *c, const char *opt);

/* The whole usage line of c after "flightstand NAME " into buf. */
void cli_synopsis(const cli_cmd *c, char *buf, size_t n);

/* "flightstand NAME: msg (usage: flightstand NAME SYNOPSIS)" on stderr;
 * returns CLI_BAD_INPUT. */
int cli_usage_error(const cli_cmd *c, const char *msg);

/* The table, in the order of `flightstand --help`; NULL-terminated. */
extern const cli_cmd *const cli_commands[];

/* The row named name, or NULL. */
const cli_cmd *cli_command_find(const char *name);

/* Runs `flightstand ARGV...` (argv[0] = the program): --help, --version,
 * help, the command; returns the process exit code. */
int cli_dispatch(int argc, char **argv);

/* Prints `flightstand NAME --help` of c on fp. */
void cli_command_help(const cli_cmd *c, FILE *fp);

/* Writes fig to co->plot when --plot was given (plot.h), at --plot-size
 * and --font-scale, its title followed by the --set overrides in force
 * ("TITLE, with reference.e=1.002"); returns a CLI exit code (CLI_FAILURE
 * with a message when it cannot be written). */
int cli_plot(const cli_common *co, const plot_figure *fig);

/* Loads a preset, applies the --set overrides and --mode of co (co may be
 * NULL), then finishes it (preset.h). */
fs_status cli_load_preset(const char *path, const cli_common *co,
			  fs_config *cfg, fs_error *err);

/* The thrust curve of path (format.h's one sniff): a .csv or .eng file
 * converted to *units, or a .yaml preset's thrust with co's --set (then
 * *units becomes its model's; --set on a curve file is refused).  interp
 * applies to files; a preset keeps its own. */
fs_status cli_load_curve(const char *path, const char *motor, fs_interp interp,
			 const cli_common *co, fs_units *units /* IN/OUT */,
			 fs_thrust **th /* OUT */, fs_error *err);

/* Parses polynomial coefficients (highest power first) separated by spaces
 * or commas into c[0..max); at least min of them.  A bad token gets one
 * line on stderr naming cmd, opt and the coefficient; returns a CLI code. */
int cli_parse_poly(const char *cmd, const char *opt, const char *text,
		   double *c, int max, int min, int *n_out);

/* Ctrl-C for long work: while armed, SIGINT sets the returned flag (for a
 * core cancel argument) instead of killing the process. */
volatile int *cli_sigint_arm(void);
void cli_sigint_disarm(void);

/* The default preset, presets/kroeger-ch7.yaml, looked for in order in
 * the working directory, in $FLIGHTSTAND_DATA_DIR (when set), in the
 * data directory of the install (PREFIX/share/flightstand) and in the
 * one beside the running binary's PREFIX (a relocated or DESTDIR
 * install).  Its path into buf and true when found; else false and, in
 * looked, the paths tried ("A, B and C"). */
bool cli_default_preset(char *buf, size_t n, char *looked, size_t ln);

/* Margins of l printed (unless json is "-") and as JSON into json (NULL:
 * none) over n_points frequencies (0: 2000); returns a CLI exit code. */
int margins_report(fs_loop *l, const char *json, int n_points);

#endif
