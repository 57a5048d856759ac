/*
 * json.h - a minimal streaming JSON writer for the CLI's --json output
 * (objects, arrays, numbers with full precision, escaped strings).
 */
#ifndef FS_CLI_JSON_H
#define FS_CLI_JSON_H

#include <stdbool.h>
#include <stdio.h>

typedef struct {
	FILE *fp;
	int depth;
	bool first[32]; /* no comma needed yet at this depth */
} json_writer;

void json_begin(json_writer *w, FILE *fp);
void json_obj_open(json_writer *w, const char *key);  /* key NULL in arrays */
void json_obj_close(json_writer *w);
void json_arr_open(json_writer *w, const char *key);
void json_arr_close(json_writer *w);
void json_num(json_writer *w, const char *key, double v); /* non-finite: null */
void json_int(json_writer *w, const char *key, long v);
void json_str(json_writer *w, const char *key, const char *s);
void json_bool(json_writer *w, const char *key, bool v);
void json_end(json_writer *w); /* final newline */

#endif
