/*
 * cli.h - shared pieces of the headless front end: exit codes, output files
 * ("-" = stdout) and the subcommand entry points.
 */
#ifndef FS_CLI_H
#define FS_CLI_H

#include <stdio.h>

#include "config.h"
#include "loop.h"
#include "plot.h"
#include "status.h"

/* The exit codes, shared with the TUI (status.h). */
enum {
	CLI_OK = FS_EXIT_OK,                 /* success                     */
	CLI_CHECK_FAIL = FS_EXIT_CHECK_FAIL, /* a check failed              */
	CLI_BAD_INPUT = FS_EXIT_BAD_INPUT,   /* bad input: one stderr line  */
	CLI_FAILURE = FS_EXIT_FAILURE,       /* solver or I/O failure       */
	CLI_TRIPPED = 4                      /* a live interlock tripped    */
};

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
/* Drops a file of cli_open_out unwritten (the old file stays). */
void cli_abort_out(FILE *fp);

/* ---- the command table (commands.c) ---------------------------------- */

#define CLI_MAX_SETS 64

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
	CLI_O_PLOT = 1 << 6        /* --plot FILE.svg|png|pdf                 */
};

typedef struct {
	const char *sets[CLI_MAX_SETS]; /* "PATH=VALUE", in the order given */
	int n_sets;
	const char *json, *csv; /* output files, "-" = stdout               */
	const char *mode;       /* checked by fs_mode_parse                 */
	int threads;            /* 1 ... 256; 0 = one per core              */
	const char *integrator; /* run.integrator, applied after the sets   */
	const char *plot;       /* a figure file, its format by extension   */
} cli_common;

/* One option of a command: its name, the value it takes (NULL: a flag)
 * and one line of help.  A command's list ends with { NULL }. */
typedef struct {
	const char *name, *arg, *help;
} cli_opt;

/* One row of the command table: dispatch, --help, `help CMD`, the command
 * list, suggestions, the man page and the bash completion all read it.
 * run gets argv[0] = the command's name and only the command's own
 * options (the common ones are in *co); it returns a CLI exit code. */
typedef struct cli_cmd {
	const char *name;
	int (*run)(int argc, char **argv, const cli_common *co);
	const char *synopsis; /* the arguments after the name             */
	const char *summary;  /* one line, lower case, no full stop       */
	const cli_opt *options;
	unsigned common;      /* the CLI_O_* options it takes             */
} cli_cmd;

/* The table, in the order of `flightstand --help`; NULL-terminated. */
extern const cli_cmd *const cli_commands[];

/* The row named name, or NULL. */
const cli_cmd *cli_command_find(const char *name);

/* Runs `flightstand ARGV...` (argv[0] = the program): --help, --version,
 * help, the command; returns the process exit code. */
int cli_dispatch(int argc, char **argv);

/* Prints `flightstand NAME --help` of c on fp. */
void cli_command_help(const cli_cmd *c, FILE *fp);

/* Writes fig to co->plot when --plot was given (plot.h); returns a CLI
 * exit code (CLI_FAILURE with a message when it cannot be written). */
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

/* Walks "PRESET --opt VALUE ..." arguments: the one positional argument
 * into *preset, each option and its value to opt(ud, option, value).
 * Problems go to usage(message); returns a CLI exit code. */
typedef int (*cli_opt_fn)(void *ud, const char *opt, const char *value);
int cli_parse_pairs(int argc, char **argv, const char **preset, cli_opt_fn opt,
		    void *ud, int (*usage)(const char *msg));

/* Parses polynomial coefficients (highest power first) separated by spaces
 * or commas into c[0..max); at least min of them.  A bad token gets one
 * line on stderr naming cmd, opt and the coefficient; returns a CLI code. */
int cli_parse_poly(const char *cmd, const char *opt, const char *text,
		   double *c, int max, int min, int *n_out);

/* Ctrl-C for long work: while armed, SIGINT sets the returned flag (for a
 * core cancel argument) instead of killing the process. */
volatile int *cli_sigint_arm(void);
void cli_sigint_disarm(void);

/* Margins of l printed (unless json is "-") and as JSON into json (NULL:
 * none) over n_points frequencies (0: 2000); returns a CLI exit code. */
int margins_report(fs_loop *l, const char *json, int n_points);

#endif
