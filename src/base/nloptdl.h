/*
 * nloptdl.h - NLopt loaded on first use.  The core calls NLopt's own API
 * (nlopt.h); nloptdl.c defines those functions and forwards each to
 * libnlopt.so.0, which it opens with dlopen at the first call.  A process
 * that never optimises (run, check, routh, --version: what a pipeline
 * starts most) then maps one shared object fewer (docs/cli.md, "The
 * process floor").  Debian ships NLopt as a shared library only.
 */
#ifndef FS_NLOPTDL_H
#define FS_NLOPTDL_H

/* NULL once NLopt is loaded (or loads now); else why it could not be, with
 * the library's name, for an error message. */
const char *fs_nlopt_unavailable(void);

#endif
