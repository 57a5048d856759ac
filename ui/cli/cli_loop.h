/*
 * cli_loop.h - the open loop that `margins`, `nichols` and `rlocus` share:
 * a transfer function given as num/den, zeros-poles-gain or a preset's own
 * stand loop (standloop.h), optionally sampled with a hold (--hold zoh|foh|
 * impulse, MATLAB's c2d conventions, loop.h; ZOH by default as in the TUI),
 * with a transport lag and a gain (SADSAP, seed 001 §3.2).
 */
#ifndef FS_CLI_LOOP_H
#define FS_CLI_LOOP_H

#include <stdbool.h>

#include "cli/cli.h"
#include "analysis/loop.h"

typedef struct {
	const char *cmd, *num, *den, *zpk, *preset;
	const cli_common *co;                /* --set, --json, --csv           */
	double ts, delay, gain, wmin, wmax, at;
	double crit_lo, crit_hi, delay_frac; /* --critical LO:HI, --delay-frac */
	double k_lo, k_hi;                   /* rlocus --gains LO:HI:N         */
	bool kroeger;                        /* --kroeger: eq. 8.2's |J H|     */
	bool live;                           /* --live: the live computer's loop */
	bool adaptive;                       /* nichols --adaptive             */
	int k_n;
	bool critical;
	bool have_ts, have_hold;
	fs_hold hold;                        /* --hold (default ZOH)           */
	int points;
	double max_memory_mb;                /* --max-memory: grid MB, 0 = core's */
} cli_loop_args;

/* Callbacks of the loop rows (cli_loop.c). */
int cli_loop_ts(void *a, const char *opt, const char *v);
int cli_loop_hold(void *a, const char *opt, const char *v);
int cli_loop_zoh(void *a, const char *opt, const char *v);
int cli_loop_max_memory(void *a, const char *opt, const char *v);
int cli_loop_gains(void *a, const char *opt, const char *v);
int cli_loop_critical(void *a, const char *opt, const char *v);

/* The option rows every loop command has, for its cli_cmd options list. */
#define CLI_LOOP_OPTIONS \
	CLI_STRING("--num", cli_loop_args, num, "\"b_m ... b_0\"", \
		   "numerator coefficients, highest power first"), \
	CLI_STRING("--den", cli_loop_args, den, "\"a_n ... a_0\"", \
		   "denominator coefficients, highest power first"), \
	CLI_STRING("--zpk", cli_loop_args, zpk, "\"Z;P;K\"", \
		   "zeros;poles;gain, e.g. \";-1,-2+1j,-2-1j;10\""), \
	CLI_STRING("--preset", cli_loop_args, preset, "P", \
		   "the same as the PRESET operand"), \
	CLI_NUMBER("--at", cli_loop_args, at, "T", 0, 0, 0, NULL, \
		   "with a PRESET: the motor mass at time T s (default 0)"), \
	CLI_CALLBACK("--ts", "T", cli_loop_ts, "sample the loop with period T s"), \
	CLI_CALLBACK("--hold", "zoh|foh|impulse", cli_loop_hold, \
		     "with --ts: the hold, as MATLAB's c2d (default zoh)"), \
	CLI_CALLBACK("--zoh", NULL, cli_loop_zoh, "with --ts: the same as --hold zoh"), \
	CLI_NUMBER("--delay", cli_loop_args, delay, "D", 0, 0, 0, NULL, \
		   "transport lag D s"), \
	CLI_NUMBER("--gain", cli_loop_args, gain, "K", 0, 0, 0, NULL, \
		   "scale the loop by K (default 1)"), \
	CLI_CALLBACK("--max-memory", "MB", cli_loop_max_memory, \
		     "frequency grid memory allowed (default 512 MB)")

/* The loop as the synopsis gives it: one of the three (PRESET: the
 * stand's own loop, broken at the actuator command; --preset P the same),
 * then sampling. */
#define CLI_LOOP_SYNOPSIS \
	"(PRESET [{--at}] | {--num} {--den} | {--zpk}) [{--ts} [{--hold}]]"

/* Parses argv (argv[0] = the command) into *a; co is kept for the loader.
 * Bad input gets one line on stderr naming the option; returns a CLI code. */
int cli_loop_parse(int argc, char **argv, const cli_common *co,
		   cli_loop_args *a);

/* The loop of the arguments, sampled, delayed and scaled, into *l (OUT,
 * the caller frees it with fs_loop_free); returns a CLI exit code. */
int cli_loop_build(const cli_loop_args *a, fs_loop **l);

/* For a sampled loop (--ts T) stable at T: the longest shorter period, on
 * the grid of the live arming's band check (sampledloop.h:
 * FS_SAMPLEDLOOP_BAND_STEPS a decade, down to T / FS_SAMPLEDLOOP_BAND_SPAN)
 * at which the same loop with the same lag is unstable by its closed-loop
 * poles, or 0 when there is none (or the loop is continuous); *lowest
 * (OUT) the shortest unstable one on the grid.  A loop stable past such a
 * band is stable by aliasing.  Errors of the shorter periods' loops count
 * as no band.  The grid stops where the lag is more than
 * CLI_LOOP_BAND_MAX_LAG samples (each a state of the discrete loop). */
#define CLI_LOOP_BAND_MAX_LAG 64
double cli_loop_band(const cli_loop_args *a, double *lowest);

/* "flightstand CMD: OPT: msg" on stderr; returns CLI_BAD_INPUT. */
int cli_loop_bad(const cli_loop_args *a, const char *opt, const char *msg);

#endif
