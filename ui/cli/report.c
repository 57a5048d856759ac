/* report.c - JUnit XML and TAP 14 for check (report.h). */
#include "cli/report.h"

#include <math.h>
#include <string.h>

report_counts report_count(const report_suite *s, int n)
{
	report_counts c = { 0, 0, 0, 0 };
	for (int i = 0; i < n; i++)
		for (int k = 0; k < s[i].n; k++) {
			c.tests++;
			report_kind kd = s[i].cases[k].kind;
			c.failures += kd == REPORT_FAIL;
			c.errors += kd == REPORT_ERROR;
			c.skipped += kd == REPORT_XFAIL || kd == REPORT_SKIP;
		}
	return c;
}

/* ---- JUnit ----------------------------------------------------------- */

/* text as XML character data or an attribute value: & < > " escaped,
 * control characters other than tab and newline (not allowed in XML 1.0)
 * replaced by '?' */
static void xml(FILE *fp, const char *text)
{
	for (const unsigned char *p = (const unsigned char *)(text ? text : ""); *p; p++) {
		switch (*p) {
		case '&': fputs("&amp;", fp); break;
		case '<': fputs("&lt;", fp); break;
		case '>': fputs("&gt;", fp); break;
		case '"': fputs("&quot;", fp); break;
		case '\n': fputs("&#10;", fp); break;
		case '\t': fputs("&#9;", fp); break;
		default: fputc(*p < 0x20 || *p == 0x7f ? '?' : *p, fp);
		}
	}
}

/* the same inside an element: newlines kept as they are */
static void xml_text(FILE *fp, const char *text)
{
	for (const char *p = text ? text : ""; *p; p++) {
		if (*p == '\n')
			fputc('\n', fp);
		else {
			char one[2] = { *p, 0 };
			xml(fp, one);
		}
	}
}

static void time_attr(FILE *fp, double t)
{
	if (t >= 0 && isfinite(t))
		fprintf(fp, " time=\"%.3f\"", t);
}

static void junit_case(FILE *fp, const report_suite *s, const report_case *c)
{
	fputs("    <testcase name=\"", fp);
	xml(fp, c->name);
	fputs("\" classname=\"", fp);
	xml(fp, c->classname);
	fputs("\" file=\"", fp);
	xml(fp, s->file);
	fputc('"', fp);
	time_attr(fp, c->time_s);
	if (c->kind == REPORT_PASS) {
		fputs("/>\n", fp);
		return;
	}
	fputs(">\n", fp);
	const char *el = c->kind == REPORT_FAIL ? "failure"
			 : c->kind == REPORT_ERROR ? "error" : "skipped";
	fprintf(fp, "      <%s message=\"", el);
	xml(fp, c->message);
	fputc('"', fp);
	if (c->kind == REPORT_FAIL)
		fputs(" type=\"check\"", fp);
	if (c->detail && c->detail[0]) {
		fputs(">", fp);
		xml_text(fp, c->detail);
		fprintf(fp, "</%s>\n", el);
	} else {
		fputs("/>\n", fp);
	}
	fputs("    </testcase>\n", fp);
}

int report_junit(FILE *fp, const report_suite *s, int n)
{
	report_counts all = report_count(s, n);
	double t = 0;
	bool timed = true;
	for (int i = 0; i < n; i++) {
		timed = timed && s[i].time_s >= 0;
		t += s[i].time_s;
	}
	fputs("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", fp);
	fprintf(fp, "<testsuites name=\"flightstand check\" tests=\"%d\" failures=\"%d\" "
		"errors=\"%d\" skipped=\"%d\"", all.tests, all.failures, all.errors,
		all.skipped);
	time_attr(fp, timed ? t : -1);
	fputs(">\n", fp);
	for (int i = 0; i < n; i++) {
		report_counts c = report_count(&s[i], 1);
		fputs("  <testsuite name=\"", fp);
		xml(fp, s[i].name);
		fprintf(fp, "\" tests=\"%d\" failures=\"%d\" errors=\"%d\" skipped=\"%d\"",
			c.tests, c.failures, c.errors, c.skipped);
		/* Jenkins' schema wants a time on every suite */
		fprintf(fp, " time=\"%.3f\"", s[i].time_s >= 0 ? s[i].time_s : 0.0);
		fputs(" file=\"", fp);
		xml(fp, s[i].file);
		fputs("\">\n", fp);
		for (int k = 0; k < s[i].n; k++)
			junit_case(fp, &s[i], &s[i].cases[k]);
		if (s[i].system_out) {
			fputs("    <system-out>", fp);
			xml_text(fp, s[i].system_out);
			fputs("</system-out>\n", fp);
		}
		fputs("  </testsuite>\n", fp);
	}
	fputs("</testsuites>\n", fp);
	return ferror(fp);
}

