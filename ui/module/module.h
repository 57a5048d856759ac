/*
 * module.h - the parts of flightstand that pull in heavy libraries are
 * shared modules, loaded the first time they are used: fs-plot.so (the
 * PLplot figures of --plot and the TUI's plot key) and fs-mpi.so (Open
 * MPI, for `mpirun flightstand mc|sweep`).  Every other command then
 * starts without mapping and relocating PLplot, cairo, freetype, Open MPI
 * and hwloc (about 5 ms of each process start on the 2-core VM,
 * bench/bench-discrete), which is most of a short `flightstand run`.
 *
 * A module NAME is looked for in, in order: $FLIGHTSTAND_MODULE_DIR, the
 * directory of the running executable (the build tree), and the install
 * directory (libdir/flightstand, FS_MODULE_DIR at build time).
 */
#ifndef FS_MODULE_H
#define FS_MODULE_H

#include <stddef.h>

/* What a module and the binary loading it must agree on: the interface's
 * version and the sizes of the structs that cross it.  Each module
 * exports one, named fs_module_interface; a module from another build (an old
 * install, a copied binary) is refused rather than called with another
 * layout. */
typedef struct {
	unsigned abi;        /* the interface's version                  */
	unsigned size_a, size_b; /* sizeof the structs passed across it  */
} fs_module_tag;

/* dlopen of NAME (e.g. "fs-plot.so") with flags (RTLD_NOW, RTLD_GLOBAL
 * ...) whose fs_module_interface equals *want, the symbol sym resolved from it;
 * NULL with a one-line reason in msg (the places looked in, dlerror's
 * words, or the tags that differ) when none can be found or loaded.  The
 * module stays loaded. */
void *fs_module_symbol(const char *name, int flags, const fs_module_tag *want,
		       const char *sym, char *msg, size_t n);

#endif
