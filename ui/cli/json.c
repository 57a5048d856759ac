/* json.c - the CLI's JSON writer (json.h). */
#include "json.h"

#include <math.h>

void json_begin(json_writer *w, FILE *fp)
{
	w->fp = fp;
	w->depth = 0;
	w->first[0] = true;
}

static void str(FILE *fp, const char *s)
{
	fputc('"', fp);
	for (; *s; s++) {
		unsigned char c = (unsigned char)*s;
		if (c == '"' || c == '\\')
			fprintf(fp, "\\%c", c);
		else if (c < 0x20)
			fprintf(fp, "\\u%04x", c);
		else
			fputc(c, fp);
	}
	fputc('"', fp);
}

static void item(json_writer *w, const char *key)
{
	if (!w->first[w->depth])
		fputc(',', w->fp);
	w->first[w->depth] = false;
	if (w->depth > 0) {
		fputc('\n', w->fp);
		for (int i = 0; i < w->depth; i++)
			fputs("  ", w->fp);
	}
	if (key) {
		str(w->fp, key);
		fputs(": ", w->fp);
	}
}

static void open(json_writer *w, const char *key, char c)
{
	item(w, key);
	fputc(c, w->fp);
	if (w->depth < 31)
		w->depth++;
	w->first[w->depth] = true;
}

static void close(json_writer *w, char c)
{
	bool empty = w->first[w->depth];
	if (w->depth > 0)
		w->depth--;
	if (!empty) {
		fputc('\n', w->fp);
		for (int i = 0; i < w->depth; i++)
			fputs("  ", w->fp);
	}
	fputc(c, w->fp);
}

void json_obj_open(json_writer *w, const char *key) { open(w, key, '{'); }
void json_obj_close(json_writer *w) { close(w, '}'); }
void json_arr_open(json_writer *w, const char *key) { open(w, key, '['); }
void json_arr_close(json_writer *w) { close(w, ']'); }

void json_num(json_writer *w, const char *key, double v)
{
	item(w, key);
	if (isfinite(v))
		fprintf(w->fp, "%.10g", v);
	else
		fputs("null", w->fp);
}

void json_int(json_writer *w, const char *key, long v)
{
	item(w, key);
	fprintf(w->fp, "%ld", v);
}

void json_str(json_writer *w, const char *key, const char *s)
{
	item(w, key);
	str(w->fp, s);
}

void json_bool(json_writer *w, const char *key, bool v)
{
	item(w, key);
	fputs(v ? "true" : "false", w->fp);
}

void json_end(json_writer *w) { fputc('\n', w->fp); }
