/* lines.c - the core's one line reader (lines.h), bounded: a line longer
 * than FS_TEXT_LINE_MAX, a file past FS_TEXT_FILE_MAX and a NUL or control
 * byte stop it with path:line:col (docs/robustness.md: /dev/zero grew memory
 * without limit). */
#define _POSIX_C_SOURCE 200809L
#include "base/lines.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "base/textfile.h"

fs_status fs_lines_open(fs_lines *r, const char *path, fs_error *err)
{
	*r = (fs_lines){0};
	r->path = path ? path : "";
	r->fp = path ? fopen(path, "r") : NULL;
	/* a file that cannot be opened is bad input (exit 2), as a missing
	   preset is: one exit code per fault class */
	if (!r->fp)
		return fs_error_set(err, FS_ERR_INPUT, "%s: cannot open (%s)", r->path,
				    path ? strerror(errno) : "no path given");
	struct stat st;
	if (fstat(fileno(r->fp), &st) == 0 && S_ISDIR(st.st_mode)) {
		fclose(r->fp);
		r->fp = NULL;
		return fs_error_set(err, FS_ERR_INPUT, "%s:1:1: is a directory; "
				    "expected a text file", r->path);
	}
	r->buf = malloc(FS_TEXT_LINE_MAX + 2);
	r->cap = r->buf ? FS_TEXT_LINE_MAX + 2 : 0;
	if (!r->buf) {
		fclose(r->fp);
		r->fp = NULL;
		return fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", r->path);
	}
	return FS_OK;
}

static char *stop(fs_lines *r, fs_status *st, fs_error *err, size_t col,
		  const char *why)
{
	*st = fs_error_set(&r->last, FS_ERR_INPUT, "%s:%ld:%zu: %s", r->path,
			   r->line + 1, col, why);
	fs_error_set(err, FS_ERR_INPUT, "%s", r->last.msg);
	return NULL;
}

char *fs_lines_next(fs_lines *r, char comment, fs_status *st, fs_error *err)
{
	size_t n = 0;
	int c;
	bool any = false;
	errno = 0;
	while ((c = getc(r->fp)) != EOF) {
		any = true;
		if (++r->total > FS_TEXT_FILE_MAX)
			return stop(r, st, err, n + 1, "file larger than 64 MiB; "
				    "expected a text table within that");
		if (c == '\n')
			break;
		if (c == 0)
			return stop(r, st, err, n + 1, "NUL byte; expected text");
		if ((c < 0x20 && !strchr("\t\r\v\f", c)) || c == 0x7f)
			return stop(r, st, err, n + 1, "control byte; expected "
				    "printable text");
		if (n == FS_TEXT_LINE_MAX)
			return stop(r, st, err, n + 1, "line longer than 65536 bytes");
		r->buf[n++] = (char)c;
	}
	if (ferror(r->fp)) {
		*st = fs_error_set(&r->last, FS_ERR_IO, "%s:%ld: read error (%s)",
				   r->path, r->line + 1, strerror(errno ? errno : EIO));
		fs_error_set(err, FS_ERR_IO, "%s", r->last.msg);
		return NULL;
	}
	if (!any)
		return NULL;
	r->buf[n] = '\0';
	r->line++;
	char *cm = comment ? strchr(r->buf, comment) : NULL;
	if (cm)
		*cm = '\0';
	r->buf[strcspn(r->buf, "\r")] = '\0';
	return r->buf;
}

void fs_lines_close(fs_lines *r)
{
	if (r->fp)
		fclose(r->fp);
	free(r->buf);
	*r = (fs_lines){0};
}
