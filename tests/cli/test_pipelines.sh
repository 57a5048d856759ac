#!/usr/bin/env bash
# test_pipelines.sh - `flightstand check` as a CI pipeline uses it: several
# presets in one process, JUnit XML checked against the required elements
# and attributes of Jenkins' JUnit schema (junit-10.xsd of the xUnit
# plugin) and the issue's GitLab attributes, TAP checked against TAP 14's
# grammar, a failing check on a copy, expected failures (expect: fail, the
# Figure 7-11 bound), presets without checks (--strict), and JSON that is
# byte-identical run to run with --no-timing.
#
# usage: tests/cli/test_pipelines.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" pipelines "$@"

# junit_ok FILE FAILURES: FILE is JUnit XML as Jenkins and GitLab read it,
# with FAILURES failure elements; prints why not and fails otherwise.
junit_ok() {
	python3 - "$1" "$2" <<'PY'
import sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
want_failures = int(sys.argv[2])
def need(el, attrs):
    for a in attrs:
        if a not in el.attrib:
            sys.exit("<%s> lacks %s= (%s)" % (el.tag, a, el.attrib))
def count(el, a):
    v = el.attrib[a]
    if not v.isdigit():
        sys.exit("<%s %s=%r> is not a count" % (el.tag, a, v))
    return int(v)
def seconds(el):
    float(el.attrib["time"])  # raises on a non-number
assert root.tag == "testsuites", root.tag
tot = dict(tests=0, failures=0, errors=0, skipped=0)
suites = list(root)
if not suites:
    sys.exit("no testsuite")
for s in suites:
    if s.tag != "testsuite":
        sys.exit("<%s> inside <testsuites>" % s.tag)
    # junit-10.xsd: name and tests required; the issue: failures errors
    # skipped time too
    need(s, ["name", "tests", "failures", "errors", "skipped", "time"])
    seconds(s)
    # junit-10.xsd's order: properties?, testcase*, system-out?, system-err?
    order = {"properties": 0, "testcase": 1, "system-out": 2, "system-err": 3}
    last = -1
    got = dict(tests=0, failures=0, errors=0, skipped=0)
    for c in s:
        if c.tag not in order:
            sys.exit("<%s> inside <testsuite>" % c.tag)
        if order[c.tag] < last or (order[c.tag] in (0, 2, 3) and order[c.tag] == last):
            sys.exit("<%s> out of the schema's order in %s" % (c.tag, s.attrib["name"]))
        last = order[c.tag]
        if c.tag != "testcase":
            continue
        need(c, ["name", "classname", "file", "time"])
        seconds(c)
        got["tests"] += 1
        corder = {"skipped": 0, "error": 1, "failure": 2, "system-out": 3, "system-err": 4}
        clast = -1
        for r in c:
            if r.tag not in corder:
                sys.exit("<%s> inside <testcase>" % r.tag)
            if corder[r.tag] < clast or (r.tag == "skipped" and clast == 0):
                sys.exit("<%s> out of order in testcase %s" % (r.tag, c.attrib["name"]))
            clast = corder[r.tag]
            if r.tag in ("failure", "error", "skipped"):
                need(r, ["message"])
                got[{"failure": "failures", "error": "errors", "skipped": "skipped"}[r.tag]] += 1
            if r.tag == "failure" and not all(k in r.attrib["message"] for k in ("=", "want")):
                sys.exit("failure message lacks the metric, value and limit: %r" % r.attrib["message"])
    for k in got:
        if count(s, k) != got[k]:
            sys.exit("%s: %s=%s but %d found" % (s.attrib["name"], k, s.attrib[k], got[k]))
        tot[k] += got[k]
for k in tot:
    if k in root.attrib and count(root, k) != tot[k]:
        sys.exit("<testsuites %s=%s> but %d found" % (k, root.attrib[k], tot[k]))
if tot["failures"] != want_failures:
    sys.exit("%d failure elements, expected %d" % (tot["failures"], want_failures))
PY
}

