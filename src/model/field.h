/*
 * field.h - the preset vocabulary: one table of every scalar field of a
 * scenario (fs_config) by its dotted path, with its member, type, default,
 * valid range or names, unit and meaning.
 *
 * Everything that names a preset field reads this table: fs_config_init
 * (the defaults), fs_config_validate (the ranges), the YAML reader and
 * writer (preset.c: a section's keys are its rows), --set, get and text,
 * completion (fs_field_paths, fs_field_choices) and the field tables of
 * docs/presets.md (fs_field_doc_markdown; tests/field_doc.c checks them).
 * A new field is one row in src/model/field.c and its member in config.h
 * (docs/hacking.md, "Adding a preset field").
 *
 * The engines that set fields many times (sweep, mc, tune, uncertainty)
 * resolve a path once into an fs_field_id and set numbers through
 * fs_field_set_num: no number goes through text, and no engine needs the
 * YAML module.
 */
#ifndef FS_FIELD_H
#define FS_FIELD_H

#include <stdbool.h>
#include <stddef.h>

#include "model/config.h"
#include "base/status.h"

typedef enum {
	FS_FIELD_NUM,    /* double, any finite number                       */
	FS_FIELD_POS,    /* double, finite, > 0                             */
	FS_FIELD_NONNEG, /* double, finite, >= 0                            */
	FS_FIELD_BOOL,   /* bool: true/yes/on/1, false/no/off/0             */
	FS_FIELD_LONG,   /* long, a whole number >= 1                       */
	FS_FIELD_INT,    /* long, any whole number                          */
	FS_FIELD_STR,    /* char[size]                                      */
	FS_FIELD_PATH,   /* char[size], relative to the file, must open     */
	FS_FIELD_ENUM,   /* int, the index of one of names                  */
	FS_FIELD_MASS    /* int, the index of a vehicle mass (-1 = none)    */
} fs_field_type;

/* A row of one scalar, or of one member of every vehicle mass or link
 * (path "vehicle.masses.NAME.m", "vehicle.links.A-B.k"). */
typedef enum {
	FS_FIELD_SCALAR,
	FS_FIELD_OF_MASS,
	FS_FIELD_OF_LINK
} fs_field_item;

typedef struct fs_field {
	const char *path;    /* dotted path: YAML section.key and --set       */
	fs_field_type type;
	size_t off, size;    /* the member in fs_config (ROW's member)         */
	double def;          /* default: the number, 0/1, the enum index, -1
				for no mass; strings default to ""           */
	const char *unit;    /* "" when none                                  */
	const char *meaning; /* one line for docs/presets.md                  */
	/* A bound tighter than the type, checked by fs_config_validate:
	   "(0, 1)", "[1e-12, 1e-2]", "(0, 1e6]", "> -1", ">= 1024", or NULL */
	const char *range;
	const char *const *names;  /* FS_FIELD_ENUM: NULL-terminated          */
	bool save_if_set;    /* saved only when set: > 0, non-empty, not the
				first name, a mass                          */
	bool (*saved)(const fs_config *c); /* saved only when true; NULL = always */
	int group;           /* --set of one clears its group's others (0: none) */
	void (*after_set)(fs_config *c); /* derived members, after a set      */
	fs_field_item item;
	size_t stride;       /* FS_FIELD_OF_*: bytes from one mass/link to the next */
} fs_field;

/* The rows, in table order (the order of --set's lists, the saver and the
 * docs); fs_field_row(i) for 0 <= i < fs_field_count(). */
int fs_field_count(void);
const fs_field *fs_field_row(int i);
/* The row of a scalar path ("run.rtol"), or -1. */
int fs_field_find(const char *path);

/* One field of a configuration: a row, and for a per-mass or per-link row
 * the mass or link index (else -1). */
typedef struct {
	int row;
	int item;
} fs_field_id;

/* Resolves a dotted path against cfg (whose masses and links name the
 * items).  FS_ERR_RANGE without a message when path is no field at all;
 * FS_ERR_INPUT with a message starting with `where` (e.g. "--set ") for a
 * vehicle path that names no mass or link. */
fs_status fs_field_resolve(const fs_config *cfg, const char *path,
			   fs_field_id *id /* OUT */, const char *where,
			   fs_error *err);

/* The dotted path of id into buf ("vehicle.masses.M1.m"). */
void fs_field_id_path(const fs_config *cfg, fs_field_id id, char *buf, size_t n);

