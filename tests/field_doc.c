/*
 * field_doc.c - the field tables of docs/presets.md, generated from the
 * field table (src/model/field.c, fs_field_doc_markdown), so that the document
 * cannot drift from the code.
 *
 *   field-doc                 prints the tables
 *   field-doc --check FILE    exit 0 when FILE's generated part is what
 *                             the table gives, 1 (with a line saying so)
 *                             when not: the test `field-doc`
 *   field-doc --update FILE   rewrites FILE's generated part (through the
 *                             one safe write) after a row changed
 *
 * The generated part lies between the BEGIN and END lines below.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/field.h"
#include "base/safefile.h"
#include "base/textfile.h"

#define BEGIN "<!-- fields: generated from src/model/field.c by tests/field_doc.c; do not edit -->\n"
#define END "<!-- end of the generated fields -->\n"

/* The document with its generated part replaced by tables (malloc'ed), or
 * NULL with a message when it has no BEGIN ... END part. */
static char *with_tables(const char *doc, const char *tables, const char *path)
{
	const char *b = strstr(doc, BEGIN), *e = b ? strstr(b, END) : NULL;
	if (!b || !e) {
		fprintf(stderr, "%s: no generated part (the lines %.*s and %.*s)\n",
			path, (int)strlen(BEGIN) - 1, BEGIN, (int)strlen(END) - 1, END);
		return NULL;
	}
	size_t head = (size_t)(b - doc) + strlen(BEGIN), tl = strlen(tables);
	size_t tail = strlen(e);
	char *out = malloc(head + tl + tail + 1);
	if (!out)
		return NULL;
	memcpy(out, doc, head);
	memcpy(out + head, tables, tl);
	memcpy(out + head + tl, e, tail + 1);
	return out;
}

int main(int argc, char **argv)
{
	char *tables = fs_field_doc_markdown();
	if (!tables) {
		fprintf(stderr, "field-doc: out of memory\n");
		return 3;
	}
	if (argc == 1) {
		fputs(tables, stdout);
		free(tables);
		return 0;
	}
	if (argc != 3 || (strcmp(argv[1], "--check") && strcmp(argv[1], "--update"))) {
		fprintf(stderr, "usage: field-doc [--check FILE | --update FILE]\n");
		free(tables);
		return 2;
	}
	fs_error err;
	char *doc;
	size_t len;
	if (fs_text_load(argv[2], 1u << 20, &doc, &len, &err)) {
		fprintf(stderr, "field-doc: %s\n", err.msg);
		free(tables);
		return 2;
	}
	char *want = with_tables(doc, tables, argv[2]);
	int rc = want ? 0 : 2;
	if (want && !strcmp(argv[1], "--check") && strcmp(want, doc)) {
		fprintf(stderr, "%s: the field tables differ from src/model/field.c's; run "
			"field-doc --update %s\n", argv[2], argv[2]);
		rc = 1;
	} else if (want && !strcmp(argv[1], "--update") &&
		   fs_safefile_write(argv[2], want, strlen(want), &err)) {
		fprintf(stderr, "field-doc: %s\n", err.msg);
		rc = 3;
	}
	free(want);
	free(doc);
	free(tables);
	return rc;
}
