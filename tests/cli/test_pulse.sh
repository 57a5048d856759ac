#!/usr/bin/env bash
# test_pulse.sh - the pulse case of Figures 7-11 and 7-12 from the command
# line (docs/physics.md, "The pulse case"): the presets' checks state
# Kroeger's 0.04 in bound and flightstand's own figure with a note saying
# why they differ; `sweep` moves the pulse's two edges on one axis and finds
# where x0_pp crosses 0.04 in; the recorder filter; a bad note exits 2.
#
# usage: tests/cli/test_pulse.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" pulse "$@"

# Figure 7-11: Kroeger's bound fails for a documented reason (an expected
# failure, expect: fail), flightstand's own figure passes, exit 0, and the
# notes are printed under the results.
run_fs check presets/kroeger-ch7-pulse-m1.yaml
if [ "$rc" -eq 0 ] && grep -q "XFAIL x0_pp          = 0.04874.*(want <= 0.04)" "$TMP/out" &&
   grep -q "PASS  x0_pp          = 0.04874.*(want in \[0.0482, 0.0492\])" "$TMP/out" &&
   grep -q "never greater than 0.04 inches peak to peak" "$TMP/out" &&
   grep -q 'docs/physics.md' "$TMP/out"; then
	pass "check fig 7-11: 0.04 in bound fails as expected with its note, flightstand's 0.0487 passes, exit 0"
else
	flunk "check fig 7-11: 0.04 in bound fails as expected with its note, flightstand's 0.0487 passes, exit 0" \
		"exit $rc" "$(head -c 1500 "$TMP/out")"
fi

# Figure 7-12: both checks pass at the caption's e = 0.998; the JSON carries
# the notes.
run_fs check presets/kroeger-ch7-pulse-m2.yaml --json -
if [ "$rc" -eq 0 ] && python3 - "$TMP/out" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d["checks"]
assert d["passed"] and len(c) == 2, d
assert abs(c[0]["value"] - 0.03974) < 5e-5, c[0]
assert "0.0003 in" in c[0]["note"] and "0.9979" in c[0]["note"], c[0]
assert "0.0397" in c[1]["note"], c[1]
PY
then
	pass "check fig 7-12: 0.0397 in passes both checks, JSON notes say by how little"
else
	flunk "check fig 7-12: 0.0397 in passes both checks, JSON notes say by how little" \
		"exit $rc" "$(head -c 800 "$TMP/out")"
fi

# The sweep of the pulse's edges, both on one axis: x0_pp falls, and the
# crossing of 0.04 in (reported here) lies at 13.8 ms.
run_fs sweep presets/kroeger-ch7-pulse-m1.yaml --set thrust.shape=trapezoid \
	--set thrust.rise=thrust.fall=0.001 --set thrust.impulse=2800 --set run.duration=2 \
	--param "thrust.rise=thrust.fall=0.002:0.018:9" --metric x0_pp --csv "$TMP/rise.csv"
cross=$(python3 - "$TMP/rise.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
assert rows[0] == ["thrust.rise=thrust.fall", "x0_pp"], rows[0]
x = [float(r[0]) for r in rows[1:]]
y = [float(r[1]) for r in rows[1:]]
assert all(b < a for a, b in zip(y, y[1:])), y
for i in range(1, len(x)):
    if y[i - 1] > 0.04 >= y[i]:
        print("%.2f" % (1e3 * (x[i - 1] + (x[i] - x[i - 1]) * (y[i - 1] - 0.04) / (y[i - 1] - y[i]))))
PY
)
if [ "$rc" -eq 0 ] && [ -n "$cross" ] && python3 -c "import sys; sys.exit(not 13.3 < $cross < 14.3)"; then
	pass "sweep fig 7-11 rise=fall: x0_pp falls, crosses 0.04 in at $cross ms"
else
	flunk "sweep fig 7-11 rise=fall: x0_pp falls and crosses 0.04 in near 13.8 ms" \
		"exit $rc, crossing '$cross'" "$(head -c 600 "$TMP/err")"
fi

# The recorder hypothesis from the command line: the line, and the JSON.
run_fs run presets/kroeger-ch7-pulse-m1.yaml --set run.record_filter=92 --set run.duration=2
if [ "$rc" -eq 0 ] && grep -q "x0 as recorded       0.0468.* in peak to peak (92 Hz first-order recorder)" "$TMP/out"; then
	pass "run --set run.record_filter=92: x0 as recorded 0.0469 in (Kroeger's recorder unscaled)"
else
	flunk "run --set run.record_filter=92: x0 as recorded 0.0469 in" "exit $rc" "$(head -c 800 "$TMP/out")" "$(cat "$TMP/err")"
fi
run_fs run presets/kroeger-ch7-pulse-m1.yaml --set run.record_filter=-5
if [ "$rc" -eq 2 ] && grep -q "run.record_filter" "$TMP/err"; then
	pass "run.record_filter=-5 exits 2 naming the field"
else
	flunk "run.record_filter=-5 exits 2 naming the field" "exit $rc" "$(cat "$TMP/err")"
fi

# A check note that is not text: one line naming file:line:col and the field.
run_fs run tests/preset/check-note-list.yaml
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] &&
   grep -qF "tests/preset/check-note-list.yaml:6:13: checks[0].note: wrong type" "$TMP/err"; then
	pass "a check note given as a list exits 2 naming file:6:13 and checks[0].note"
else
	flunk "a check note given as a list exits 2 naming file:6:13 and checks[0].note" "exit $rc" "$(cat "$TMP/err")"
fi

# A refused second path changes nothing and names the bad path.
run_fs run presets/kroeger-ch7.yaml --set thrust.rise=thrust.peek=0.01
if [ "$rc" -eq 2 ] && grep -q "thrust.peek" "$TMP/err"; then
	pass "--set thrust.rise=thrust.peek=0.01 exits 2 naming thrust.peek"
else
	flunk "--set thrust.rise=thrust.peek=0.01 exits 2 naming thrust.peek" "exit $rc" "$(cat "$TMP/err")"
fi

finish