/* Sets the field from text as a file gives it: checks the type (a
 * positive number, one of the names, a mass, a file that opens) and
 * writes the member; a PATH is taken relative to dir (NULL: as given).
 * Messages are "<where>PATH: what was wrong (got 'TEXT')". */
fs_status fs_field_parse(fs_config *cfg, fs_field_id id, const char *text,
			 const char *where, const char *dir, fs_error *err);

/* A number of type t (FS_FIELD_NUM, _POS, _NONNEG) from text, for the
 * numbers a file holds outside the table (a mass's m, a check's max):
 * the type's check and message, as fs_field_parse gives them. */
fs_status fs_field_parse_number(fs_field_type t, const char *path,
				const char *unit, const char *text,
				const char *where, double *out /* OUT */,
				fs_error *err);

/* true/yes/on/1 and false/no/off/0; false for another text. */
bool fs_field_parse_bool(const char *text, bool *out /* OUT */);

/* Sets a field to a number as --set would set the same value: the type's
 * check, the group (a newly given motor.isp clears burn_rate and
 * propellant_mass), the source mark "--set".  Booleans take 0 and 1;
 * enums, masses and strings take the number's shortest text.  On refusal
 * cfg is unchanged and the message is --set's ("--set PATH: ... (got
 * 'V')"). */
fs_status fs_field_set_num(fs_config *cfg, fs_field_id id, double v,
			   fs_error *err);

/* The fields one number moves together: "thrust.rise=thrust.fall" (a
 * sweep axis over both edges), resolved once. */
#define FS_FIELD_TARGET_MAX 8
typedef struct {
	int n;
	fs_field_id id[FS_FIELD_TARGET_MAX];
} fs_field_target;

/* Resolves "PATH[=PATH...]" against cfg; a path that is no field is
 * FS_ERR_INPUT with --set's message ("--set PATH: unknown field (known:
 * ...)"). */
fs_status fs_field_target_resolve(const fs_config *cfg, const char *paths,
				  fs_field_target *t /* OUT */, fs_error *err);

/* fs_field_set_num of v on every field of t, in order; on refusal the
 * fields before the refused one are set (the caller's scratch copy). */
fs_status fs_field_target_set(fs_config *cfg, const fs_field_target *t,
			      double v, fs_error *err);

/* "PATH=VALUE" (and "PATH=PATH2=VALUE", all or none) as --set applies it;
 * messages name option ("--set", "--param"). */
fs_status fs_field_assign(fs_config *cfg, const char *assignment,
			  const char *option, fs_error *err);

/* The value of a number field (FS_FIELD_NUM, _POS, _NONNEG); false for
 * another type. */
bool fs_field_get_num(const fs_config *cfg, fs_field_id id, double *v /* OUT */);

/* The value of a field as a preset writes it, into buf: the shortest
 * decimal that reads back exactly, true/false, the enum's name, a whole
 * number, the mass's name or the string ("(none)" and "?" for an unset
 * mass or enum).  *quote says whether YAML needs it quoted (strings and
 * names).  false when buf is too small. */
bool fs_field_value_text(const fs_config *cfg, fs_field_id id, char *buf,
			 size_t n, bool *quote /* OUT, may be NULL */);

/* Whether a save writes row i of cfg (its saved predicate and
 * save_if_set). */
bool fs_field_is_saved(const fs_config *cfg, int i);

/* The shortest decimal that reads back to x exactly, into buf (>= 32). */
const char *fs_field_shortest(double x, char *buf, size_t n);

/* The names an enum or boolean field takes (NULL-terminated), or NULL. */
const char *const *fs_field_choices(const char *path);

/* Space-separated list of every path (static, built once). */
const char *fs_field_paths(void);

/* "known: a.x a.y" for the section of path, or the section list, into
 * buf: what an unknown-field message offers. */
const char *fs_field_known(const char *path, char *buf, size_t n);

/* Sets every row's default (fs_config_init; members outside the table
 * are the caller's). */
void fs_field_defaults(fs_config *cfg);

/* Every number row finite and inside its range; err names the field
 * (err->field) and the bound. */
fs_status fs_field_check(const fs_config *cfg, fs_error *err);

/* The field tables of docs/presets.md (Markdown, one table per section),
 * malloc'ed; NULL when out of memory. */
char *fs_field_doc_markdown(void);

#endif
