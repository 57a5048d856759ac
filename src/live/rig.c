/*
 * rig.c - the registry of rig backends (rig.h): one row per backend, and
 * the spec parser every front end and the session share.
 *
 * A row is one line of FS_RIG_BACKENDS: NAME, the argument it takes (NULL:
 * none), its FS_RIG_* flags and one line saying what it is.  The row
 * expects the backend's file to define fs_rig_NAME_ops (its operations)
 * and fs_rig_NAME_parse (its argument's checker); docs/hacking.md,
 * "Adding a rig backend", has the recipe.
 */
#include "live/rig.h"

#include <pthread.h>
#include <stdio.h>
#include <string.h>

#define FS_RIG_BACKENDS(X)                                                     \
	X(sim, NULL, FS_RIG_LOCKSTEP | FS_RIG_RUNS_CURVE | FS_RIG_FAULTS,       \
	  "the simulated stand in process, with fault injection")              \
	X(replay, "FILE", FS_RIG_LOCKSTEP,                                     \
	  "a recorded firing: a live log or a CSV of t,F,xdd_m")               \
	X(udp, "HOST:PORT", FS_RIG_RUNS_CURVE | FS_RIG_OPTIONS,                \
	  "a rig on the wire protocol (docs/live-protocol.md)")

#define FS_RIG_DECLARE(name, arg, flags, what)                                 \
	extern const fs_rig_ops fs_rig_##name##_ops;                           \
	fs_status fs_rig_##name##_parse(const char *a, fs_error *err);
FS_RIG_BACKENDS(FS_RIG_DECLARE)
#undef FS_RIG_DECLARE

#define FS_RIG_ROW(n, a, f, w)                                                 \
	{ .name = #n, .arg = a, .what = w, .flags = f,                          \
	  .parse = fs_rig_##n##_parse, .ops = &fs_rig_##n##_ops },
static const fs_rig_backend table[] = { FS_RIG_BACKENDS(FS_RIG_ROW) };
#undef FS_RIG_ROW

#define N_ROWS (sizeof table / sizeof table[0])

const fs_rig_backend *fs_rig_backends(size_t *n)
{
	*n = N_ROWS;
	return table;
}

const fs_rig_backend *fs_rig_find(const char *name)
{
	for (size_t i = 0; i < N_ROWS; i++)
		if (strcmp(table[i].name, name) == 0)
			return &table[i];
	return NULL;
}

static char spec_list[256];

static void spec_list_make(void)
{
	char *buf = spec_list;
	size_t k = 0;
	for (size_t i = 0; i < N_ROWS && k < sizeof spec_list; i++) {
		const char *sep = i == 0 ? "" : i + 1 == N_ROWS ? " or " : ", ";
		int m = snprintf(buf + k, sizeof spec_list - k, "%s%s%s%s", sep, table[i].name,
				 table[i].arg ? ":" : "", table[i].arg ? table[i].arg : "");
		k += m > 0 ? (size_t)m : 0;
	}
}

const char *fs_rig_spec_list(void)
{
	static pthread_once_t once = PTHREAD_ONCE_INIT;
	pthread_once(&once, spec_list_make);
	return spec_list;
}

fs_status fs_rig_from_spec(const char *text, fs_rig_spec *out, fs_error *err)
{
	if (!text)
		text = "";
	size_t nl = strcspn(text, ":");
	char name[32];
	const fs_rig_backend *b = NULL;
	if (nl < sizeof name) {
		memcpy(name, text, nl);
		name[nl] = '\0';
		b = fs_rig_find(name);
	}
	if (!b)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend '%.200s': expected %s",
				    text, fs_rig_spec_list());
	if (b->ops->version != FS_RIG_OPS_VERSION)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend %s: built for rig "
				    "interface %d, this build has %d", b->name,
				    b->ops->version, FS_RIG_OPS_VERSION);
	const char *arg = text[nl] == ':' ? text + nl + 1 : "";
	if (strlen(arg) >= sizeof out->arg)
		return fs_error_set(err, FS_ERR_INPUT, "rig backend %s: the argument is "
				    "longer than %d characters", b->name, FS_RIG_SPEC_MAX - 1);
	fs_status s = b->parse(arg, err);
	if (s)
		return s;
	out->backend = b;
	snprintf(out->arg, sizeof out->arg, "%s", arg);
	return FS_OK;
}

fs_status fs_rig_spec_option(fs_rig_spec *s, const char *key, const char *value,
			     fs_error *err)
{
	const fs_rig_backend *b = s->backend;
	if (!(b->flags & FS_RIG_OPTIONS))
		return fs_error_set(err, FS_ERR_INPUT, "%s=%s: the %s backend takes no "
				    "options", key, value, b->name);
	char arg[FS_RIG_SPEC_MAX];
	int n = snprintf(arg, sizeof arg, "%s,%s=%s", s->arg, key, value);
	if (n < 0 || (size_t)n >= sizeof arg)
		return fs_error_set(err, FS_ERR_INPUT, "%s=%s: the %s spec would be "
				    "longer than %d characters", key, value, b->name,
				    FS_RIG_SPEC_MAX - 1);
	fs_status st = b->parse(arg, err);
	if (!st)
		memcpy(s->arg, arg, sizeof arg);
	return st;
}

void fs_rig_spec_text(const fs_rig_spec *s, char *buf, size_t n)
{
	snprintf(buf, n, "%s%s%s", s->backend->name, s->arg[0] ? ":" : "", s->arg);
}

void fs_rig_faults_none(fs_rig_faults *f)
{
	memset(f, 0, sizeof *f);
	f->nan_at = f->stuck_at = f->fault_at = f->stall_at = f->force_at = -1;
}

bool fs_rig_faults_any(const fs_rig_faults *f)
{
	return f->nan_at >= 0 || f->stuck_at >= 0 || f->fault_at >= 0 ||
	       f->stall_at >= 0 || f->force_at >= 0;
}
