/*
 * main.c - the flightstand binary: with no arguments on a terminal the TUI
 * on the default preset (cli_default_preset: the working directory's
 * presets/, then the installed ones), else the command table's dispatch
 * (commands.c).  Everything else is in
 * the fs_cli library, which the fuzz harnesses link too.
 */
#include <unistd.h>

#include "cli.h"
#include "tui.h"

int main(int argc, char **argv)
{
	char preset[FS_PATH_MAX + 32], looked[4 * FS_PATH_MAX];
	/* no preset found: the usage says where it looked */
	if (argc < 2 && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO) &&
	    cli_default_preset(preset, sizeof preset, looked, sizeof looked)) {
		fs_tui_opts o;
		fs_tui_opts_default(&o);
		o.preset = preset;
		return fs_tui_run(&o);
	}
	return cli_dispatch(argc, argv);
}
