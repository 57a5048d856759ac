/*
 * cli.h - shared pieces of the headless front end: exit codes, output files
 * ("-" = stdout) and the subcommand entry points.
 */
#ifndef FS_CLI_H
#define FS_CLI_H

#include <stdio.h>

#include "config.h"
#include "loop.h"
#include "status.h"

enum {
	CLI_OK = 0,         /* success                                 */
	CLI_CHECK_FAIL = 1, /* a check failed                          */
	CLI_BAD_INPUT = 2,  /* bad input: one-line message on stderr   */
	CLI_FAILURE = 3     /* solver or I/O failure                   */
};

/* Prints "flightstand: msg" on stderr and returns the exit code of s. */
int cli_fail(fs_status s, const char *msg);

/* Opens path for writing ("-" = stdout); NULL with a message on failure. */
FILE *cli_open_out(const char *path);
void cli_close_out(FILE *fp);

/* Loads a preset, applies n_sets "PATH=VALUE" overrides and an optional
 * --mode (NULL = the preset's), then finishes it (preset.h). */
fs_status cli_load_preset(const char *path, const char *const *sets, int n_sets,
			  const char *mode, fs_config *cfg, fs_error *err);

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

int cmd_run(int argc, char **argv);        /* run and check */
int cmd_modes(int argc, char **argv);
int cmd_routh(int argc, char **argv);  /* Routh-Hurwitz array */
int cmd_sweep(int argc, char **argv);
int cmd_tune(int argc, char **argv);
int cmd_psd(int argc, char **argv);
int cmd_thrust(int argc, char **argv);
int cmd_fit(int argc, char **argv);  /* Fourier fit of x,y points */
int cmd_tsti(int argc, char **argv);  /* TSTI, eq. 10.13 band, eq. 8.5 budget */
int cmd_margins(int argc, char **argv);  /* every crossing, margins, stability */
int cmd_nichols(int argc, char **argv);  /* Nichols locus */
int cmd_rlocus(int argc, char **argv);   /* root locus against gain */
/* Margins of l printed (unless json is "-") and as JSON into json (NULL:
 * none) over n_points frequencies (0: 2000); returns a CLI exit code. */
int margins_report(fs_loop *l, const char *json, int n_points);
int cmd_stabilizer(int argc, char **argv);

#endif
