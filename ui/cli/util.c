/*
 * util.c - the helpers every command shares: the one-line failure, output
 * files through the safe write, the preset with its overrides, polynomial
 * coefficients and Ctrl-C.  The front end parses arguments and formats
 * results; every number comes from the core library.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "overrides.h"
#include "safefile.h"

int cli_fail(fs_status s, const char *msg)
{
	fprintf(stderr, "flightstand: %s\n", msg);
	return s == FS_OK ? CLI_FAILURE : fs_status_exit_code(s);
}

/* The safe writes open at once (a command writes a CSV and a JSON file). */
#define CLI_MAX_OUT 8
static fs_safefile *open_out[CLI_MAX_OUT];

FILE *cli_open_out(const char *path)
{
	if (strcmp(path, "-") == 0)
		return stdout;
	int slot = 0;
	while (slot < CLI_MAX_OUT && open_out[slot])
		slot++;
	fs_error err;
	fs_status s = slot == CLI_MAX_OUT
		? fs_error_set(&err, FS_ERR_IO, "%s: cannot write: too many "
			       "output files", path)
		: fs_safefile_open(path, FS_SAFEFILE_REPLACE, &open_out[slot], &err);
	if (s) {
		fprintf(stderr, "flightstand: %s\n", err.msg);
		return NULL;
	}
	return fs_safefile_stream(open_out[slot]);
}

int cli_close_out(FILE *fp)
{
	if (!fp)
		return CLI_FAILURE;
	if (fp == stdout) {
		if (fflush(fp) == 0 && !ferror(fp))
			return CLI_OK;
		fprintf(stderr, "flightstand: standard output: cannot write: %s\n",
			strerror(errno ? errno : EIO));
		return CLI_FAILURE;
	}
	for (int i = 0; i < CLI_MAX_OUT; i++) {
		if (!open_out[i] || fs_safefile_stream(open_out[i]) != fp)
			continue;
		fs_error err;
		if (fs_safefile_commit(&open_out[i], &err) == FS_OK)
			return CLI_OK;
		fprintf(stderr, "flightstand: %s\n", err.msg);
		return CLI_FAILURE;
	}
	return CLI_FAILURE;
}

void cli_abort_out(FILE *fp)
{
	for (int i = 0; fp && fp != stdout && i < CLI_MAX_OUT; i++)
		if (open_out[i] && fs_safefile_stream(open_out[i]) == fp)
			fs_safefile_abort(&open_out[i]);
}

fs_status cli_load_preset(const char *path, const cli_common *co,
			  fs_config *cfg, fs_error *err)
{
	fs_overrides ov = { NULL, 0, NULL, NULL };
	if (co)
		ov = (fs_overrides){ co->sets.v, co->sets.n, co->mode, co->integrator };
	return fs_overrides_load(path, &ov, cfg, err);
}

int cli_parse_poly(const char *cmd, const char *opt, const char *text,
		   double *c, int max, int min, int *n_out)
{
	int n = 0;
	for (const char *p = text;;) {
		p += strspn(p, " \t\n,");
		if (!*p)
			break;
		char *end;
		double v = strtod(p, &end);
		size_t len = strcspn(p, " \t\n,");
		if (end == p || (size_t)(end - p) != len || !isfinite(v)) {
			fprintf(stderr, "flightstand %s: %s: '%.*s' (coefficient %d) is "
				"not a finite number; give the coefficients highest power "
				"first, e.g. %s \"1 2 3\"\n", cmd, opt, (int)len, p, n + 1, opt);
			return CLI_BAD_INPUT;
		}
		if (n == max) {
			fprintf(stderr, "flightstand %s: %s: more than %d coefficients\n",
				cmd, opt, max);
			return CLI_BAD_INPUT;
		}
		c[n++] = v;
		p = end;
	}
	if (n < min) {
		fprintf(stderr, "flightstand %s: %s: got %d coefficient%s, need at "
			"least %d, e.g. %s \"1 2 3\"\n", cmd, opt, n, n == 1 ? "" : "s",
			min, opt);
		return CLI_BAD_INPUT;
	}
	*n_out = n;
	return CLI_OK;
}

static volatile int interrupted;
static struct sigaction old_sigint;

static void on_sigint(int sig)
{
	(void)sig;
	interrupted = 1;
}

volatile int *cli_sigint_arm(void)
{
	struct sigaction sa = {0};
	sa.sa_handler = on_sigint;
	interrupted = 0;
	sigaction(SIGINT, &sa, &old_sigint);
	return &interrupted;
}

void cli_sigint_disarm(void)
{
	sigaction(SIGINT, &old_sigint, NULL);
}
