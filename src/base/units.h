/*
 * units.h - the unit systems of a model and the units of files from
 * outside, one table each (docs/design.md §3).  A preset's `units.system` is
 * lbf-in-s (Kroeger's: mass lbf*s^2/in = weight / g) or N-m-s; a RASP .eng
 * file is in newtons and kilograms; a CSV table says its units in its
 * header (`time_s,thrust_N`, `thrust [lbf]`) or in the preset
 * (`thrust.units`).  Every front end names units through this table, so a
 * number and its unit come from one place.
 */
#ifndef FS_UNITS_H
#define FS_UNITS_H

#include <stdbool.h>
#include <stddef.h>

typedef enum { FS_UNITS_LBF_IN_S, FS_UNITS_N_M_S, FS_UNITS_COUNT } fs_units;

/* Standard gravity in the two unit systems. */
#define FS_G_IN_PER_S2 386.08858 /* in / s^2 */
#define FS_G_M_PER_S2 9.80665    /* m / s^2  */

/* 1 lbf in newtons (exact by the 1959 definition) and 1 kg's weight in
 * lbf under standard gravity (1 / 0.45359237). */
#define FS_N_PER_LBF 4.4482216152605
#define FS_LBF_PER_KG 2.2046226218487757

/* "lbf-in-s", "N-m-s"; "?" when out of range. */
const char *fs_units_system_name(fs_units u);
/* The system names in enum order, NULL-terminated (the one table). */
extern const char *const fs_units_system_names[];
/* Parses a system name; false when unknown. */
bool fs_units_system_parse(const char *s, fs_units *out /* OUT */);

/* The unit of a quantity class in system u: classes "mass", "force",
 * "force*s", "force/length", "force*s/length", "length", "length/s^2",
 * "mass/s", "length/s".  An unknown class is returned as given. */
const char *fs_units_name(fs_units u, const char *cls);

/* A force unit a file may be written in ("N", "kN", "lbf"), with its size
 * in newtons; false when unknown. */
bool fs_units_force_parse(const char *s, double *newtons /* OUT */);
/* "N, kN, lbf" (the table's names) into buf, for messages. */
void fs_units_force_list(char *buf, size_t n);
/* A time unit ("s", "ms") in seconds; false when unknown. */
bool fs_units_time_parse(const char *s, double *seconds /* OUT */);

/* Newtons in one force unit of system u (4.448... for lbf-in-s). */
double fs_units_newtons_per_force(fs_units u);
/* A file's mass in kg as mass in system u with gravity g (length/s^2):
 * lbf-in-s: kg * 2.2046 lbf / g; N-m-s: kg. */
double fs_units_mass_from_kg(fs_units u, double kg, double g);

#endif
