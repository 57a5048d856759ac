/*
 * lines.h - the one line reader of the core's text files (thrust tables,
 * RASP motors): opens a path, hands out each line without its end of line
 * and with its comment removed, and counts lines for messages.  Any limit
 * on line length or file size belongs here, in fs_lines_next, once.
 */
#ifndef FS_LINES_H
#define FS_LINES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "base/status.h"

typedef struct {
	FILE *fp;
	const char *path;
	char *buf;
	size_t cap;
	long line;      /* number of the line last returned (1-based)     */
	size_t total;   /* bytes read so far                              */
	fs_error last;  /* why fs_lines_next stopped early                */
} fs_lines;

/* Opens path for reading; FS_ERR_INPUT naming it when it cannot (a file
 * that cannot be opened is bad input) or when it is a directory. */
fs_status fs_lines_open(fs_lines *r /* OUT */, const char *path, fs_error *err);

/* The next line, its end of line and everything from the first `comment`
 * character on removed (comment 0: none), in a buffer owned by r valid
 * until the next call.  NULL at the end of the file; *st is then FS_OK, or
 * FS_ERR_IO with err naming path:line on a read error, or FS_ERR_INPUT
 * naming path:line:col for a line over FS_TEXT_LINE_MAX, a file over
 * FS_TEXT_FILE_MAX or a NUL or control byte (textfile.h); the message is
 * also kept in r->last (err may be NULL). */
char *fs_lines_next(fs_lines *r, char comment, fs_status *st, fs_error *err);

void fs_lines_close(fs_lines *r);

#endif