# tap_ok FILE NOT_OK: FILE is a TAP 14 stream (its grammar: version line,
# one plan, test points numbered in order as many as planned, YAML blocks
# indented two spaces between --- and ... that parse, directives TODO and
# SKIP) with NOT_OK "not ok" points that are not TODO.
tap_ok() {
	python3 - "$1" "$2" <<'PY'
import re, sys, yaml
lines = open(sys.argv[1]).read().split("\n")
want_not_ok = int(sys.argv[2])
if lines[-1] != "":
    sys.exit("no newline at the end")
lines = lines[:-1]
if lines[0] != "TAP version 14":
    sys.exit("first line %r, not 'TAP version 14'" % lines[0])
point = re.compile(r"^(not )?ok(?: (\d+))?(?: -)?(?: ((?:[^#\\]|\\[#\\])*?))?"
                   r"(?: # (TODO|SKIP)(?:\S*)(?: (.*))?)?$")
plan = None
n = 0
not_ok = 0
i = 1
while i < len(lines):
    l = lines[i]
    m = re.match(r"^1\.\.(\d+)(?: # .*)?$", l)
    if m:
        if plan is not None:
            sys.exit("a second plan at line %d" % (i + 1))
        if n and i != len(lines) - 1:
            sys.exit("a plan after test points must be the last line")
        plan = int(m.group(1))
    elif l.startswith("ok") or l.startswith("not ok"):
        m = point.match(l)
        if not m:
            sys.exit("line %d is not a test point: %r" % (i + 1, l))
        n += 1
        if m.group(2) and int(m.group(2)) != n:
            sys.exit("test point %s out of order (expected %d)" % (m.group(2), n))
        if m.group(1) and m.group(4) != "TODO":
            not_ok += 1
        if m.group(4) and not (m.group(5) or "").strip():
            sys.exit("line %d: %s without a reason" % (i + 1, m.group(4)))
        if i + 1 < len(lines) and lines[i + 1] == "  ---":
            j = i + 2
            block = []
            while j < len(lines) and lines[j] != "  ...":
                if not lines[j].startswith("  "):
                    sys.exit("line %d: YAML block line not indented: %r" % (j + 1, lines[j]))
                block.append(lines[j][2:])
                j += 1
            if j == len(lines):
                sys.exit("YAML block of test %d never ends" % n)
            doc = yaml.safe_load("\n".join(block))
            if not isinstance(doc, dict):
                sys.exit("YAML block of test %d is not a mapping" % n)
            i = j
    elif l.startswith("#") or l == "" or l.startswith("pragma ") or l.startswith("Bail out!"):
        pass
    else:
        sys.exit("line %d is not TAP: %r" % (i + 1, l))
    i += 1
if plan is None:
    sys.exit("no plan")
if plan != n:
    sys.exit("plan 1..%d but %d test points" % (plan, n))
if not_ok != want_not_ok:
    sys.exit("%d 'not ok' (not TODO), expected %d" % (not_ok, want_not_ok))
PY
}

