/*
 * fieldtext.c - the text of a configuration field for display and for the
 * editor, the units of the model's unit system and the choices of a field,
 * all read from the core's field table (preset.h).  Read-only: changes go
 * through apply.c.
 */
#include <stdio.h>
#include <string.h>

#include "model/preset.h"
#include "tui/tui.h"

/* Enum and boolean names come from the core's field table. */
const char *const *tui_field_choices(const char *path)
{
	return fs_preset_choices(path);
}

/* The non-numeric fields; false when path is not one of them. */
static bool special_text(const fs_config *c, const char *path, char *buf, size_t n)
{
	return fs_preset_text(c, path, buf, n);
}

/* Field text with sig significant digits for numbers. */
static void field_text(const fs_config *cfg, const char *path, char *buf,
		       size_t n, int sig)
{
	if (special_text(cfg, path, buf, n))
		return;
	double v;
	if (fs_preset_get(cfg, path, &v, NULL) == FS_OK)
		tui_num(buf, n, v, sig);
	else
		snprintf(buf, n, "?");
}

void tui_field_text(const fs_config *cfg, const char *path, char *buf, size_t n)
{
	field_text(cfg, path, buf, n, 6);
}

/* The full-precision text the editor starts from (a round trip keeps
 * the value). */
void tui_field_edit_text(const fs_config *cfg, const char *path, char *buf,
			 size_t n)
{
	field_text(cfg, path, buf, n, 15);
}

const char *tui_unit(const fs_config *cfg, const char *cls)
{
	return fs_units_name(cfg->model.units, cls);
}

void tui_choices_hint(const fs_config *cfg, const char *path, bool ground,
		      char *buf, size_t n)
{
	buf[0] = '\0';
	const char *const *w = path ? tui_field_choices(path) : NULL;
	bool mass = !w && (!path || strstr(path, "attach"));
	if (!w && !mass)
		return;
	size_t len = (size_t)snprintf(buf, n, " (");
	int k = 0;
	for (; w && w[k] && len < n; k++)
		len += (size_t)snprintf(buf + len, n - len, "%s%s", k ? "|" : "", w[k]);
	for (int i = 0; mass && i < cfg->model.n_masses && len < n; i++, k++)
		len += (size_t)snprintf(buf + len, n - len, "%s%s", k ? "|" : "",
					cfg->model.masses[i].name);
	if (mass && ground && len < n)
		len += (size_t)snprintf(buf + len, n - len, "|ground");
	if (len < n)
		snprintf(buf + len, n - len, ")");
}
