/*
 * opts.c - the option rows of the commands (cli.h's cli_opt, in the shape of
 * git's parse-options): the one parser of a command's own options, the
 * usage line written from the rows, and the one message of a bad value.
 * The dispatcher (commands.c) has already split every "--opt=value" in
 * two and taken out the options several commands share.
 */
#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"

/* ---- the usage line ---------------------------------------------------- */

/* Appends fmt with a and b to buf at *len (truncated at n). */
static void put(char *buf, size_t n, size_t *len, const char *fmt, const char *a,
		const char *b)
{
	if (*len < n)
		*len += (size_t)snprintf(buf + *len, n - *len, fmt, a, b);
}

/* "--opt ARG" (or "--opt") of o into buf at *len. */
static void put_row(char *buf, size_t n, size_t *len, const cli_opt *o)
{
	put(buf, n, len, "%s%s", o->name, o->arg ? " " : "");
	if (o->arg)
		put(buf, n, len, "%s%s", o->arg, "");
}

/* The row of c (its own, or a common one it takes) named by the len bytes
 * at name, or NULL. */
static const cli_opt *row_named(const cli_cmd *c, const char *name, size_t len)
{
	for (const cli_opt *o = c->options; o && o->name; o++)
		if (strlen(o->name) == len && !strncmp(o->name, name, len))
			return o;
	for (const cli_opt *o = cli_common_options(); o->name; o++)
		if ((c->common & cli_common_bit(o)) && strlen(o->name) == len &&
		    !strncmp(o->name, name, len))
			return o;
	return NULL;
}

/* Whether c's synopsis names o as {--opt}. */
static bool in_head(const cli_cmd *c, const cli_opt *o)
{
	size_t len = strlen(o->name);
	for (const char *p = strchr(c->synopsis, '{'); p; p = strchr(p + 1, '{'))
		if (!strncmp(p + 1, o->name, len) && p[1 + len] == '}')
			return true;
	return false;
}

static void put_appended(char *buf, size_t n, size_t *len, const cli_opt *o)
{
	bool req = o->flags & CLI_F_REQUIRED;
	put(buf, n, len, "%s%s", *len ? " " : "", req ? "" : "[");
	put_row(buf, n, len, o);
	put(buf, n, len, "%s%s", req ? "" : "]",
	    o->type == CLI_T_LIST || (o->flags & CLI_F_REPEAT) ? "..." : "");
}

void cli_synopsis(const cli_cmd *c, char *buf, size_t n)
{
	size_t len = 0;
	buf[0] = '\0';
	for (const char *p = c->synopsis; *p;) {
		const char *close = *p == '{' ? strchr(p, '}') : NULL;
		const cli_opt *o = close ? row_named(c, p + 1, (size_t)(close - p - 1)) : NULL;
		if (o) {
			put_row(buf, n, &len, o);
			p = close + 1;
		} else {
			char ch[2] = { *p++, '\0' };
			put(buf, n, &len, "%s%s", ch, "");
		}
	}
	for (const cli_opt *o = c->options; o && o->name; o++)
		if (!in_head(c, o))
			put_appended(buf, n, &len, o);
	for (const cli_opt *o = cli_common_options(); o->name; o++)
		if ((c->common & cli_common_bit(o)) && !in_head(c, o))
			put_appended(buf, n, &len, o);
}

/* ---- errors ------------------------------------------------------------ */

int cli_usage_error(const cli_cmd *c, const char *msg)
{
	char syn[2048];
	cli_synopsis(c, syn, sizeof syn);
	fprintf(stderr, "flightstand %s: %s (usage: flightstand %s%s%s)\n", c->name,
		msg, c->name, syn[0] ? " " : "", syn);
	return CLI_BAD_INPUT;
}

int cli_bad_value(const cli_cmd *c, const cli_opt *o, const char *value,
		  const char *what)
{
	char msg[1024];
	snprintf(msg, sizeof msg, "%s: %s%s%s%s", o->name,
		 o->flags & CLI_F_QUOTE ? "'" : "", o->flags & CLI_F_QUOTE ? value : "",
		 o->flags & CLI_F_QUOTE ? "': " : "", what);
	bool own = true;
	for (const cli_opt *k = cli_common_options(); k->name; k++)
		own = own && k != o;
	if (own && (c->flags & CLI_C_USAGE_IN_ERRORS))
		return cli_usage_error(c, msg);
	fprintf(stderr, "flightstand %s: %s\n", c->name, msg);
	return CLI_BAD_INPUT;
}

/* ---- values ------------------------------------------------------------ */

