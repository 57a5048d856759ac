/*
 * fuzz-util.h - shared by the libFuzzer harnesses of tests/fuzz: the
 * loaders under test take paths, so each input is written to a file (with
 * the extension the loader dispatches on) in a private directory made once
 * per process.  Not part of the library; no output but a failed assert.
 */
#ifndef FS_FUZZ_UTIL_H
#define FS_FUZZ_UTIL_H


#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/types.h>
#include <unistd.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* glibc's, declared in <sys/mman.h> only under _GNU_SOURCE */
int memfd_create(const char *name, unsigned int flags);

/* Puts data in a memory file reached as DIR/name (a symlink to
 * /proc/self/fd/N of a memfd, made once per name) and returns that path:
 * no disk write per input, and the name keeps the extension the loader
 * dispatches on. */
static inline const char *fuzz_file(const char *name, const uint8_t *data,
				    size_t size)
{
	static char dir[256];
	static struct { char name[32]; int fd; char path[512]; } f[8];
	static int nf;
	if (!dir[0]) {
		snprintf(dir, sizeof dir, "%s/fs-fuzz.XXXXXX",
			 getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
		if (!mkdtemp(dir))
			abort();
	}
	int i = 0;
	while (i < nf && strcmp(f[i].name, name))
		i++;
	if (i == nf) {
		if (nf == 8 || strlen(name) >= sizeof f[i].name)
			abort();
		snprintf(f[i].name, sizeof f[i].name, "%s", name);
		f[i].fd = memfd_create(name, 0);
		char target[64];
		snprintf(target, sizeof target, "/proc/self/fd/%d", f[i].fd);
		snprintf(f[i].path, sizeof f[i].path, "%s/%s", dir, name);
		if (f[i].fd < 0 || symlink(target, f[i].path))
			abort();
		nf++;
	}
	if (ftruncate(f[i].fd, 0) ||
	    (size && pwrite(f[i].fd, data, size, 0) != (ssize_t)size))
		abort();
	return f[i].path;
}

/* A NUL-terminated copy of data (caller frees). */
static inline char *fuzz_string(const uint8_t *data, size_t size)
{
	char *s = malloc(size + 1);
	if (!s)
		abort();
	memcpy(s, data, size);
	s[size] = '\0';
	return s;
}

#endif
