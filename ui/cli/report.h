/*
 * report.h - test reports of `flightstand check` for CI pipelines: JUnit
 * XML as GitLab, Jenkins and GitHub's reporters parse it (testsuites >
 * testsuite name tests failures errors skipped time > testcase name
 * classname file time, with failure, error or skipped inside and the
 * suite's summary in system-out), and TAP version 14 (the plan, "ok N -
 * DESC" / "not ok N - DESC", a YAML diagnostic block under each failure,
 * "# TODO reason" for an expected failure, "# SKIP reason").
 *
 * A suite is one preset; a case is one of its checks (or the run itself
 * when it could not run).  The writers only format: the caller owns the
 * values and the stream (a safe write, or stdout).
 */
#ifndef FS_CLI_REPORT_H
#define FS_CLI_REPORT_H

#include <stdbool.h>
#include <stdio.h>

typedef enum {
	REPORT_PASS,
	REPORT_FAIL,   /* a check outside its limits                         */
	REPORT_ERROR,  /* the preset did not load or the run did not finish  */
	REPORT_XFAIL,  /* a check that fails for a documented reason         */
	REPORT_SKIP    /* nothing to check (a preset with no checks)         */
} report_kind;

typedef struct {
	const char *name;      /* "x0_pp <= 0.04"                            */
	const char *classname; /* "flightstand.check.kroeger-ch7"            */
	double time_s;         /* < 0: not measured (no time attribute)       */
	report_kind kind;
	const char *message;   /* one line: the metric, its value, its limit  */
	const char *detail;    /* more lines (a note), or NULL                */
	/* the figures of a check, for TAP's diagnostics (metric NULL: none) */
	const char *metric, *unit;
	double value, min, max;
	bool has_min, has_max;
} report_case;

typedef struct {
	const char *name;      /* the preset's path as given                  */
	const char *file;      /* the same, for each case's file attribute     */
	double time_s;         /* < 0: not measured                            */
	const char *system_out; /* the text summary, or NULL                   */
	const report_case *cases;
	int n;
} report_suite;

/* The counts over the suites. */
typedef struct { int tests, failures, errors, skipped; } report_counts;
report_counts report_count(const report_suite *s, int n);

/* Writes the n suites as one JUnit XML document.  Returns the stream's
 * error state (0 when every write went through). */
int report_junit(FILE *fp, const report_suite *s, int n);

/* Writes the n suites' cases as one TAP 14 stream (one test point a case,
 * described "PRESET: NAME"). */
int report_tap(FILE *fp, const report_suite *s, int n);

#endif