/* Whether v is in o's range; lo = hi = 0 is no range. */
static bool in_range(const cli_opt *o, double v)
{
	bool lo = o->flags & CLI_F_LO_OPEN ? v > o->lo : v >= o->lo;
	bool hi = o->flags & CLI_F_HI_OPEN ? v < o->hi : v <= o->hi;
	return (o->lo == 0 && o->hi == 0) || (lo && hi);
}

/* "a, b or c" of the choices "a|b|c". */
static void choices_text(const char *arg, char *buf, size_t n)
{
	size_t len = 0, k = strlen(arg);
	for (size_t i = 0; i < k && len + 5 < n; i++) {
		if (arg[i] != '|') {
			buf[len++] = arg[i];
			continue;
		}
		const char *sep = strchr(arg + i + 1, '|') ? ", " : " or ";
		len += (size_t)snprintf(buf + len, n - len, "%s", sep);
	}
	buf[len < n ? len : n - 1] = '\0';
}

static bool is_choice(const char *arg, const char *v)
{
	size_t n = strlen(v);
	for (const char *p = arg; p; p = strchr(p, '|') ? strchr(p, '|') + 1 : NULL)
		if (!strncmp(p, v, n) && (p[n] == '|' || !p[n]) && n)
			return true;
	return false;
}

int cli_opt_apply(const cli_cmd *c, const cli_opt *o, void *base, const char *v)
{
	char *at = (char *)base + o->target, msg[512];
	char *end;
	switch (o->type) {
	case CLI_T_FLAG:
		*(bool *)at = true;
		return CLI_OK;
	case CLI_T_STRING:
		if ((o->flags & CLI_F_ONCE) && *(const char **)at) {
			snprintf(msg, sizeof msg, "given twice (the second is '%s')", v);
			return cli_bad_value(c, o, v, msg);
		}
		*(const char **)at = v;
		return CLI_OK;
	case CLI_T_LIST: {
		cli_list *l = (cli_list *)at;
		if (l->n == CLI_MAX_LIST) {
			snprintf(msg, sizeof msg, "given more than %d times", CLI_MAX_LIST);
			return cli_bad_value(c, o, v, msg);
		}
		l->v[l->n++] = v;
		return CLI_OK;
	}
	case CLI_T_NUMBER: {
		errno = 0;
		double d = strtod(v, &end);
		if (end == v || *end || !isfinite(d) || !in_range(o, d)) {
			snprintf(msg, sizeof msg, "expected a finite number, got '%s'", v);
			return cli_bad_value(c, o, v, o->what ? o->what : msg);
		}
		*(double *)at = d;
		return CLI_OK;
	}
	case CLI_T_INT: {
		errno = 0;
		long k = strtol(v, &end, 10);
		if (end == v || *end || errno || !in_range(o, (double)k) ||
		    k < -2147483647L || k > 2147483647L) {
			snprintf(msg, sizeof msg, "expected a whole number, got '%s'", v);
			return cli_bad_value(c, o, v, o->what ? o->what : msg);
		}
		*(int *)at = (int)k;
		return CLI_OK;
	}
	case CLI_T_ENUM: {
		if (!is_choice(o->arg, v)) {
			char words[256];
			choices_text(o->arg, words, sizeof words);
			snprintf(msg, sizeof msg, "expected %s", words);
			return cli_bad_value(c, o, v, o->what ? o->what : msg);
		}
		*(const char **)at = v;
		return CLI_OK;
	}
	case CLI_T_CALLBACK:
		return o->cb(base, o->name, v);
	}
	return CLI_FAILURE;
}

int cli_parse(const cli_cmd *c, int argc, char **argv, void *args,
	      cli_list *operands)
{
	operands->n = 0;
	for (int i = 1; i < argc; i++) {
		const char *a = argv[i];
		if (a[0] != '-' || !a[1]) {
			if (operands->n == CLI_MAX_LIST)
				return cli_usage_error(c, "too many arguments");
			operands->v[operands->n++] = a;
			continue;
		}
		const cli_opt *o = NULL;
		for (const cli_opt *k = c->options; k && k->name && !o; k++)
			if (!strcmp(k->name, a))
				o = k;
		if (!o)
			return cli_unknown_option(c, a);
		if (o->arg && i + 1 >= argc) { /* the dispatcher checks this first */
			fprintf(stderr, "flightstand %s: %s: needs a value (%s)\n",
				c->name, o->name, o->arg);
			return CLI_BAD_INPUT;
		}
		int rc = cli_opt_apply(c, o, args, o->arg ? argv[++i] : NULL);
		if (rc)
			return rc;
	}
	return CLI_OK;
}
