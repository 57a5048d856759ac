/*
 * main.c - the flightstand binary: with no arguments on a terminal the TUI
 * on the default preset (cli_default_preset: the working directory's
 * presets/, then the installed ones), else the command table's dispatch
 * (commands.c).  Everything else is in
 * the fs_cli library, which the fuzz harnesses link too.
 */
#include <malloc.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <unistd.h>

#include "cli/cli.h"
#include "tui/tui.h"

/* The heap in transparent huge pages where the kernel offers them (THP
 * "madvise" mode, Debian's default): a `run` touches about 1 MB of fresh
 * heap, and on a virtual machine each 4 KiB page's first touch is a page
 * fault of about 10 us; one 2 MiB page is one fault (docs/cli.md, "The
 * process floor").  Allocations up to 8 MB come from the heap rather than
 * from mmap, so they share it.  Nothing changes where THP is off or where
 * malloc is not glibc's brk heap (under AddressSanitizer the range found is
 * not the heap's, and is left alone).  The heap below the first huge page
 * is skipped, never touched: it costs address space, not memory; the
 * pointer is kept, as an unused malloc may be elided. */
static void *volatile heap_skipped;

static void heap_in_huge_pages(void)
{
	enum { HUGE = 2 << 20 };
	mallopt(M_MMAP_THRESHOLD, 8 << 20);
	mallopt(M_TOP_PAD, 2 * HUGE);
	char *p = malloc(1);
	if (!p)
		return;
	uintptr_t at = (uintptr_t)p;
	free(p);
	uintptr_t lo = (at + HUGE - 1) & ~(uintptr_t)(HUGE - 1);
	uintptr_t hi = (uintptr_t)sbrk(0) & ~(uintptr_t)(HUGE - 1);
	if (hi <= lo || lo - at > HUGE || hi - lo > 2 * HUGE ||
	    madvise((void *)lo, hi - lo, MADV_HUGEPAGE))
		return;
	if (lo - at > 64)
		heap_skipped = malloc(lo - at - 64);
}

int main(int argc, char **argv)
{
	heap_in_huge_pages();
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
