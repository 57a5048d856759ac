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

/* dlopen of NAME (e.g. "fs-plot.so") with flags (RTLD_NOW, RTLD_GLOBAL
 * ...), the symbol sym resolved from it; NULL with a one-line reason in
 * msg (the places looked in and dlerror's words) when it cannot be found
 * or loaded.  The module stays loaded. */
void *fs_module_symbol(const char *name, int flags, const char *sym,
		       char *msg, size_t n);

#endif
