/*
 * textfile.c - bounded, checked reading of text input (see textfile.h).
 * UTF-8 validity after RFC 3629 §4 (the well-formed byte sequences table).
 */
#include "base/textfile.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Length of the well-formed UTF-8 sequence at s (RFC 3629 §4), 0 if none. */
static size_t utf8_len(const unsigned char *s, size_t n)
{
	unsigned c = s[0];
	if (c < 0x80)
		return 1;
	size_t len;
	unsigned lo = 0x80, hi = 0xBF;
	if (c >= 0xC2 && c <= 0xDF)
		len = 2;
	else if (c >= 0xE0 && c <= 0xEF) {
		len = 3;
		if (c == 0xE0) lo = 0xA0;   /* no overlongs   */
		if (c == 0xED) hi = 0x9F;   /* no surrogates  */
	} else if (c >= 0xF0 && c <= 0xF4) {
		len = 4;
		if (c == 0xF0) lo = 0x90;   /* no overlongs   */
		if (c == 0xF4) hi = 0x8F;   /* <= U+10FFFF    */
	} else
		return 0;
	if (n < len || s[1] < lo || s[1] > hi)
		return 0;
	for (size_t i = 2; i < len; i++)
		if (s[i] < 0x80 || s[i] > 0xBF)
			return 0;
	return len;
}

static fs_status at(fs_error *err, const char *path, long line, size_t col,
		    const char *what)
{
	return fs_error_set(err, FS_ERR_INPUT, "%s:%ld:%zu: %s", path, line, col,
			    what);
}

/* Why byte c cannot be in text, or NULL when it can (tab, CR allowed; LF
 * is handled by the callers; extra names more allowed controls). */
static const char *bad_control(unsigned char c, const char *extra)
{
	if (c == 0)
		return "NUL byte; expected text";
	if ((c < 0x20 && c != '\t' && c != '\r' && !(extra && strchr(extra, c))) ||
	    c == 0x7f)
		return "control byte; expected printable text";
	return NULL;
}

fs_status fs_text_check(const char *text, size_t len, const char *path,
			fs_error *err)
{
	const unsigned char *s = (const unsigned char *)text;
	long line = 1;
	size_t bol = 0;
	for (size_t i = 0; i < len;) {
		if (s[i] == '\n') {
			line++;
			bol = ++i;
			continue;
		}
		if (i - bol >= FS_TEXT_LINE_MAX) {
			char what[96];
			snprintf(what, sizeof what, "line longer than %u bytes",
				 FS_TEXT_LINE_MAX);
			return at(err, path, line, i - bol + 1, what);
		}
		const char *why = bad_control(s[i], NULL);
		if (why)
			return at(err, path, line, i - bol + 1, why);
		size_t k = utf8_len(s + i, len - i);
		if (!k)
			return at(err, path, line, i - bol + 1,
				  "invalid UTF-8 byte; expected UTF-8 text");
		i += k;
	}
	return FS_OK;
}

fs_status fs_text_load(const char *path, size_t max_bytes, char **buf,
		       size_t *len, fs_error *err)
{
	*buf = NULL;
	*len = 0;
	if (!max_bytes)
		max_bytes = FS_TEXT_FILE_MAX;
	FILE *fp = fopen(path, "rb");
	if (!fp)
		return fs_error_set(err, FS_ERR_INPUT, "%s: cannot open: %s", path,
				    strerror(errno));
	struct stat st;
	if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
		fclose(fp);
		return at(err, path, 1, 1, "is a directory; expected a YAML file");
	}
	size_t cap = 4096, n = 0;
	char *b = malloc(cap + 1);
	fs_status s = b ? FS_OK : fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
	while (!s) {
		if (n == cap) {
			if (cap > max_bytes) {
				s = fs_error_set(err, FS_ERR_INPUT, "%s: larger than %zu "
						 "bytes; expected a preset or model file",
						 path, max_bytes);
				break;
			}
			cap *= 2;
			char *nb = realloc(b, cap + 1);
			if (!nb) {
				s = fs_error_set(err, FS_ERR_NOMEM, "%s: out of memory", path);
				break;
			}
			b = nb;
		}
		size_t got = fread(b + n, 1, cap - n, fp);
		n += got;
		if (got == 0)
			break;
	}
	if (!s && ferror(fp))
		s = fs_error_set(err, FS_ERR_IO, "%s: cannot read: %s", path,
				 strerror(errno ? errno : EIO));
	if (!s && n > max_bytes)
		s = fs_error_set(err, FS_ERR_INPUT, "%s: larger than %zu bytes; "
				 "expected a preset or model file", path, max_bytes);
	fclose(fp);
	if (!s)
		b[n] = '\0'; /* strspn below reads up to it */
	if (!s)
		s = fs_text_check(b, n, path, err);
	if (!s && n == strspn(b, " \t\r\n"))
		s = at(err, path, 1, 1, "empty file; expected a YAML mapping");
	if (s) {
		free(b);
		return s;
	}
	b[n] = '\0';
	*buf = b;
	*len = n;
	return FS_OK;
}

