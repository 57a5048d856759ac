/*
 * config.c - a scenario's defaults and checks (from the field table,
 * field.h, and the checks that span fields), its finishing after parsing
 * and overrides, and the marks that place a message where a field came
 * from.
 */
#include "model/config.h"

#include <unistd.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/field.h"

void fs_config_init(fs_config *c)
{
	memset(c, 0, sizeof *c);
	fs_field_defaults(c);
	/* outside the table: what a table thrust is converted to (finish
	   copies the model's), the depletion kind (finish derives it), and
	   the uncertainty section's settings */
	c->thrust.system = FS_UNITS_LBF_IN_S;
	c->thrust.g = FS_G_IN_PER_S2;
	c->model.motor.kind = FS_DEPLETE_NONE;
	c->uncertainty.samples = 1000;
	c->uncertainty.seed = 1;
	c->uncertainty.scheme = FS_SCHEME_RANDOM;
}

double fs_config_memory_limit(const fs_config *c)
{
	if (c->run.max_memory_mb > 0)
		return c->run.max_memory_mb * 1e6;
	long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
	return pages > 0 && size > 0 ? 0.5 * (double)pages * (double)size
				     : 1e9; /* unknown: 1 GB */
}

double fs_config_mvm(const fs_config *c)
{
	return c->stabilizer.mvm > 0 ? c->stabilizer.mvm
	       : fs_model_vehicle_mass(&c->model) + c->model.motor.m0;
}

const char *const fs_mode_names[] = {"stand", "flight", "analog", NULL};
#define mode_names fs_mode_names

const char *const fs_compensation_names[] = {"none", "dalembert", NULL};
const char *const fs_live_computer_names[] = {"held", "model", NULL};

const char *fs_mode_name(fs_mode m)
{
	return (unsigned)m < 3 ? mode_names[m] : "?";
}

bool fs_mode_parse(const char *s, fs_mode *out)
{
	for (int i = 0; i < 3; i++)
		if (strcmp(s, mode_names[i]) == 0) {
			*out = (fs_mode)i;
			return true;
		}
	return false;
}

const char *fs_integrator_name(fs_integrator i)
{
	return i == FS_INTEGRATOR_CVODE ? "cvode" : "discrete";
}

static bool pos(double x) { return isfinite(x) && x > 0; }

/* The checks that span fields; each field's own range is the table's. */
static fs_status check_run(const fs_run_spec *r, fs_error *err)
{
	/* the output memory (samples x channels) is checked by fs_run_create;
	   this only keeps the sample count a size_t */
	if (r->duration_s * r->output_rate_hz > 1e12)
		return fs_error_at(err, FS_ERR_INPUT, "run", 0, 0,
			"run: %g samples is too many (duration x output_rate must "
			"stay below 1e12)", r->duration_s * r->output_rate_hz);
	if (r->computer == FS_COMPUTER_SAMPLED &&
	    (r->integrator != FS_INTEGRATOR_DISCRETE || r->mode != FS_MODE_STAND))
		return fs_error_at(err, FS_ERR_INPUT, "run.computer", 0, 0,
			"run.computer: sampled needs run.integrator discrete and "
			"run.mode stand");
	return FS_OK;
}

static fs_status check_stab(const fs_config *c, fs_error *err)
{
	const fs_stab_spec *s = &c->stabilizer;
	if (!s->enabled)
		return FS_OK;
	if (s->attach < 0 || s->attach >= c->model.n_masses)
		return fs_error_at(err, FS_ERR_INPUT, "stabilizer.attach", 0, 0,
			"stabilizer.attach: must name one of the vehicle masses");
	if (s->k_ref < 0 || s->c_ref < 0 || s->mvm < 0)
		return fs_error_at(err, FS_ERR_INPUT, "stabilizer", 0, 0,
			"stabilizer: coefficients must be finite and k_ref, c_ref, "
			"mvm >= 0");
	return FS_OK;
}

fs_status fs_config_validate(const fs_config *c, fs_error *err)
{
	fs_status s;
	if ((s = fs_field_check(c, err)) || (s = check_run(&c->run, err)) ||
	    (s = check_stab(c, err)))
		return s;
	if (c->actuator.kind == FS_ACT_SECOND_ORDER &&
	    (!pos(c->actuator.bandwidth_hz) || !pos(c->actuator.zeta)))
		return fs_error_at(err, FS_ERR_INPUT, "actuator", 0, 0,
			"actuator: bandwidth (Hz) and zeta must be positive");
	const fs_live_spec *l = &c->live;
	if (fabs(l->hold) >= l->stroke)
		return fs_error_at(err, FS_ERR_INPUT, "live.hold", 0, 0,
			"live.hold: must lie inside the stroke (|hold| < %g, got %g)",
			l->stroke, l->hold);
	return FS_OK;
}

/* ------------------------------------------------------------ marks */