# --- every preset in one process: green, with both reports -------------------
run_fs check presets/*.yaml --junit "$TMP/r.xml" --tap -
n_presets=$(ls presets/*.yaml | wc -l)
if [ "$rc" -eq 0 ] && [ -s "$TMP/r.xml" ]; then
	pass "check presets/*.yaml --junit r.xml --tap - exits 0"
else
	flunk "check presets/*.yaml --junit r.xml --tap - exits 0" "exit $rc" \
		"$(head -c 600 "$TMP/err")"
fi
if why=$(junit_ok "$TMP/r.xml" 0 2>&1) &&
   [ "$(grep -c '<testsuite ' "$TMP/r.xml")" -eq "$n_presets" ]; then
	pass "the JUnit XML has Jenkins' required elements and attributes, a suite per preset"
else
	flunk "the JUnit XML has Jenkins' required elements and attributes, a suite per preset" \
		"$why" "$(head -c 600 "$TMP/r.xml")"
fi
if why=$(tap_ok "$TMP/out" 0 2>&1); then
	pass "the TAP on stdout follows TAP 14's grammar, no failure"
else
	flunk "the TAP on stdout follows TAP 14's grammar, no failure" "$why" \
		"$(head -c 600 "$TMP/out")"
fi
# Figure 7-11's 0.04 in bound fails on purpose (its note says why):
# JUnit skipped with the reason, TAP "not ok ... # TODO reason"
if grep -q '<skipped message="expected failure (x0_pp = 0.0487437 in, want &lt;= 0.04 in): Kroeger' "$TMP/r.xml" &&
   grep -q '^not ok [0-9]* - presets/kroeger-ch7-pulse-m1.yaml: x0_pp <= 0.04 # TODO expected failure' "$TMP/out"; then
	pass "Figure 7-11's bound is an expected failure: JUnit skipped, TAP # TODO, with the reason"
else
	flunk "Figure 7-11's bound is an expected failure: JUnit skipped, TAP # TODO, with the reason" \
		"$(grep -A2 pulse-m1 "$TMP/r.xml" | head -c 600)" "$(grep pulse-m1 "$TMP/out")"
fi
# a preset without checks: skipped, a warning on stderr
if grep -q 'presets/kroeger-appb-analog.yaml: warning: no checks' "$TMP/err" &&
   grep -q '^ok [0-9]* - presets/kroeger-appb-analog.yaml: checks # SKIP the preset has no checks' "$TMP/out"; then
	pass "a preset without checks is a warning and a TAP SKIP"
else
	flunk "a preset without checks is a warning and a TAP SKIP" "$(cat "$TMP/err")"
fi

# --- --strict: no checks is a failure ------------------------------------------
run_fs check presets/kroeger-appb-analog.yaml --strict --tap -
if [ "$rc" -eq 1 ] && grep -q '^not ok 1 - presets/kroeger-appb-analog.yaml: checks$' "$TMP/out" &&
   why=$(tap_ok "$TMP/out" 1 2>&1); then
	pass "check --strict: a preset without checks exits 1, not ok"
else
	flunk "check --strict: a preset without checks exits 1, not ok" "exit $rc $why" "$(cat "$TMP/out")"
fi

# --- a failing check on a copy -------------------------------------------------
sed -e 's/max: 0\.04}/max: 0.03}/' -e "s#\.\./models/#$ROOT/models/#" \
	presets/kroeger-ch7.yaml >"$TMP/tight.yaml"
run_fs check presets/kroeger-ch7.yaml "$TMP/tight.yaml" --junit "$TMP/f.xml" --tap -
if [ "$rc" -eq 1 ] && why=$(junit_ok "$TMP/f.xml" 1 2>&1) &&
   grep -q '<failure message="x0_pp = 0.0396797 in, want &lt;= 0.03 in" type="check"' "$TMP/f.xml" &&
   grep -q "^not ok 2 - $TMP/tight.yaml: x0_pp <= 0.03\$" "$TMP/out" &&
   grep -q '^    got: 0.0396797' "$TMP/out" && tap_ok "$TMP/out" 1 >/dev/null 2>&1; then
	pass "one failing check on a copy: exit 1, a failure element with value and limit, not ok"
else
	flunk "one failing check on a copy: exit 1, a failure element with value and limit, not ok" \
		"exit $rc ${why:-}" "$(head -c 800 "$TMP/f.xml")" "$(cat "$TMP/out")"
fi

# --- a preset that does not load, among good ones ------------------------------
run_fs check presets/kroeger-ch7.yaml tests/preset/link-unknown-mass.yaml --junit "$TMP/e.xml"
if [ "$rc" -eq 2 ] && grep -q '<error message="tests/preset/link-unknown-mass.yaml:8:20:' "$TMP/e.xml" &&
   grep -q 'presets/kroeger-ch7.yaml: 1 check, all passed' "$TMP/out"; then
	pass "a preset that does not load: the others still run, an error element, exit 2"
else
	flunk "a preset that does not load: the others still run, an error element, exit 2" \
		"exit $rc" "$(head -c 800 "$TMP/e.xml")"
fi

# --- expect: fail ---------------------------------------------------------------
# an expected failure that passes (its note no longer holds): a pass with
# a word, a failure under --strict
sed -e 's/max: 0\.04}/max: 0.04, expect: fail, note: "a test of an expected failure"}/' \
	-e "s#\.\./models/#$ROOT/models/#" presets/kroeger-ch7.yaml >"$TMP/xpass.yaml"
run_fs check "$TMP/xpass.yaml"
rc1=$rc
grep -q 'XPASS x0_pp' "$TMP/out" && grep -q 'marked expect: fail' "$TMP/out"
seen=$?
run_fs check "$TMP/xpass.yaml" --strict
if [ "$rc1" -eq 0 ] && [ "$seen" -eq 0 ] && [ "$rc" -eq 1 ]; then
	pass "an expected failure that passes: XPASS, exit 0; --strict exit 1"
else
	flunk "an expected failure that passes: XPASS, exit 0; --strict exit 1" "exit $rc1 / $rc"
fi
sed -e 's/max: 0\.04}/max: 0.04, expect: maybe}/' -e "s#\.\./models/#$ROOT/models/#" \
	presets/kroeger-ch7.yaml >"$TMP/bad-expect.yaml"
run_fs check "$TMP/bad-expect.yaml"
if [ "$rc" -eq 2 ] && grep -q "^flightstand: $TMP/bad-expect.yaml:25:[0-9]*: checks\[0\].expect: 'maybe': expected pass or fail\$" "$TMP/err"; then
	pass "expect: maybe exits 2 naming file:line and what is right"
else
	flunk "expect: maybe exits 2 naming file:line and what is right" "exit $rc" "$(cat "$TMP/err")"
fi
sed -e 's/max: 0\.04}/max: 0.04, expect: fail}/' -e "s#\.\./models/#$ROOT/models/#" \
	presets/kroeger-ch7.yaml >"$TMP/no-note.yaml"
run_fs check "$TMP/no-note.yaml"
if [ "$rc" -eq 2 ] && grep -q "checks\[0\].expect: fail needs a note" "$TMP/err"; then
	pass "expect: fail without a note exits 2"
else
	flunk "expect: fail without a note exits 2" "exit $rc" "$(cat "$TMP/err")"
fi

# --- deterministic JSON ----------------------------------------------------------
run_fs check presets/kroeger-ch7.yaml --json - --no-timing
cp "$TMP/out" "$TMP/j1"
run_fs check presets/kroeger-ch7.yaml --json - --no-timing
if [ "$rc" -eq 0 ] && cmp -s "$TMP/j1" "$TMP/out" && ! grep -q wall_ms "$TMP/out" &&
   python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["passed"] and "timing" not in d' "$TMP/out"; then
	pass "two check --json - --no-timing runs are byte-identical, no timing"
else
	flunk "two check --json - --no-timing runs are byte-identical, no timing" "exit $rc" \
		"$(diff "$TMP/j1" "$TMP/out" | head -5)"
fi
run_fs check presets/kroeger-ch7.yaml presets/kroeger-ch7-pulse-m1.yaml --json -
if [ "$rc" -eq 0 ] && python3 - "$TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert isinstance(d, list) and len(d) == 2, d
assert all(p["timing"]["wall_ms"] > 0 and "wall_ms" not in p for p in d), d
m1 = d[1]
assert m1["passed"] and m1["checks"][0]["expect"] == "fail" and not m1["checks"][0]["passed"], m1
PY
then
	pass "check of two presets --json -: an array, wall time only in timing"
else
	flunk "check of two presets --json -: an array, wall time only in timing" "exit $rc" \
		"$(head -c 400 "$TMP/out")"
fi

# --- usage -------------------------------------------------------------------------
run_fs check presets/kroeger-ch7.yaml --junit - --tap -
if [ "$rc" -eq 2 ] && grep -q "only one of" "$TMP/err"; then
	pass "check --junit - --tap - exits 2: one stream on stdout"
else
	flunk "check --junit - --tap - exits 2: one stream on stdout" "exit $rc" "$(cat "$TMP/err")"
fi
run_fs check presets/kroeger-ch7.yaml presets/kroeger-ch7-step.yaml --csv "$TMP/x.csv"
if [ "$rc" -eq 2 ] && [ ! -e "$TMP/x.csv" ]; then
	pass "check of two presets --csv exits 2, writes nothing"
else
	flunk "check of two presets --csv exits 2, writes nothing" "exit $rc"
fi

finish
