/*
 * main.c - the flightstand binary: dispatches the headless subcommands
 * (DESIGN §6.2).  The front end parses arguments and formats results; every
 * number comes from the core library.
 */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "preset.h"
#include "tui.h"

static const char usage[] =
	"usage: flightstand COMMAND [ARGS]\n"
	"       flightstand            (on a terminal: the TUI on presets/kroeger-ch7.yaml)\n"
	"\n"
	"commands:\n"
	"  tui [PRESET] [--ascii] [--keys FILE [--dump FILE]] [--size COLSxLINES]\n"
	"             the interactive workbench (scripted with --keys)\n"
	"  run PRESET [--set PATH=VALUE]... [--mode stand|flight|analog]\n"
	"             [--csv FILE] [--json FILE]   simulate a firing\n"
	"  check PRESET [--set PATH=VALUE]... [--mode M] [--json FILE]\n"
	"             run and evaluate the preset's checks (exit 1 on failure)\n"
	"  modes PRESET [--set PATH=VALUE]... [--at T] [--json FILE]\n"
	"             eigenvalues of the stand (with and without stabilizer)\n"
	"             and of the free-free vehicle in flight\n"
	"  routh --poly \"c_n ... c_0\" | --appb --sk X --sc Y [--no-scale] [--json FILE]\n"
	"             Routh-Hurwitz array, RHP count, special cases (eqs. 6.18-6.24)\n"
	"  sweep PRESET [--param PATH=START:STOP:N|PATH=v1,v2,...]... [--metric M,...]\n"
	"             [--set PATH=VALUE]... [--threads N] [--csv FILE] [--json FILE]\n"
	"             a grid of runs on all cores (Ctrl-C keeps what finished)\n"
	"  tune PRESET --vary PATH[,PATH...] --objective METRIC --bounds PATH=LO:HI...\n"
	"             [--algorithm bobyqa|cobyla|direct-l|crs2] [--write PRESET] [--json FILE]\n"
	"             NLopt search for the balance that minimises a run metric\n"
	"  psd PRESET --channel NAME [--mode M] [--window W] [--segment N] [--bands LO:HI,...]\n"
	"             [--from T] [--peaks K] [--csv FILE] [--json FILE]  vibration spectrum\n"
	"  margins (--num \"B\" --den \"A\" | --zpk \"Z;P;K\" | --preset P) [--ts T [--zoh]]\n"
	"             [--delay D] [--gain K] [--points N] [--json FILE]\n"
	"             every gain/phase crossing, margins, closed-loop stability\n"
	"  nichols (--num \"B\" --den \"A\" | --zpk \"Z;P;K\" | --preset P) [--ts T [--zoh]]\n"
	"             [--delay D] [--gain K] [--points N] [--wmin W] [--wmax W]\n"
	"             [--csv FILE] [--json FILE]   Nichols locus (gain, phase)\n"
	"  rlocus (--num \"B\" --den \"A\" | --zpk \"Z;P;K\" | --preset P) [--ts T [--zoh]]\n"
	"             [--delay D] --gains LO:HI:N [--csv FILE] [--json FILE]\n"
	"             closed-loop poles against gain, stability crossings\n"
	"  thrust CURVE.csv|CURVE.eng|PRESET.yaml [--motor NAME] [--check] [--json FILE]\n"
	"             impulse, burn time, peak, average; --check lists every problem\n"
	"  tsti CURVE.csv|CURVE.eng|PRESET.yaml [--zeta Z] [--fn A:B:N | --wn A:B:N] [--log]\n"
	"             [--rated T] [--interp linear|steffen] [--motor NAME]\n"
	"             [--budget ef=E,ea=E,em=E,mu=M[,target=E]] [--csv FILE] [--json FILE]\n"
	"             thrust spectral transient intensity, band vs eq. 10.13, eq. 8.5 budget\n"
	"  fit POINTS.csv --terms N [--period P] [--csv FILE] [--json FILE]\n"
	"             Fourier series of unequally spaced x,y points (seed 002 App. A)\n"
	"  stabilizer [--omega W] [--mvm M] [--sk S] [--zeta Z] [--json FILE]\n"
	"             design the stabilizer-damper (eqs. 6.62-6.73, any S_k, zeta)\n"
	"  stabilizer --scheme 6.37|6.42|6.48|6.49 --sk S --zeta Z --beta A:B:N\n"
	"             [--csv FILE] [--json FILE]  energy dissipation (Tables C-1..C-4)\n"
	"\n"
	"FILE '-' is standard output.  Exit: 0 ok, 1 check failed, 2 bad input,\n"
	"3 solver or I/O failure.\n";

