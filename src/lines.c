/* lines.c - the core's one line reader (lines.h). */
#define _POSIX_C_SOURCE 200809L /* getline */
#include "lines.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>

fs_status fs_lines_open(fs_lines *r, const char *path, fs_error *err)
{
	*r = (fs_lines){0};
	r->path = path ? path : "";
	r->fp = path ? fopen(path, "r") : NULL;
	if (!r->fp)
		return fs_error_set(err, FS_ERR_IO, "%s: cannot open (%s)", r->path,
				    path ? strerror(errno) : "no path given");
	return FS_OK;
}

char *fs_lines_next(fs_lines *r, char comment, fs_status *st, fs_error *err)
{
	errno = 0;
	ssize_t len = getline(&r->buf, &r->cap, r->fp);
	if (len < 0) {
		if (ferror(r->fp))
			*st = fs_error_set(err, FS_ERR_IO, "%s:%ld: read error (%s)",
					   r->path, r->line + 1, strerror(errno));
		return NULL;
	}
	r->line++;
	char *c = comment ? strchr(r->buf, comment) : NULL;
	if (c)
		*c = '\0';
	r->buf[strcspn(r->buf, "\r\n")] = '\0';
	return r->buf;
}

void fs_lines_close(fs_lines *r)
{
	if (r->fp)
		fclose(r->fp);
	free(r->buf);
	*r = (fs_lines){0};
}