int fs_config_mark_find(const fs_config *c, const char *path)
{
	for (int i = 0; i < c->n_marks; i++)
		if (strcmp(c->marks[i].path, path) == 0)
			return i;
	return -1;
}

void fs_config_mark(fs_config *c, const char *path, int file, int line, int col)
{
	if (!c || strlen(path) >= sizeof c->marks[0].path)
		return;
	int i = fs_config_mark_find(c, path);
	if (i < 0 && c->n_marks == FS_MAX_MARKS)
		return;
	if (i < 0)
		i = c->n_marks++;
	fs_mark *m = &c->marks[i];
	snprintf(m->path, sizeof m->path, "%s", path);
	m->file = file;
	m->line = line;
	m->col = col;
}

/* ---------------------------------------------------------- finishing */

/* A table a preset names may be any file (/etc/passwd): its bytes are
 * not the preset's, so a message about it keeps the place (file:line:col)
 * and drops every quoted token ('...' -> "the field"), in place. */
static char *unquote(char *msg)
{
	char out[FS_ERROR_MSG_MAX];
	size_t k = 0;
	for (const char *p = msg; *p && k + 10 < sizeof out;) {
		const char *end = *p == '\'' ? strchr(p + 1, '\'') : NULL;
		if (end) {
			k += (size_t)snprintf(out + k, sizeof out - k, "the field");
			p = end + 1;
		} else {
			out[k++] = *p++;
		}
	}
	out[k] = '\0';
	memcpy(msg, out, k + 1);
	return msg;
}

/* Prefixes a check's message with where its field (err->field) came from:
 * its file:line:col, or "--set"; a field without a mark takes the mark of
 * the nearest enclosing one ("vehicle.links[2].k" -> "vehicle.links[2]" ->
 * "vehicle.links" -> "vehicle" -> the document). */
static fs_status at_mark(const fs_config *cfg, fs_status st, fs_error *err)
{
	if (!err)
		return st;
	char msg[FS_ERROR_MSG_MAX], key[FS_ERROR_FIELD_MAX];
	snprintf(msg, sizeof msg, "%s", err->msg);
	snprintf(key, sizeof key, "%s", err->field);
	int i;
	while ((i = fs_config_mark_find(cfg, key)) < 0 && key[0]) {
		char *cut = strrchr(key, '.'), *br = strrchr(key, '[');
		if (br && (!cut || br > cut))
			cut = br;
		if (cut)
			*cut = '\0';
		else
			key[0] = '\0';
	}
	if (i < 0)
		i = fs_config_mark_find(cfg, "");
	const fs_mark *m = i >= 0 ? &cfg->marks[i] : NULL;
	char field[FS_ERROR_FIELD_MAX];
	snprintf(field, sizeof field, "%s", err->field);
	if (m && m->file < 0) {
		size_t pl = strlen(m->path);
		bool same = !strncmp(msg, m->path, pl) && msg[pl] == ':';
		return fs_error_at(err, st, field, 0, 0, "--set %s=...: %s", m->path,
				   same ? msg + pl + 1 + (msg[pl + 1] == ' ') : msg);
	}
	const char *file = m && m->file == 1 ? cfg->model_path : cfg->path;
	if (m)
		return fs_error_at(err, st, field, m->line, m->col, "%s:%d:%d: %s",
				   file, m->line, m->col, msg);
	return fs_error_at(err, st, field, 0, 0, "%s: %s", file, msg);
}

fs_status fs_config_place_error(const fs_config *cfg, fs_status st, fs_error *err)
{
	return at_mark(cfg, st, err);
}

fs_status fs_config_finish(fs_config *cfg, fs_error *err)
{
	fs_deplete *d = &cfg->model.motor;
	d->kind = d->isp_s > 0 ? FS_DEPLETE_ISP
		  : d->burn_rate > 0 ? FS_DEPLETE_BURN_RATE
		  : d->m_prop > 0 ? FS_DEPLETE_PROPELLANT : FS_DEPLETE_NONE;
	fs_status st = fs_model_finish(&cfg->model, err);
	if (st)
		return at_mark(cfg, st, err);
	if ((st = fs_config_validate(cfg, err)))
		return at_mark(cfg, st, err);
	/* a table is converted to the model's units on load */
	cfg->thrust.system = cfg->model.units;
	cfg->thrust.g = cfg->model.g;
	fs_thrust *th = NULL;
	if ((st = fs_thrust_create(&cfg->thrust, &th, err)) ||
	    (st = fs_motor_mass_check(d, th, err))) {
		fs_thrust_free(&th);
		/* an error about no field, from a table, is about the table
		   file and already names its file (and line) */
		if (err && !err->field[0] && cfg->thrust.shape == FS_THRUST_TABLE &&
		    cfg->thrust.file[0]) {
			unquote(err->msg);
			return st;
		}
		return at_mark(cfg, st, err);
	}
	fs_thrust_free(&th);
	return FS_OK;
}
