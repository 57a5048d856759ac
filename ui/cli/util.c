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

#include "cli/cli.h"
#include "common/overrides.h"
#include "base/safefile.h"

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
	if (fp == stdout)
		return cli_finish_stdout(CLI_OK);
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

/* Set once the failed write to stdout has been said: one line, not two. */
static bool stdout_said;

int cli_finish_stdout(int rc)
{
	errno = 0;
	if (fflush(stdout) == 0 && !ferror(stdout))
		return rc;
	if (!stdout_said)
		fprintf(stderr, "flightstand: standard output: cannot write: %s\n",
			errno ? strerror(errno) : "an earlier write failed");
	stdout_said = true;
	return rc == CLI_OK || rc == CLI_CHECK_FAIL ? CLI_FAILURE : rc;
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

#ifndef FS_DATA_DIR
#define FS_DATA_DIR "/usr/local/share/flightstand"
#endif
#ifndef FS_BINDIR
#define FS_BINDIR "bin"
#endif
#ifndef FS_DATADIR_REL
#define FS_DATADIR_REL "share/flightstand"
#endif
#define CLI_DEFAULT_PRESET "presets/kroeger-ch7.yaml"

/* The data directory beside the running binary: /P/bin/flightstand gives
 * /P/share/flightstand (with the install's bindir and datadir); "" when
 * the binary is not in a bindir. */
static void data_dir_of_exe(char *buf, size_t n)
{
	char exe[FS_PATH_MAX];
	buf[0] = '\0';
	ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
	if (len <= 0 || FS_BINDIR[0] == '/')
		return;
	exe[len] = '\0';
	char *slash = strrchr(exe, '/');
	if (!slash)
		return;
	*slash = '\0'; /* the binary's directory */
	size_t bl = strlen(FS_BINDIR), dl = strlen(exe);
	if (dl <= bl || strcmp(exe + dl - bl, FS_BINDIR) || exe[dl - bl - 1] != '/')
		return;
	exe[dl - bl - 1] = '\0'; /* its prefix */
	snprintf(buf, n, "%s/%s", exe, FS_DATADIR_REL);
}

bool cli_default_preset(char *buf, size_t n, char *looked, size_t ln)
{
	char exe_dir[FS_PATH_MAX];
	data_dir_of_exe(exe_dir, sizeof exe_dir);
	const char *env = getenv("FLIGHTSTAND_DATA_DIR");
	const char *dirs[4];
	int nd = 0;
	dirs[nd++] = ".";
	if (env && env[0])
		dirs[nd++] = env;
	dirs[nd++] = FS_DATA_DIR;
	if (exe_dir[0] && strcmp(exe_dir, FS_DATA_DIR))
		dirs[nd++] = exe_dir;
	size_t used = 0;
	if (ln)
		looked[0] = '\0';
	for (int i = 0; i < nd; i++) {
		char path[FS_PATH_MAX + 32];
		if (i == 0)
			snprintf(path, sizeof path, "%s", CLI_DEFAULT_PRESET);
		else
			snprintf(path, sizeof path, "%s/%s", dirs[i], CLI_DEFAULT_PRESET);
		if (access(path, R_OK) == 0) {
			snprintf(buf, n, "%s", path);
			return true;
		}
		char cwd[FS_PATH_MAX];
		if (i == 0 && getcwd(cwd, sizeof cwd))
			snprintf(path, sizeof path, "%s/%s", strcmp(cwd, "/") ? cwd : "",
				 CLI_DEFAULT_PRESET);
		if (used < ln)
			used += (size_t)snprintf(looked + used, ln - used, "%s%s",
						 i == 0 ? "" : i == nd - 1 ? " and " : ", ",
						 path);
	}
	return false;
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
