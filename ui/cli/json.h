/*
 * json.h - the CLI's --json output, built with jansson (Debian
 * libjansson-dev) and written in one piece by json_end: objects, arrays,
 * escaped UTF-8 strings and numbers with 17 significant digits (whole
 * numbers below 2^53 without a fraction), so that every double reads back
 * bit for bit (as fs_preset_save writes them).
 * The calls nest like the document: open, add, close.
 */
#ifndef FS_CLI_JSON_H
#define FS_CLI_JSON_H

#include <stdbool.h>
#include <stdio.h>

#define JSON_MAX_DEPTH 32

typedef struct {
	FILE *fp;
	int depth;
	void *stack[JSON_MAX_DEPTH]; /* json_t *: the open containers     */
	void *root;                  /* json_t *: the document            */
	bool failed;                 /* out of memory or too deep         */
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
/* Writes the document and a newline to fp and frees it; false when it
 * could not be built or written (a message on stderr). */
bool json_end(json_writer *w);

#endif
