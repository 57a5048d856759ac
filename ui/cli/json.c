/*
 * json.c - the CLI's JSON output over jansson (json.h): the calls build a
 * json_t tree, json_end dumps it indented with JSON_REAL_PRECISION(17) so
 * that numbers round-trip exactly.
 */
#include "cli/json.h"

#include <jansson.h>
#include <math.h>
#include <string.h>

void json_begin(json_writer *w, FILE *fp)
{
	memset(w, 0, sizeof *w);
	w->fp = fp;
}

/* Puts v (a new reference, stolen) under key in the innermost container,
 * or makes it the document. */
static void add(json_writer *w, const char *key, json_t *v)
{
	if (!v) {
		w->failed = true;
		return;
	}
	if (w->depth == 0) {
		if (w->root)
			json_decref(w->root);
		w->root = v;
		return;
	}
	json_t *c = w->stack[w->depth - 1];
	int rc = json_is_object(c) ? json_object_set_new(c, key ? key : "", v)
				   : json_array_append_new(c, v);
	if (rc)
		w->failed = true;
}

static void open_container(json_writer *w, const char *key, json_t *c)
{
	if (!c || w->depth == JSON_MAX_DEPTH) {
		w->failed = true;
		json_decref(c);
		return;
	}
	json_incref(c); /* the stack's reference, dropped on close */
	add(w, key, c);
	w->stack[w->depth++] = c;
}

static void close_container(json_writer *w)
{
	if (w->depth > 0)
		json_decref(w->stack[--w->depth]);
}

void json_obj_open(json_writer *w, const char *key)
{
	open_container(w, key, json_object());
}

void json_arr_open(json_writer *w, const char *key)
{
	open_container(w, key, json_array());
}

void json_obj_close(json_writer *w)
{
	close_container(w);
}

void json_arr_close(json_writer *w)
{
	close_container(w);
}

/* Whole numbers are written without a fraction ("20000", as the old
 * writer did and as readers that tell int from float expect); every other
 * finite number with 17 digits. */
void json_num(json_writer *w, const char *key, double v)
{
	if (!isfinite(v))
		add(w, key, json_null());
	else if (v == trunc(v) && fabs(v) < 9007199254740992.0) /* 2^53 */
		add(w, key, json_integer((json_int_t)v));
	else
		add(w, key, json_real(v));
}

void json_int(json_writer *w, const char *key, long v)
{
	add(w, key, json_integer((json_int_t)v));
}

void json_str(json_writer *w, const char *key, const char *s)
{
	add(w, key, json_string(s ? s : ""));
}

void json_bool(json_writer *w, const char *key, bool v)
{
	add(w, key, json_boolean(v));
}

bool json_end(json_writer *w)
{
	while (w->depth > 0)
		close_container(w);
	bool ok = !w->failed && w->root &&
		  json_dumpf(w->root, w->fp, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) == 0 &&
		  fputc('\n', w->fp) != EOF;
	if (!ok)
		fprintf(stderr, "flightstand: cannot write the JSON output%s\n",
			w->failed ? " (out of memory, or nested too deep)" : "");
	json_decref(w->root);
	w->root = NULL;
	return ok;
}
