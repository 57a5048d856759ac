/*
 * apply.c - every change the TUI makes to the configuration goes through
 * here: "PATH=VALUE" with fs_preset_set on a copy, then fs_preset_finish,
 * and the copy replaces the configuration only when the core accepts it
 * (otherwise the core's message, the one `--set` would print, is shown and
 * the old value kept).  Also the text of a field for display and editing,
 * and the units of the model's unit system.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "preset.h"
#include "tui.h"

bool tui_apply_config(tui_app *app, fs_config *cand, const char *what)
{
	fs_error err;
	fs_error_clear(&err);
	if (fs_preset_finish(cand, &err)) {
		tui_msg(app, true, "%s", err.msg);
		return false;
	}
	if (!memcmp(cand, &app->cfg, sizeof *cand)) {
		tui_msg(app, false, "unchanged");
		return true;
	}
	app->cfg = *cand;
	app->modified = true;
	app->gen++;
	tui_msg(app, false, "%s", what);
	return true;
}

bool tui_apply_set(tui_app *app, const char *assignment)
{
	fs_config *cand = malloc(sizeof *cand);
	if (!cand) {
		tui_msg(app, true, "out of memory");
		return false;
	}
	*cand = app->cfg;
	fs_error err;
	fs_error_clear(&err);
	bool ok = false;
	if (fs_preset_set(cand, assignment, &err))
		tui_msg(app, true, "%s", err.msg);
	else {
		char what[320];
		snprintf(what, sizeof what, "set %s", assignment);
		ok = tui_apply_config(app, cand, what);
	}
	free(cand);
	return ok;
}

bool tui_apply_setf(tui_app *app, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	return tui_apply_set(app, buf);
}

/* ------------------------------------------------------------- text */

static const char *const shape_names[] = {"step", "pulse", "trapezoid", "table", NULL};
static const char *const interp_names[] = {"linear", "steffen", NULL};
static const char *const kind_names[] = {"damper", "simple", NULL};
static const char *const mode_names[] = {"stand", "flight", "analog", NULL};
static const char *const bool_names[] = {"true", "false", NULL};
static const char *const units_names[] = {"lbf-in-s", "N-m-s", NULL};
static const char *const act_names[] = {"ideal", "second_order", NULL};

const char *const *tui_field_choices(const char *path)
{
	if (!strcmp(path, "thrust.shape")) return shape_names;
	if (!strcmp(path, "thrust.interp")) return interp_names;
	if (!strcmp(path, "stabilizer.kind")) return kind_names;
	if (!strcmp(path, "stabilizer.enabled")) return bool_names;
	if (!strcmp(path, "run.mode")) return mode_names;
	if (!strcmp(path, "units.system")) return units_names;
	if (!strcmp(path, "actuator.kind")) return act_names;
	return NULL;
}

static const char *mass_name(const fs_config *c, int i)
{
	return i >= 0 && i < c->model.n_masses ? c->model.masses[i].name : "(none)";
}

/* The non-numeric fields; false when path is not one of them. */
static bool special_text(const fs_config *c, const char *path, char *buf, size_t n)
{
	const char *s = NULL;
	if (!strcmp(path, "thrust.shape")) s = shape_names[c->thrust.shape];
	else if (!strcmp(path, "thrust.interp")) s = interp_names[c->thrust.interp];
	else if (!strcmp(path, "thrust.file")) s = c->thrust.file;
	else if (!strcmp(path, "thrust.motor")) s = c->thrust.motor;
	else if (!strcmp(path, "stabilizer.kind")) s = kind_names[c->stabilizer.kind];
	else if (!strcmp(path, "stabilizer.enabled"))
		s = c->stabilizer.enabled ? "true" : "false";
	else if (!strcmp(path, "stabilizer.attach")) s = mass_name(c, c->stabilizer.attach);
	else if (!strcmp(path, "vehicle.attach")) s = mass_name(c, c->model.attach);
	else if (!strcmp(path, "run.mode")) s = fs_mode_name(c->run.mode);
	else if (!strcmp(path, "units.system")) s = units_names[c->model.units];
	else if (!strcmp(path, "actuator.kind")) s = act_names[c->actuator.kind];
	else if (!strcmp(path, "run.max_steps")) {
		snprintf(buf, n, "%ld", c->run.max_steps);
		return true;
	}
	if (!s)
		return false;
	snprintf(buf, n, "%s", s);
	return true;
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

typedef struct {
	const char *cls, *lbf, *si;
} unit_row;

static const unit_row units[] = {
	{"mass", "lbf*s^2/in", "kg"},
	{"force", "lbf", "N"},
	{"force*s", "lbf*s", "N*s"},
	{"force/length", "lbf/in", "N/m"},
	{"force*s/length", "lbf*s/in", "N*s/m"},
	{"length", "in", "m"},
	{"length/s^2", "in/s^2", "m/s^2"},
	{"mass/s", "lbf*s/in", "kg/s"},
};

const char *tui_unit(const fs_config *cfg, const char *cls)
{
	if (!cls)
		return "";
	for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
		if (!strcmp(cls, units[i].cls))
			return cfg->model.units == FS_UNITS_N_M_S ? units[i].si
								  : units[i].lbf;
	return cls;
}
