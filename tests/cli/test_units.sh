#!/usr/bin/env bash
# test_units.sh - docs/units.md from the command line: files from outside are
# converted to the model's units (RASP .eng: N, kg), the units are printed,
# one burn time, the sampler holds follow MATLAB's c2d conventions with
# ZOH the default in the CLI as in the TUI, and the small figures of
# modes, tsti, psd, fit, tune and --param are right.
#
# usage: tests/cli/test_units.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" units "$@"
# check NAME PYTHON: runs PYTHON on $TMP/out (as d = parsed JSON when it
# parses) and passes when it exits 0.
check() {
	local name=$1 code=$2 why
	if [ "$rc" -eq 0 ] && why=$(python3 -c "
import json, sys
txt = open('$TMP/out').read()
try: d = json.loads(txt)
except ValueError: d = None
$code" 2>&1); then
		pass "$name"
	else
		flunk "$name" "exit $rc ${why:-}" "$(head -c 300 "$TMP/err")"
	fi
}

ENG=$ROOT/tests/data/thrust/motors.eng
# 8.8172 N*s: the trapezoid sum of the C6 points; / 4.4482216152605 N/lbf
run_fs thrust "$ENG"
check "thrust: the C6 of motors.eng has 1.9822 lbf*s (8.8172 N*s in the file)" '
assert "1.9822 lbf*s (8.8172 N*s in the file)" in txt, txt
assert "3.1676 lbf (14.09 N)" in txt, txt'
run_fs thrust "$ENG" --json -
check "thrust --json: total impulse 1.9822 lbf*s, units named" '
assert abs(d["total_impulse"] - 1.98219) < 5e-5, d
assert d["impulse_unit"] == "lbf*s" and d["file_force_unit"] == "N", d'
run_fs tsti "$ENG" --json -
check "tsti: the C6 has 1.9822 lbf*s and the thrust burn time 1.83 s" '
assert abs(d["total_impulse"] - 1.98219) < 5e-5, d
assert abs(d["burn_time"] - 1.8302) < 1e-3 and d["impulse_unit"] == "lbf*s", d'

# a file with three motors: run names the one it used, --motor picks
# another (TEST-A's impulse: the trapezoids of its four points, 3.1 N*s,
# / 4.4482216152605 N/lbf = 0.69691 lbf*s), and a name the file lacks is
# refused with the names it has
M="run presets/kroeger-ch7.yaml --set thrust.shape=table --set thrust.file=$ENG"
# shellcheck disable=SC2086
run_fs $M
check "run: a three-motor .eng names the motor used (the first, C6) and how to pick another" '
assert "thrust motor      C6, 1 of the 3 motors in" in txt and "--motor NAME picks another" in txt, txt'
# shellcheck disable=SC2086
run_fs $M --motor TEST-A
check "run --motor TEST-A: the second motor, 0.69691 lbf*s" '
assert "TEST-A, 2 of the 3 motors" in txt and "0.69691 lbf*s" in txt, txt'
# shellcheck disable=SC2086
run_fs $M --motor NOPE
if [ "$rc" -eq 2 ] && grep -q "motors.eng:44: no motor named NOPE (thrust.motor, --motor) .*available: C6, TEST-A, D21T" "$TMP/err"; then
	pass "run --motor NOPE: exit 2 at the file's end, naming the motors it has"
else
	flunk "run --motor NOPE" "exit $rc" "$(head -c 300 "$TMP/err")"
fi

# a run on the .eng, and on the same numbers in a CSV that does not say
# its units (read as the model's lbf): every output scales by 1/4.44822
RUN="run presets/kroeger-ch7.yaml --set thrust.shape=table --set run.duration=2
 --set run.output_rate=2000 --set motor.isp=1e30 --set run.rtol=1e-9 --set run.atol=1e-14 --json -"
# shellcheck disable=SC2086
"$FS" $RUN --set thrust.file="$ENG" >"$TMP/eng.json" 2>"$TMP/err"; rc=$?
# shellcheck disable=SC2086
"$FS" $RUN --set thrust.file="$ROOT/tests/data/units/c6_as_lbf.csv" >"$TMP/out" 2>>"$TMP/err"
rc=$((rc + $?))
check "run: the C6 delivers 1.9822 lbf*s and scales by 1/4.44822 against its N read as lbf" '
e = json.load(open("'"$TMP/eng.json"'"))
k = 1 / 4.4482216152605
assert abs(e["impulse"] - 1.98219) < 5e-5, e
assert abs(e["impulse"] / d["impulse"] - k) < 1e-9 * k, (e["impulse"], d["impulse"])
for m in ("F_max", "x0_pp", "x0_max_abs"):
    assert abs(e[m] / d[m] - k) < 1e-6 * k, (m, e[m] / d[m], k)
assert e["units"]["impulse"] == "lbf*s", e["units"]'

# an N-m-s model refuses a table that does not say its units
run_fs run presets/kroeger-ch7.yaml --set units.system=N-m-s --set thrust.shape=table \
	--set thrust.file="$ROOT/tests/data/units/c6_as_lbf.csv"
if [ "$rc" -eq 2 ] && grep -q "does not say its units" "$TMP/err" && grep -q "thrust.units" "$TMP/err"; then
	pass "run: an N-m-s model refuses a CSV without units, naming thrust.units"
else
	flunk "run: an N-m-s model refuses a CSV without units, naming thrust.units" "exit $rc" "$(cat "$TMP/err")"
fi
run_fs thrust "$ROOT/tests/data/units/nope.txt"
if [ "$rc" -eq 2 ] && grep -q "unknown file type (expected .csv" "$TMP/err"; then
	pass "thrust: an unknown extension is refused (one sniff, as tsti and thrust.file)"
else
	flunk "thrust: an unknown extension is refused (one sniff, as tsti and thrust.file)" "exit $rc" "$(cat "$TMP/err")"
fi

# --- holds: MATLAB c2d conventions on 24/((s+1)(s+2)(s+3)), T = 0.3 s ----
# Octave margin.m (zoh): GM 1.41 at 2.48 rad/s, PM 18.60 deg at 2.04 rad/s;
# MATLAB's c2d 'impulse' (factor T): GM 8.02 dB (docs/units.md)
for h in default zoh foh impulse; do
	if [ "$h" = default ]; then
		run_fs margins --zpk ";-1,-2,-3;24" --ts 0.3 --json -
	else
		run_fs margins --zpk ";-1,-2,-3;24" --ts 0.3 --hold "$h" --json -
	fi
	cp "$TMP/out" "$TMP/m_$h.json"
done
rc=0
check "margins --hold: zoh is the default and matches Octave; impulse GM 8.02 dB; foh between" '
z = json.load(open("'"$TMP/m_zoh.json"'")); df = json.load(open("'"$TMP/m_default.json"'"))
i = json.load(open("'"$TMP/m_impulse.json"'")); f = json.load(open("'"$TMP/m_foh.json"'"))
assert df == z and z["hold"] == "zoh", (df.get("hold"), z.get("hold"))
g = z["gain_margins"][0]; p = z["phase_margins"][0]
assert abs(g["ratio"] - 1.41) < 0.005 and abs(g["freq"] - 2.48) < 0.005, g
assert abs(p["deg"] - 18.60) < 0.01 and abs(p["freq"] - 2.04) < 0.005, p
assert abs(i["gain_margins"][0]["db"] - 8.02) < 0.01, i["gain_margins"]
assert 7 < f["gain_margins"][0]["db"] < 9 and f["hold"] == "foh", f["gain_margins"]' 
run_fs margins --zpk ";-1,-2,-3;24" --ts 0.3 --zoh --json -
check "margins --zoh is a synonym of --hold zoh" '
assert d == json.load(open("'"$TMP/m_zoh.json"'"))'

# the TUI shows the same figures for the same settings (golden screen
# stability_holds: T = 0.5 ms, hold impulse)
run_fs margins --preset presets/kroeger-ch7.yaml --ts 0.0005 --hold impulse --json -
check "margins --preset --hold impulse gives the Stability screen's figures" '
g = open("tests/tui/golden/stability_holds.txt").read()
pm = "PM %.4g deg at %.4g rad/s" % (d["pm_deg"], d["pm_freq"])
dm = "DM %.4g s" % d["delay_margin"]
assert pm in g and dm in g and "GM none" in g, (pm, dm)'

# --- the Stability screen's loop: margins an engineer can trust ----------
run_fs margins --preset presets/kroeger-ch7.yaml --json -
check "margins --preset: no gain margin from rounding noise near DC (was 298.9 dB at 3.77e-6 rad/s)" '
assert all(abs(g["db"]) < 200 and g["freq"] > 1e-3 for g in d["gain_margins"]), d["gain_margins"]'
run_fs margins --preset presets/kroeger-ch7.yaml --ts 0.0005 --json -
check "margins --preset --ts: no crossover at the undamped strut pole, no delay margin when unstable" '
assert all(abs(g["freq"] - 1167.35) > 1 for g in d["gain_margins"]), d["gain_margins"]
assert d["closed_loop_stable"] is False and d["delay_margin"] is None, d["delay_margin"]
assert "undamped open-loop pole at 1167" in d["note"] and "no delay margin" in d["note"], d["note"]'

# --- item 4: small wrong figures, one test each ---------------------------
run_fs modes presets/kroeger-ch7.yaml --at 5 --json -
check "modes --at 5: a rigid mode has no damping ratio (not zeta = -1)" '
rig = [m for k in ("stand_no_stabilizer", "flight") for m in d[k] if m["kind"] == "rigid"]
assert rig and all(m["zeta"] is None for m in rig), rig'
run_fs modes presets/kroeger-ch7.yaml --at 5
check "modes --at 5 prints - for the zeta of a rigid mode" '
rows = [l for l in txt.splitlines() if "rigid" in l]
assert rows and all(l.split()[1] == "-" for l in rows), rows'
run_fs tsti "$ENG"
check "tsti: a band edge the grid does not reach is said, never nan" '
b = [l for l in txt.splitlines() if l.startswith("band")][0]
assert "nan" not in b and "never reaches 1.9" in b, b'
run_fs psd presets/kroeger-ch7.yaml --channel F --json -
check "psd --json: the unit of F is lbf^2/Hz" '
assert d["unit"] == "lbf^2/Hz" and d["rms_unit"] == "lbf", d["unit"]'
run_fs fit tests/data/fourier/wes_test_points.csv --terms 100
if [ "$rc" -eq 2 ] && grep -q -- "--terms 100: above 35, half the 71 points" "$TMP/err"; then
	pass "fit --terms 100 on 71 points is refused above the limit of 35 (the 1965 program: 52 for 100)"
else
	flunk "fit --terms 100 on 71 points is refused above the limit of 35 (the 1965 program: 52 for 100)" "exit $rc" "$(cat "$TMP/err")"
fi
run_fs fit tests/data/fourier/wes_test_points.csv --terms 100 --allow-aliasing --json -
check "fit --allow-aliasing goes on with a warning" '
assert len(d["terms"]) == 100'
run_fs tune presets/kroeger-ch7.yaml --vary reference.e --objective drift_amplitude \
	--bounds reference.e=0.9:0.95 --set run.duration=0.2 --max-evals 20 --json -
check "tune: an optimum on its bound is reported at bound" '
assert d["at_bound"] is True and d["at_bound_vars"] == ["reference.e"], d.get("at_bound")
assert abs(d["optimum"]["reference.e"] - 0.95) < 1e-9'
run_fs sweep presets/kroeger-ch7.yaml --param reference.q=0:1:3 --metric x0_pp
if [ "$rc" -eq 2 ] && grep -q -- "--param reference.q: unknown field" "$TMP/err" && ! grep -q -- "--set" "$TMP/err"; then
	pass "sweep: a bad --param path names --param, not --set"
else
	flunk "sweep: a bad --param path names --param, not --set" "exit $rc" "$(cat "$TMP/err")"
fi

finish
