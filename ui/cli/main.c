/*
 * main.c - the flightstand binary: with no arguments on a terminal the TUI,
 * else the command table's dispatch (commands.c).  Everything else is in
 * the fs_cli library, which the fuzz harnesses link too.
 */
#include <unistd.h>

#include "cli.h"
#include "tui.h"

int main(int argc, char **argv)
{
	static const char default_preset[] = "presets/kroeger-ch7.yaml";
	if (argc < 2 && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO) &&
	    access(default_preset, R_OK) == 0) {
		fs_tui_opts o;
		fs_tui_opts_default(&o);
		o.preset = default_preset;
		return fs_tui_run(&o);
	}
	return cli_dispatch(argc, argv);
}
