/* format.c - the table of file formats and the one sniff (format.h). */
#include "files/format.h"

#include <stdio.h>
#include <string.h>
#include <strings.h>

/* Indexed by fs_format (designated, so a row cannot sit at another's
 * index); a new format is its enum value in format.h and its row here. */
static const fs_format_info formats[FS_FORMAT_COUNT] = {
	[FS_FORMAT_CSV] = {FS_FORMAT_CSV, "csv", {".csv", NULL}, "thrust table", 1, 0, NULL},
	/* RASP's specification: thrust in newtons, masses in kilograms */
	[FS_FORMAT_ENG] = {FS_FORMAT_ENG, "eng", {".eng", NULL}, "RASP motor, N and kg", 1, 1, "N"},
	[FS_FORMAT_YAML] = {FS_FORMAT_YAML, "yaml", {".yaml", ".yml", NULL}, "preset", 0, 0, NULL},
};

static int ends_with(const char *s, const char *ext)
{
	size_t n = strlen(s), e = strlen(ext);
	return n > e && strcasecmp(s + n - e, ext) == 0;
}

fs_format fs_format_sniff(const char *path)
{
	for (int i = 0; path && i < FS_FORMAT_COUNT; i++)
		for (int j = 0; formats[i].exts[j]; j++)
			if (ends_with(path, formats[i].exts[j]))
				return formats[i].id;
	return FS_FORMAT_UNKNOWN;
}

const fs_format_info *fs_format_get(fs_format f)
{
	return f >= 0 && f < FS_FORMAT_COUNT ? &formats[f] : NULL;
}

/* ".csv (thrust table ...), .eng (...)" of the accepted formats. */
static void list(int allow_preset, char *buf, size_t n)
{
	size_t len = 0;
	buf[0] = '\0';
	for (int i = 0; i < FS_FORMAT_COUNT && len < n; i++) {
		if (!formats[i].is_curve && !allow_preset)
			continue;
		len += (size_t)snprintf(buf + len, n - len, "%s%s %s",
					len ? ", " : "", formats[i].exts[0],
					formats[i].what);
	}
}

fs_status fs_format_require(const char *path, int allow_preset,
			    const char *field, fs_format *out, fs_error *err)
{
	fs_format f = fs_format_sniff(path);
	const fs_format_info *fi = fs_format_get(f);
	*out = f;
	if (fi && (fi->is_curve || allow_preset))
		return FS_OK;
	char ok[256];
	list(allow_preset, ok, sizeof ok);
	return fs_error_set(err, FS_ERR_INPUT, "%s: %s: unknown file type "
			    "(expected %s)", path ? path : "", field, ok);
}
