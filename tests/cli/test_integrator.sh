#!/usr/bin/env bash
# test_integrator.sh - `--integrator discrete|cvode` (preset run.integrator)
# on run, check, sweep, tune, psd and tui: the exact discrete stepper and
# CVODE at rtol 1e-9 agree within 1e-4 relative; the Figure 7-15 check
# (x0 "never greater than 0.04 inches peak to peak") passes on both; bad
# values exit 2 with one line.
#
# usage: tests/cli/test_integrator.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" integ "$@"
# expect_exit2 NAME NEEDLE ARGS...: exit 2, one stderr line containing NEEDLE
expect_exit2() {
	local name=$1 needle=$2
	shift 2
	run_fs "$@"
	if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] && grep -qF -- "$needle" "$TMP/err"; then
		pass "$name"
	else
		flunk "$name" "exit $rc" "stderr: $(head -c 300 "$TMP/err")"
	fi
}
TIGHT="--set run.rtol=1e-9 --set run.atol=1e-12 --set run.max_steps=1000000"
F715=presets/kroeger-ch7.yaml

# run: both integrators, JSON compared metric by metric
"$FS" run $F715 --integrator discrete --json "$TMP/d.json" >/dev/null 2>"$TMP/err"; rd=$?
# shellcheck disable=SC2086
"$FS" run $F715 --integrator cvode $TIGHT --json "$TMP/c.json" >/dev/null 2>>"$TMP/err"; rcv=$?
if [ "$rd" -eq 0 ] && [ "$rcv" -eq 0 ] && why=$(python3 -c '
import json, sys
d, c = (json.load(open(f)) for f in sys.argv[1:3])
if d["integrator"] != "discrete" or c["integrator"] != "cvode": sys.exit("integrators %s %s" % (d["integrator"], c["integrator"]))
for k in ("x0_pp", "x0_max_abs", "F_max", "xm_pp", "drift_amplitude"):
    if abs(d[k] - c[k]) > 1e-4 * abs(c[k]): sys.exit("%s: %r vs %r" % (k, d[k], c[k]))
if not 0.035 <= d["x0_pp"] <= 0.04: sys.exit("x0_pp %r outside Figure 7-15" % d["x0_pp"])
if d["steps"] != 30000 or d["mass_nodes"] < 2: sys.exit("steps %r nodes %r" % (d["steps"], d["mass_nodes"]))
' "$TMP/d.json" "$TMP/c.json" 2>&1); then
	pass "run: discrete and CVODE (rtol 1e-9) agree within 1e-4 on Figure 7-15"
else
	flunk "run: discrete and CVODE (rtol 1e-9) agree within 1e-4 on Figure 7-15" "exit $rd/$rcv ${why:-}" "$(head -c 300 "$TMP/err")"
fi

# check: the seed's 0.04 in limit passes on both
for i in discrete cvode; do
	run_fs check $F715 --integrator $i
	if [ "$rc" -eq 0 ] && grep -q "PASS  x0_pp" "$TMP/out"; then
		pass "check --integrator $i: Figure 7-15 x0_pp <= 0.04 in passes"
	else
		flunk "check --integrator $i: Figure 7-15 x0_pp <= 0.04 in passes" "exit $rc" "$(head -c 300 "$TMP/out")"
	fi
done

# the preset field is the same switch
sed 's/^  mode: stand/  mode: stand\n  integrator: cvode/' $F715 >"$TMP/p.yaml"
sed -i "s#^model: ../models/#model: $ROOT/models/#" "$TMP/p.yaml"
run_fs run "$TMP/p.yaml" --json -
if [ "$rc" -eq 0 ] && grep -q '"integrator": "cvode"' "$TMP/out"; then
	pass "run.integrator: cvode in the preset selects CVODE"
else
	flunk "run.integrator: cvode in the preset selects CVODE" "exit $rc" "$(head -c 300 "$TMP/err")"
fi
run_fs run "$TMP/p.yaml" --integrator discrete --json -
if [ "$rc" -eq 0 ] && grep -q '"integrator": "discrete"' "$TMP/out"; then
	pass "--integrator overrides the preset's run.integrator"
else
	flunk "--integrator overrides the preset's run.integrator" "exit $rc" "$(head -c 300 "$TMP/err")"
fi

# sweep: the same e sweep on both
"$FS" sweep presets/kroeger-ch7-step.yaml --param reference.e=0.996,0.998,1.0,1.002 \
	--metric x0_pp,drift_amplitude --set run.output_rate=10000 --integrator discrete --json "$TMP/sd.json" >/dev/null 2>"$TMP/err"; rd=$?
# shellcheck disable=SC2086
"$FS" sweep presets/kroeger-ch7-step.yaml --param reference.e=0.996,0.998,1.0,1.002 \
	--metric x0_pp,drift_amplitude --set run.output_rate=10000 --integrator cvode $TIGHT --json "$TMP/sc.json" >/dev/null 2>>"$TMP/err"; rcv=$?
if [ "$rd" -eq 0 ] && [ "$rcv" -eq 0 ] && why=$(python3 -c '
import json, sys
d, c = (json.load(open(f))["points"] for f in sys.argv[1:3])
assert len(d) == len(c) == 4
for a, b in zip(d, c):
    for k, v in b["metrics"].items():
        if abs(a["metrics"][k] - v) > 1e-4 * abs(v): sys.exit("%s at %r: %r vs %r" % (k, a["params"], a["metrics"][k], v))
' "$TMP/sd.json" "$TMP/sc.json" 2>&1); then
	pass "sweep --integrator: the e sweep of the step preset agrees on both"
else
	flunk "sweep --integrator: the e sweep of the step preset agrees on both" "exit $rd/$rcv ${why:-}" "$(head -c 300 "$TMP/err")"
fi

# psd: the x0 spectrum's RMS agrees on both
"$FS" psd $F715 --channel x0 --integrator discrete --json "$TMP/pd.json" >/dev/null 2>"$TMP/err"; rd=$?
# shellcheck disable=SC2086
"$FS" psd $F715 --channel x0 --integrator cvode $TIGHT --json "$TMP/pc.json" >/dev/null 2>>"$TMP/err"; rcv=$?
if [ "$rd" -eq 0 ] && [ "$rcv" -eq 0 ] && why=$(python3 -c '
import json, sys
d, c = (json.load(open(f)) for f in sys.argv[1:3])
if abs(d["rms"] - c["rms"]) > 1e-4 * c["rms"]: sys.exit("rms %r vs %r" % (d["rms"], c["rms"]))
' "$TMP/pd.json" "$TMP/pc.json" 2>&1); then
	pass "psd --integrator: x0 RMS agrees on both"
else
	flunk "psd --integrator: x0 RMS agrees on both" "exit $rd/$rcv ${why:-}" "$(head -c 300 "$TMP/err")"
fi

# tune: e for the smallest drift (Figure 7-14: "in the vicinity of 0.998 to
# 1.000"), the same optimum on both integrators
"$FS" tune presets/kroeger-ch7-step.yaml --vary reference.e --objective drift_amplitude \
	--bounds reference.e=0.99:1.01 --integrator discrete --json "$TMP/td.json" >/dev/null 2>"$TMP/err"; rd=$?
# shellcheck disable=SC2086
"$FS" tune presets/kroeger-ch7-step.yaml --vary reference.e --objective drift_amplitude \
	--bounds reference.e=0.99:1.01 --integrator cvode $TIGHT --json "$TMP/tc.json" >/dev/null 2>>"$TMP/err"; rcv=$?
if [ "$rd" -eq 0 ] && [ "$rcv" -eq 0 ] && why=$(python3 -c '
import json, sys
d, c = (json.load(open(f))["optimum"]["reference.e"] for f in sys.argv[1:3])
if not 0.997 <= d <= 1.002: sys.exit("e %r outside Figure 7-14" % d)
if abs(d - c) > 1e-4: sys.exit("e %r vs %r" % (d, c))
' "$TMP/td.json" "$TMP/tc.json" 2>&1); then
	pass "tune --integrator: the drift-minimising e is the same on both (Figure 7-14)"
else
	flunk "tune --integrator: the drift-minimising e is the same on both (Figure 7-14)" "exit $rd/$rcv ${why:-}" "$(head -c 300 "$TMP/err")"
fi

expect_exit2 "run --integrator bogus exits 2 naming the choices" "discrete or cvode" run $F715 --integrator bogus
expect_exit2 "run.computer sampled in flight mode exits 2" "run.computer" run $F715 --set run.computer=sampled --mode flight
expect_exit2 "run.computer sampled with CVODE exits 2" "run.computer" run $F715 --set run.computer=sampled --integrator cvode
run_fs tui $F715 --integrator bogus
if [ "$rc" -eq 2 ] && grep -qF "discrete, cvode" "$TMP/err"; then
	pass "tui --integrator bogus exits 2"
else
	flunk "tui --integrator bogus exits 2" "exit $rc" "$(head -c 300 "$TMP/err")"
fi

finish
