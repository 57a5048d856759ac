/*
 * nloptdl.c - the NLopt functions the core calls, each forwarding to
 * libnlopt.so.0 opened on the first call (nloptdl.h).  One table of the
 * functions: adding a call to another NLopt function means adding its row.
 * Thread-safe: the library is opened once (pthread_once).
 */
#define _GNU_SOURCE /* RTLD_* on every libc */
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include <nlopt.h>

#include "base/nloptdl.h"

#define FS_NLOPT_LIB "libnlopt.so.0"

/* X(return type, name, (parameters), (arguments), value when unavailable) */
#define FS_NLOPT_FUNCS(X)                                                      \
	X(nlopt_opt, nlopt_create, (nlopt_algorithm a, unsigned n), (a, n), NULL) \
	X(nlopt_result, nlopt_optimize, (nlopt_opt o, double *x, double *f),      \
	  (o, x, f), NLOPT_FAILURE)                                               \
	X(nlopt_result, nlopt_set_min_objective,                                  \
	  (nlopt_opt o, nlopt_func f, void *d), (o, f, d), NLOPT_FAILURE)         \
	X(nlopt_result, nlopt_set_lower_bounds, (nlopt_opt o, const double *b),   \
	  (o, b), NLOPT_FAILURE)                                                  \
	X(nlopt_result, nlopt_set_upper_bounds, (nlopt_opt o, const double *b),   \
	  (o, b), NLOPT_FAILURE)                                                  \
	X(nlopt_result, nlopt_set_xtol_rel, (nlopt_opt o, double t), (o, t),      \
	  NLOPT_FAILURE)                                                          \
	X(nlopt_result, nlopt_set_ftol_abs, (nlopt_opt o, double t), (o, t),      \
	  NLOPT_FAILURE)                                                          \
	X(nlopt_result, nlopt_set_maxeval, (nlopt_opt o, int n), (o, n),          \
	  NLOPT_FAILURE)                                                          \
	X(nlopt_result, nlopt_set_initial_step, (nlopt_opt o, const double *d),   \
	  (o, d), NLOPT_FAILURE)                                                  \
	X(nlopt_result, nlopt_force_stop, (nlopt_opt o), (o), NLOPT_FAILURE)

static struct {
#define FIELD(T, name, params, args, none) T (*name) params;
	FS_NLOPT_FUNCS(FIELD)
#undef FIELD
	void (*nlopt_destroy)(nlopt_opt); /* the one that returns nothing */
} api;
static char why[256];
static pthread_once_t once = PTHREAD_ONCE_INIT;

static void load(void)
{
	void *h = dlopen(FS_NLOPT_LIB, RTLD_NOW | RTLD_LOCAL);
	if (!h) {
		const char *e = dlerror();
		snprintf(why, sizeof why, "NLopt (%s) could not be loaded: %s; "
			 "install Debian's libnlopt0", FS_NLOPT_LIB, e ? e : "not found");
		return;
	}
	/* POSIX: a data pointer from dlsym converts to a function's */
#define RESOLVE(T, name, params, args, none)                                    \
	if (!why[0] && !(*(void **)&api.name = dlsym(h, #name)))                \
		snprintf(why, sizeof why, "NLopt (%s) has no %s", FS_NLOPT_LIB, #name);
	FS_NLOPT_FUNCS(RESOLVE)
	RESOLVE(void, nlopt_destroy, (nlopt_opt o), (o), )
#undef RESOLVE
	if (why[0])
		memset(&api, 0, sizeof api);
}

const char *fs_nlopt_unavailable(void)
{
	pthread_once(&once, load);
	return why[0] ? why : NULL;
}

#define DEFINE(T, name, params, args, none)                                     \
	T name params                                                           \
	{                                                                       \
		if (fs_nlopt_unavailable())                                     \
			return none;                                            \
		return api.name args;                                           \
	}
FS_NLOPT_FUNCS(DEFINE)
#undef DEFINE

void nlopt_destroy(nlopt_opt o)
{
	if (o && !fs_nlopt_unavailable())
		api.nlopt_destroy(o);
}