int cli_fail(fs_status s, const char *msg)
{
	fprintf(stderr, "flightstand: %s\n", msg);
	if (s == FS_ERR_INPUT || s == FS_ERR_RANGE)
		return CLI_BAD_INPUT;
	return CLI_FAILURE;
}

FILE *cli_open_out(const char *path)
{
	if (strcmp(path, "-") == 0)
		return stdout;
	FILE *fp = fopen(path, "w");
	if (!fp)
		fprintf(stderr, "flightstand: %s: cannot write: %s\n", path,
			strerror(errno));
	return fp;
}

void cli_close_out(FILE *fp)
{
	if (fp && fp != stdout)
		fclose(fp);
	else if (fp)
		fflush(fp);
}

fs_status cli_load_preset(const char *path, const char *const *sets, int n_sets,
			  const char *mode, fs_config *cfg, fs_error *err)
{
	fs_status s = fs_preset_parse(path, cfg, err);
	for (int i = 0; !s && i < n_sets; i++)
		s = fs_preset_set(cfg, sets[i], err);
	if (!s && mode && !fs_mode_parse(mode, &cfg->run.mode))
		s = fs_error_set(err, FS_ERR_INPUT, "--mode %s: expected stand, "
				 "flight or analog", mode);
	return s ? s : fs_preset_finish(cfg, err);
}

int cli_parse_pairs(int argc, char **argv, const char **preset, cli_opt_fn opt,
		    void *ud, int (*usage)(const char *msg))
{
	for (int i = 1; i < argc; i++) {
		if (argv[i][0] != '-') {
			if (*preset)
				return usage("more than one PRESET");
			*preset = argv[i];
			continue;
		}
		if (i + 1 >= argc)
			return usage("an option needs a value");
		int rc = opt(ud, argv[i], argv[i + 1]);
		if (rc)
			return rc;
		i++;
	}
	return CLI_OK;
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

int main(int argc, char **argv)
{
	static const char default_preset[] = "presets/kroeger-ch7.yaml";
	if (argc < 2 && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO) &&
	    access(default_preset, R_OK) == 0) {
		char *targv[] = {"tui", (char *)default_preset, NULL};
		return fs_tui_main(2, targv);
	}
	if (argc < 2) {
		fputs(usage, isatty(STDOUT_FILENO) ? stdout : stderr);
		return argc < 2 ? CLI_BAD_INPUT : CLI_OK;
	}
	const char *cmd = argv[1];
	if (!strcmp(cmd, "-h") || !strcmp(cmd, "--help") || !strcmp(cmd, "help")) {
		fputs(usage, stdout);
		return CLI_OK;
	}
	if (!strcmp(cmd, "tui"))
		return fs_tui_main(argc - 1, argv + 1);
	if (!strcmp(cmd, "run") || !strcmp(cmd, "check"))
		return cmd_run(argc - 1, argv + 1);
	if (!strcmp(cmd, "margins"))
		return cmd_margins(argc - 1, argv + 1);
	if (!strcmp(cmd, "rlocus"))
		return cmd_rlocus(argc - 1, argv + 1);
	if (!strcmp(cmd, "nichols"))
		return cmd_nichols(argc - 1, argv + 1);
	if (!strcmp(cmd, "tsti"))
		return cmd_tsti(argc - 1, argv + 1);
	if (!strcmp(cmd, "fit"))
		return cmd_fit(argc - 1, argv + 1);
	if (!strcmp(cmd, "thrust"))
		return cmd_thrust(argc - 1, argv + 1);
	if (!strcmp(cmd, "psd"))
		return cmd_psd(argc - 1, argv + 1);
	if (!strcmp(cmd, "tune"))
		return cmd_tune(argc - 1, argv + 1);
	if (!strcmp(cmd, "sweep"))
		return cmd_sweep(argc - 1, argv + 1);
	if (!strcmp(cmd, "routh"))
		return cmd_routh(argc - 1, argv + 1);
	if (!strcmp(cmd, "modes"))
		return cmd_modes(argc - 1, argv + 1);
	if (!strcmp(cmd, "stabilizer"))
		return cmd_stabilizer(argc - 1, argv + 1);
	fprintf(stderr, "flightstand: unknown command '%s' (tui, run, check, "
		"modes, routh, margins, nichols, rlocus, sweep, tune, psd, thrust, tsti, fit, stabilizer; see "
		"flightstand --help)\n", cmd);
	return CLI_BAD_INPUT;
}
