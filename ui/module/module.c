/*
 * module.c - find, load and resolve a flightstand module (module.h).
 */
#define _GNU_SOURCE /* RTLD_* on every libc */
#include "module/module.h"

#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef FS_MODULE_DIR
#define FS_MODULE_DIR "/usr/local/lib/flightstand"
#endif

/* The directory of the running executable into dir ("" when unknown). */
static void exe_dir(char *dir, size_t n)
{
	dir[0] = '\0';
	ssize_t len = readlink("/proc/self/exe", dir, n - 1);
	if (len <= 0)
		return;
	dir[len] = '\0';
	char *slash = strrchr(dir, '/');
	if (slash)
		*slash = '\0';
	else
		dir[0] = '\0';
}

void *fs_module_symbol(const char *name, int flags, const fs_module_tag *want,
		       const char *sym, char *msg, size_t n)
{
	char here[PATH_MAX];
	exe_dir(here, sizeof here);
	const char *env = getenv("FLIGHTSTAND_MODULE_DIR");
	const char *dirs[3] = {env && *env ? env : NULL, here[0] ? here : NULL,
			       FS_MODULE_DIR};
	char why[PATH_MAX + 160] = "";
	for (int i = 0; i < 3; i++) {
		if (!dirs[i])
			continue;
		char path[PATH_MAX + 64];
		if ((size_t)snprintf(path, sizeof path, "%s/%s", dirs[i], name) >= sizeof path)
			continue;
		if (access(path, F_OK))
			continue;
		void *h = dlopen(path, flags);
		if (!h) {
			snprintf(why, sizeof why, ": %s", dlerror());
			continue;
		}
		const fs_module_tag *tag = dlsym(h, "fs_module_interface");
		void *p = dlsym(h, sym);
		if (tag && tag->abi == want->abi && tag->size_a == want->size_a &&
		    tag->size_b == want->size_b && p)
			return p;
		if (!tag || !p)
			snprintf(why, sizeof why, ": %s has no %s", path,
				 tag ? sym : "fs_module_interface");
		else
			snprintf(why, sizeof why, ": %s is from another build "
				 "(interface %u, sizes %u/%u; this binary's %u, %u/%u)",
				 path, tag->abi, tag->size_a, tag->size_b, want->abi,
				 want->size_a, want->size_b);
		dlclose(h);
	}
	snprintf(msg, n, "cannot load the module %s (looked in %s%s%s%s%s)%s", name,
		 dirs[0] ? dirs[0] : "", dirs[0] ? ", " : "", dirs[1] ? dirs[1] : "",
		 dirs[1] ? ", " : "", FS_MODULE_DIR, why);
	return NULL;
}