/* ---- TAP 14 ---------------------------------------------------------- */

/* A YAML double-quoted scalar. */
static void yq(FILE *fp, const char *text)
{
	fputc('"', fp);
	for (const unsigned char *p = (const unsigned char *)(text ? text : ""); *p; p++) {
		if (*p == '"' || *p == '\\')
			fprintf(fp, "\\%c", *p);
		else if (*p == '\n')
			fputs("\\n", fp);
		else if (*p < 0x20 || *p == 0x7f)
			fprintf(fp, "\\x%02x", *p);
		else
			fputc(*p, fp);
	}
	fputc('"', fp);
}

/* A TAP description: no '#' (it starts a directive) and one line. */
static void tap_desc(FILE *fp, const char *a, const char *b)
{
	const char *parts[2] = { a, b };
	for (int k = 0; k < 2; k++) {
		if (k)
			fputs(": ", fp);
		for (const char *p = parts[k] ? parts[k] : ""; *p; p++)
			fputc(*p == '#' ? '_' : *p == '\n' ? ' ' : *p, fp);
	}
}

/* One line of a directive's reason: no newline. */
static void tap_reason(FILE *fp, const char *why)
{
	for (const char *p = why ? why : ""; *p; p++)
		fputc(*p == '\n' ? ' ' : *p, fp);
}

int report_tap(FILE *fp, const report_suite *s, int n)
{
	report_counts all = report_count(s, n);
	fprintf(fp, "TAP version 14\n1..%d\n", all.tests);
	int k = 0;
	for (int i = 0; i < n; i++)
		for (int j = 0; j < s[i].n; j++) {
			const report_case *c = &s[i].cases[j];
			bool ok = c->kind == REPORT_PASS || c->kind == REPORT_SKIP;
			fprintf(fp, "%s %d - ", ok ? "ok" : "not ok", ++k);
			tap_desc(fp, s[i].name, c->name);
			if (c->kind == REPORT_XFAIL || c->kind == REPORT_SKIP) {
				fputs(c->kind == REPORT_XFAIL ? " # TODO " : " # SKIP ", fp);
				tap_reason(fp, c->message);
			}
			fputc('\n', fp);
			if (c->kind != REPORT_FAIL && c->kind != REPORT_ERROR)
				continue;
			fputs("  ---\n  message: ", fp);
			yq(fp, c->message);
			fprintf(fp, "\n  severity: %s\n", c->kind == REPORT_FAIL ? "fail" : "error");
			if (c->metric) {
				fputs("  data:\n    metric: ", fp);
				yq(fp, c->metric);
				fprintf(fp, "\n    got: %.9g\n", c->value);
				if (c->has_min)
					fprintf(fp, "    min: %.9g\n", c->min);
				if (c->has_max)
					fprintf(fp, "    max: %.9g\n", c->max);
				if (c->unit && c->unit[0]) {
					fputs("    unit: ", fp);
					yq(fp, c->unit);
					fputc('\n', fp);
				}
			}
			fputs("  file: ", fp);
			yq(fp, s[i].file);
			fputs("\n  ...\n", fp);
		}
	return ferror(fp);
}
