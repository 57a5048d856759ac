/* units.c - unit systems and file units (units.h), one table each. */
#include "base/units.h"

#include <stdio.h>
#include <string.h>

const char *const fs_units_system_names[] = {"lbf-in-s", "N-m-s", NULL};
#define system_names fs_units_system_names

typedef struct {
	const char *cls, *unit[FS_UNITS_COUNT];
} unit_row;

static const unit_row classes[] = {
	{"mass", {"lbf*s^2/in", "kg"}},
	{"force", {"lbf", "N"}},
	{"force*s", {"lbf*s", "N*s"}},
	{"force/length", {"lbf/in", "N/m"}},
	{"force*s/length", {"lbf*s/in", "N*s/m"}},
	{"length", {"in", "m"}},
	{"length/s", {"in/s", "m/s"}},
	{"length/s^2", {"in/s^2", "m/s^2"}},
	{"mass/s", {"lbf*s/in", "kg/s"}},
};

typedef struct {
	const char *name;
	double size; /* in N or s */
} file_unit;

static const file_unit forces[] = {
	{"N", 1.0}, {"kN", 1000.0}, {"lbf", FS_N_PER_LBF},
};
static const file_unit times[] = {{"s", 1.0}, {"ms", 1e-3}};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

const char *fs_units_system_name(fs_units u)
{
	return (unsigned)u < FS_UNITS_COUNT ? system_names[u] : "?";
}

bool fs_units_system_parse(const char *s, fs_units *out)
{
	for (int i = 0; i < FS_UNITS_COUNT; i++)
		if (s && !strcmp(s, system_names[i])) {
			*out = (fs_units)i;
			return true;
		}
	return false;
}

const char *fs_units_name(fs_units u, const char *cls)
{
	if (!cls)
		return "";
	for (size_t i = 0; i < COUNT(classes); i++)
		if (!strcmp(cls, classes[i].cls))
			return classes[i].unit[(unsigned)u < FS_UNITS_COUNT ? u : 0];
	return cls;
}

static bool find(const file_unit *t, size_t n, const char *s, double *v)
{
	for (size_t i = 0; s && i < n; i++)
		if (!strcmp(s, t[i].name)) {
			*v = t[i].size;
			return true;
		}
	return false;
}

bool fs_units_force_parse(const char *s, double *newtons)
{
	return find(forces, COUNT(forces), s, newtons);
}

void fs_units_force_list(char *buf, size_t n)
{
	size_t len = 0;
	if (n)
		buf[0] = '\0';
	for (size_t i = 0; i < COUNT(forces) && len < n; i++)
		len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? ", " : "",
					forces[i].name);
}

bool fs_units_time_parse(const char *s, double *seconds)
{
	return find(times, COUNT(times), s, seconds);
}

double fs_units_newtons_per_force(fs_units u)
{
	return u == FS_UNITS_N_M_S ? 1.0 : FS_N_PER_LBF;
}

double fs_units_mass_from_kg(fs_units u, double kg, double g)
{
	return u == FS_UNITS_N_M_S ? kg : kg * FS_LBF_PER_KG / g;
}
