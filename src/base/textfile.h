/*
 * textfile.h - bounded reading of the text files the program is given
 * (presets, models, thrust tables, RASP .eng, x,y points): every file has a
 * size cap and every line a length cap, so that /dev/zero or a runaway file
 * is refused with file:line:col instead of growing memory without limit,
 * and every byte is checked before a parser sees it.
 *
 * Two ways in:
 *   - fs_text_load reads a whole (YAML) document into memory and checks that
 *     it is UTF-8 without NUL or other control bytes (tab, CR, LF allowed),
 *     so that no malformed byte reaches libfyaml (whose 0.7.12 directive
 *     scanner spins forever on "%\xff").
 *   - the line reader of the table formats (lines.h) keeps the same caps
 *     and refuses NUL and control bytes other than tab, CR, VT, FF; other
 *     bytes (Latin-1 comments in old .eng files) pass.
 * Errors are FS_ERR_INPUT "PATH:LINE:COL: what; what would be right" for
 * content, FS_ERR_IO "PATH: cannot read: REASON" for the system.  Messages
 * never quote the file's bytes.
 */
#ifndef FS_TEXTFILE_H
#define FS_TEXTFILE_H

#include <stdbool.h>
#include <stddef.h>

#include "base/status.h"

#define FS_TEXT_FILE_MAX (64u << 20) /* bytes: a file larger is refused  */
#define FS_TEXT_LINE_MAX (64u << 10) /* bytes: a longer line is refused  */

/* Reads path (at most max_bytes; 0 = FS_TEXT_FILE_MAX) into a malloc'd,
 * NUL-terminated *buf of *len bytes, checked as UTF-8 text (fs_text_check).
 * An empty or blank file is refused ("PATH:1:1: empty file"), and so is a
 * directory.  The caller frees *buf. */
fs_status fs_text_load(const char *path, size_t max_bytes, char **buf,
		       size_t *len, fs_error *err);

/* Checks len bytes of text: valid UTF-8 (no overlongs, surrogates or code
 * points past U+10FFFF), no NUL, no C0 control other than tab, LF, CR, no
 * DEL, no line over FS_TEXT_LINE_MAX.  FS_ERR_INPUT naming path:line:col
 * (col counted in bytes from 1) of the first bad byte. */
fs_status fs_text_check(const char *text, size_t len, const char *path,
			fs_error *err);

#endif
