#!/usr/bin/env bash
# test_cli.sh - end-to-end tests of the flightstand binary: exit codes, one-line
# error messages naming file and field, the JSON summary, check PASS/FAIL, CSV
# output and the stabilizer design.
#
# usage: tests/cli/test_cli.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" cli "$@"

# bad_input NAME FIXTURE NEEDLE...: `run FIXTURE` exits 2 with one stderr
# line that names the fixture file and contains every needle.
bad_input() {
	local name=$1 file=$2
	shift 2
	run_fs run "$file"
	local lines why=""
	lines=$(wc -l <"$TMP/err")
	[ "$rc" -eq 2 ] || why="exit $rc, expected 2"
	[ -z "$why" ] && [ "$lines" -ne 1 ] && why="stderr has $lines lines, expected 1"
	[ -z "$why" ] && ! grep -qF -- "$file:" "$TMP/err" && why="stderr does not name $file"
	for needle in "$@"; do
		[ -z "$why" ] && ! grep -qF -- "$needle" "$TMP/err" && why="stderr lacks '$needle'"
	done
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why" "stderr: $(head -c 400 "$TMP/err")"; fi
}

P=tests/preset
bad_input "run: unknown thrust key exits 2 naming file:line:col and thrust.peek" \
	$P/unknown-key-thrust.yaml "$P/unknown-key-thrust.yaml:6:3:" "thrust.peek" "unknown key"
bad_input "run: link to unknown mass exits 2 naming the link and 'M9'" \
	$P/link-unknown-mass.yaml "vehicle.links[0].b" "unknown mass 'M9'"
bad_input "run: infinite mass exits 2 naming vehicle.masses[1].m" \
	$P/mass-inf.yaml "$P/mass-inf.yaml:6:23:" "vehicle.masses[1].m"
bad_input "run: unknown thrust shape exits 2 naming thrust.shape" \
	$P/unknown-shape.yaml "$P/unknown-shape.yaml:4:10:" "thrust.shape" "square"
bad_input "run: string run.duration exits 2 naming run.duration" \
	$P/wrong-type-duration.yaml "run.duration" "fast"
bad_input "run: stabilizer on unknown mass exits 2 naming stabilizer.attach" \
	$P/stabilizer-unknown-mass.yaml "stabilizer.attach" "M9"
bad_input "run: missing thrust section exits 2 naming 'thrust'" \
	$P/missing-thrust.yaml "missing field 'thrust'"
bad_input "run: YAML syntax error exits 2 on one line" \
	$P/syntax-error.yaml "YAML syntax error"
bad_input "run: empty file exits 2 naming the file" \
	$P/empty.yaml "empty"

# --- run --json - --------------------------------------------------------------
run_fs run presets/kroeger-ch7.yaml --json -
if [ "$rc" -ne 0 ]; then
	flunk "run kroeger-ch7 --json - exits 0" "exit $rc" "$(head -c 400 "$TMP/err")"
else
	pass "run kroeger-ch7 --json - exits 0"
	if why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
keys = "x0_pp x0_max_abs x0_final F_max T_ind_err_max T_ind_err_rel xm_pp duration samples".split()
d["wall_ms"] = d["timing"]["wall_ms"]; keys.append("wall_ms")
missing = [k for k in keys if k not in d]
if missing: sys.exit("missing keys: %s" % missing)
bad = [k for k in keys if not isinstance(d[k], (int, float)) or isinstance(d[k], bool)]
if bad: sys.exit("not numbers: %s" % bad)
if d["samples"] != 30001: sys.exit("samples = %r, expected 30001" % d["samples"])
if abs(d["duration"] - 3.0) > 1e-9: sys.exit("duration = %r" % d["duration"])
if not 0 < d["x0_pp"] <= 0.04: sys.exit("x0_pp = %r not in (0, 0.04]" % d["x0_pp"])
' "$TMP/out" 2>&1); then
		pass "run --json - is JSON with every summary key as a number"
	else
		flunk "run --json - is JSON with every summary key as a number" "$why"
	fi
fi

# --- check ---------------------------------------------------------------------
run_fs check presets/kroeger-ch7.yaml
if [ "$rc" -eq 0 ] && grep -q "PASS" "$TMP/out" && ! grep -q "FAIL" "$TMP/out"; then
	pass "check kroeger-ch7 exits 0 and prints PASS"
else
	flunk "check kroeger-ch7 exits 0 and prints PASS" "exit $rc" "$(head -c 400 "$TMP/out" "$TMP/err")"
fi

run_fs check presets/kroeger-ch7.yaml --set run.duration=0.002 --set thrust.peak=1e6
if [ "$rc" -eq 1 ] && grep -q "FAIL" "$TMP/out"; then
	pass "check with thrust.peak=1e6 exits 1 and prints FAIL (x0_pp > 0.04)"
else
	flunk "check with thrust.peak=1e6 exits 1 and prints FAIL (x0_pp > 0.04)" "exit $rc" \
		"$(head -c 400 "$TMP/out" "$TMP/err")"
fi

run_fs check presets/kroeger-ch7.yaml --set run.duration=0.002 --set thrust.peak=1e6 --json -
if [ "$rc" -eq 1 ] && python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
assert d["passed"] is False and d["checks"][0]["passed"] is False
assert d["checks"][0]["metric"] == "x0_pp" and d["checks"][0]["value"] > 0.04
' "$TMP/out" 2>/dev/null; then
	pass "check --json - reports the failed x0_pp check"
else
	flunk "check --json - reports the failed x0_pp check" "exit $rc" "$(head -c 400 "$TMP/out" "$TMP/err")"
fi

# --- bad overrides and arguments -----------------------------------------------
expect_exit2() { # NAME NEEDLE ARGS...
	local name=$1 needle=$2
	shift 2
	run_fs "$@"
	local lines
	lines=$(wc -l <"$TMP/err")
	if [ "$rc" -eq 2 ] && [ "$lines" -ge 1 ] && grep -qF -- "$needle" "$TMP/err"; then
		pass "$name"
	else
		flunk "$name" "exit $rc, stderr lines $lines" "stderr: $(head -c 400 "$TMP/err")"
	fi
}
expect_exit2 "run --set bogus.path=1 exits 2 naming the path" "bogus.path" \
	run presets/kroeger-ch7.yaml --set bogus.path=1
expect_exit2 "run --set reference.e=abc exits 2 naming reference.e" "reference.e" \
	run presets/kroeger-ch7.yaml --set reference.e=abc
expect_exit2 "run --set without '=' exits 2" "PATH=VALUE" \
	run presets/kroeger-ch7.yaml --set reference.e
expect_exit2 "run --set vehicle.masses.M9.m exits 2 naming M9" "M9" \
	run presets/kroeger-ch7.yaml --set vehicle.masses.M9.m=2
expect_exit2 "run --mode orbit exits 2" "--mode" \
	run presets/kroeger-ch7.yaml --mode orbit
expect_exit2 "run of a missing preset file exits 2 naming it" "no-such-preset.yaml" \
	run $P/no-such-preset.yaml
expect_exit2 "run without a preset exits 2" "PRESET" run
expect_exit2 "unknown command exits 2" "frobnicate" frobnicate

# --- --csv ---------------------------------------------------------------------
run_fs run presets/kroeger-ch7.yaml --set run.duration=0.05 --csv "$TMP/run.csv"
if [ "$rc" -ne 0 ] || [ ! -s "$TMP/run.csv" ]; then
	flunk "run --csv FILE writes a CSV" "exit $rc" "$(head -c 400 "$TMP/err")"
else
	pass "run --csv FILE writes a CSV"
	if why=$(python3 -c '
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
head, data = rows[0], rows[1:]
want = "t,T,F,T_ind,x0,x_m,xdd_m".split(",")
if head[:len(want)] != want: sys.exit("header %s does not start with %s" % (head, want))
n = int(round(0.05 * 10000)) + 1
if len(data) != n: sys.exit("%d data rows, expected %d" % (len(data), n))
if any(len(r) != len(head) for r in data): sys.exit("ragged rows")
t = [float(r[0]) for r in data]
if t[0] != 0 or abs(t[-1] - 0.05) > 1e-9: sys.exit("t runs %g..%g" % (t[0], t[-1]))
if any(b <= a for a, b in zip(t, t[1:])): sys.exit("t not increasing")
' "$TMP/run.csv" 2>&1); then
		pass "CSV header starts t,T,F,T_ind,x0,x_m,xdd_m with duration*rate+1 rows"
	else
		flunk "CSV header starts t,T,F,T_ind,x0,x_m,xdd_m with duration*rate+1 rows" "$why"
	fi
fi

# --- stabilizer ----------------------------------------------------------------
run_fs stabilizer --omega 20 --mvm 5.698 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
def near(k, v, tol):
    if abs(d[k] - v) > tol: sys.exit("%s = %r, expected %r" % (k, d[k], v))
near("u_over_a", 0.21074, 5e-5)
near("b2_over_a2", 0.36625, 5e-5)
near("omega", 20, 0); near("mvm", 5.698, 0)
r = d["roots"]
if not (isinstance(r, list) and len(r) == 4): sys.exit("roots is not a list of 4")
for x in r:
    if set(x) != {"re", "im"} or not all(isinstance(x[k], (int, float)) for k in x):
        sys.exit("root %r is not {re, im}" % x)
' "$TMP/out" 2>&1); then
	pass "stabilizer --omega 20 --mvm 5.698 --json - gives u/a 0.21074, b2/a2 0.36625, 4 roots"
else
	flunk "stabilizer --omega 20 --mvm 5.698 --json - gives u/a 0.21074, b2/a2 0.36625, 4 roots" \
		"exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "stabilizer --omega abc exits 2" "--omega" stabilizer --omega abc

# --- modes ---------------------------------------------------------------------
run_fs modes "$ROOT/presets/kroeger-ch7.yaml" --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
m = d["modes"]
for x in m:
    if not {"freq_hz", "zeta", "re", "im", "kind"} <= set(x): sys.exit("mode %r lacks a key" % x)
rigid = sum(x["multiplicity"] for x in d["stand_no_stabilizer"] if x["kind"] == "rigid")
if rigid != 2: sys.exit("stand without stabilizer: %d rigid roots, want 2" % rigid)
osc = [x for x in m if "stabilizer_shift_hz" in x]
if len(osc) != 5: sys.exit("%d vehicle modes with a shift, want 5" % len(osc))
worst = max(abs(x["stabilizer_shift_hz"]) / x["freq_hz"] for x in osc)
if worst > 0.005: sys.exit("stabilizer shifts a vehicle mode by %.3g of its frequency" % worst)
' "$TMP/out" 2>&1); then
	pass "modes --json - lists modes, 2 rigid without stabilizer, vehicle modes shift < 0.5 %"
else
	flunk "modes --json - lists modes, 2 rigid without stabilizer, vehicle modes shift < 0.5 %" \
		"exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "modes without a preset exits 2" "PRESET" modes

# --- routh ----------------------------------------------------------------------
run_fs routh --poly "1 2 2 4 11 10" --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("rows", "first_column", "sign_changes", "rhp", "imag_axis", "special_cases", "roots", "consistent"):
    if k not in d: sys.exit("no key " + k)
if d["rhp"] != 2 or not d["consistent"]: sys.exit("rhp %r consistent %r" % (d["rhp"], d["consistent"]))
if [c["kind"] for c in d["special_cases"]] != ["epsilon"]: sys.exit("special cases %r" % d["special_cases"])
' "$TMP/out" 2>&1); then
	pass "routh --poly s5+2s4+2s3+4s2+11s+10 --json - has 2 RHP roots and an epsilon row"
else
	flunk "routh --poly s5+2s4+2s3+4s2+11s+10 --json - has 2 RHP roots and an epsilon row" \
		"exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
run_fs routh --appb --sk-range 0.98:1.04:7 --sc-range 1.0:1.1:11 --csv -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
if len(rows) != 77: sys.exit("%d rows, want 77" % len(rows))
for r in rows:
    sk, st = float(r["sk"]), r["stable"] == "1"
    if sk <= 1.0 and st: sys.exit("stable at S_k = %s: eq. 6.22 says S_k > 1 is necessary" % sk)
if not any(r["stable"] == "1" for r in rows): sys.exit("no stable point")
' "$TMP/out" 2>&1); then
	pass "routh --appb stability map: no stable point with S_k <= 1 (eq. 6.22)"
else
	flunk "routh --appb stability map: no stable point with S_k <= 1 (eq. 6.22)" \
		"exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "routh --poly with a word exits 2" "--poly" routh --poly "1 x 2"

# --- sweep and tune -----------------------------------------------------------
run_fs sweep "$ROOT/presets/kroeger-ch7-step.yaml" --param reference.e=0.99:1.01:5 --param stabilizer.omega=15,25 --metric x0_final,stable --set run.duration=1 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
p = d["points"]
if len(p) != 10: sys.exit("%d points, want 10" % len(p))
if [x["params"]["stabilizer.omega"] for x in p[:2]] != [15, 25]: sys.exit("grid order: second axis must vary fastest")
if set(p[0]["metrics"]) != {"x0_final", "stable"}: sys.exit("metrics %r" % p[0]["metrics"])
' "$TMP/out" 2>&1); then
	pass "sweep 5 x 2 grid --json - has 10 points in grid order"
else
	flunk "sweep 5 x 2 grid --json - has 10 points in grid order" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
run_fs sweep "$ROOT/presets/kroeger-ch7-step.yaml" --param reference.e=0.99:1.01:3 --metric x0_final --set run.duration=0.5 --csv -
if [ "$rc" -eq 0 ] && [ "$(head -1 "$TMP/out")" = "reference.e,x0_final" ] && [ "$(wc -l < "$TMP/out")" -eq 4 ]; then
	pass "sweep --csv - has a parameter column, a metric column and 3 rows"
else
	flunk "sweep --csv - has a parameter column, a metric column and 3 rows" "exit $rc" "$(head -c 300 "$TMP/out")"
fi
expect_exit2 "sweep with an unknown metric exits 2" "x0_peak" sweep "$ROOT/presets/kroeger-ch7-step.yaml" --param reference.e=1:2:3 --metric x0_peak
cp "$ROOT/presets/kroeger-ch7-step.yaml" "$TMP/tune.yaml"
sed -i "s|\.\./models|$ROOT/models|" "$TMP/tune.yaml"
run_fs tune "$TMP/tune.yaml" --vary reference.e --objective x0_final_abs --bounds reference.e=0.99:1.02 --set run.duration=1 --write "$TMP/tuned.yaml" --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
e = d["optimum"]["reference.e"]
if not 1.0 < e < 1.01: sys.exit("optimum e %r" % e)
if d["evaluations"] != len(d["history"]) or d["evaluations"] > 60: sys.exit("evaluations %r" % d["evaluations"])
' "$TMP/out" 2>&1) && grep -q "e: 1.00" "$TMP/tuned.yaml"; then
	pass "tune e for x0_final_abs: optimum in (1, 1.01), history, --write saves it"
else
	flunk "tune e for x0_final_abs: optimum in (1, 1.01), history, --write saves it" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "tune without --bounds exits 2" "--bounds" tune "$TMP/tune.yaml" --vary reference.e --objective x0_pp

# --- stabilizer schemes (Tables C-1 to C-4) --------------------------------------
run_fs stabilizer --scheme 6.37 --sk 1.5 --zeta 1 --beta 1:1:1 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
p = d["points"][0]
if abs(p["real"] - 0.88235) > 5e-6 or abs(p["imag"] - 0.47059) > 5e-6: sys.exit("got %r" % p)
' "$TMP/out" 2>&1); then
	pass "stabilizer --scheme 6.37 at S_k 1.5, zeta 1, beta 1 gives 0.88235, 0.47059 (Table C-1)"
else
	flunk "stabilizer --scheme 6.37 at S_k 1.5, zeta 1, beta 1 gives 0.88235, 0.47059 (Table C-1)" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "stabilizer --scheme 6.99 exits 2" "--scheme" stabilizer --scheme 6.99 --sk 1.5 --zeta 1

# --- fit (seed 002 Appendix A) and psd -------------------------------------------
run_fs fit "$ROOT/tests/data/fourier/wes_test_points.csv" --terms 25 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
if abs(d["a0"] - (-0.7642855)) > 1e-5: sys.exit("a0 %r" % d["a0"])
if len(d["terms"]) != 25 or abs(d["terms"][0]["c"] - 2.639392) > 1e-5: sys.exit("c1 %r" % d["terms"][0])
if len(d["points"]) != 71: sys.exit("%d points" % len(d["points"]))
' "$TMP/out" 2>&1); then
	pass "fit of the 1965 test listing: a0 -0.7642855, c1 2.639392, 71 points"
else
	flunk "fit of the 1965 test listing: a0 -0.7642855, c1 2.639392, 71 points" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "fit of a file with a duplicate x exits 2" "duplicate" fit "$ROOT/tests/data/fourier/bad_duplicate.csv" --terms 5
run_fs psd "$ROOT/presets/kroeger-ch7.yaml" --channel xdd_m --set run.duration=1 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
f = d["peaks"][0]["freq_hz"]
if not 40 < f < 60: sys.exit("largest peak at %r Hz, want the 49 Hz first vehicle mode" % f)
if d["unit"] != "g^2/Hz": sys.exit("unit %r" % d["unit"])
' "$TMP/out" 2>&1); then
	pass "psd of the motor acceleration peaks at the 49 Hz vehicle mode, in g^2/Hz"
else
	flunk "psd of the motor acceleration peaks at the 49 Hz vehicle mode, in g^2/Hz" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
run_fs thrust "$ROOT/tests/data/lint/many-problems.eng" --check
if [ "$rc" -eq 1 ] && grep -Eq "many-problems.eng:7:([0-9]+:)? error: propellant_mass" "$TMP/out"; then
	pass "thrust --check lists the problems with file:line and exits 1"
else
	flunk "thrust --check lists the problems with file:line and exits 1" "exit $rc" "$(head -c 400 "$TMP/out")"
fi

# --- tsti (Chapter X) -------------------------------------------------------------
run_fs tsti "$ROOT/presets/kroeger-ch7.yaml" --fn 1:10000:50 --log --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, math, sys
d = json.load(open(sys.argv[1]))
p = d["points"]
for x in p:
    s = math.pi * x["fn_hz"] * 0.001   # w tau / 2 with tau = 0.001 s
    want = 1 + abs(math.sin(s) / s)    # eq. 10.7, the ramp of the rise
    if abs(x["tsti"] - want) > 1e-6: sys.exit("fn %g: %r, eq. 10.7 gives %r" % (x["fn_hz"], x["tsti"], want))
' "$TMP/out" 2>&1); then
	pass "tsti of the Figure 7-15 trapezoid equals eq. 10.7 for its 1 ms ramp"
else
	flunk "tsti of the Figure 7-15 trapezoid equals eq. 10.7 for its 1 ms ramp" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "tsti with a bad --zeta exits 2" "--zeta" tsti "$ROOT/presets/kroeger-ch7.yaml" --zeta -1

# --- margins, nichols, rlocus -------------------------------------------------------
run_fs margins --num "25" --den "1 10 10 10" --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("gain_margins", "phase_margins", "gm_db", "pm_deg", "delay_margin", "closed_loop_stable"):
    if k not in d: sys.exit("no key " + k)
g, p = d["gain_margins"][0], d["phase_margins"][0]
if abs(g["ratio"] - 3.6) > 1e-6 or abs(g["freq"] - 3.16228) > 1e-4: sys.exit("gm %r" % g)
if abs(p["deg"] - 29.1104) > 1e-3 or abs(d["delay_margin"] - 0.2847) > 1e-3: sys.exit("pm %r dm %r" % (p, d["delay_margin"]))
if d["closed_loop_stable"] is not True: sys.exit("not stable")
' "$TMP/out" 2>&1); then
	pass "margins of 25/(s^3+10s^2+10s+10): GM 3.6, PM 29.11 deg, delay margin 0.2847 s (MATLAB allmargin)"
else
	flunk "margins of 25/(s^3+10s^2+10s+10): GM 3.6, PM 29.11 deg, delay margin 0.2847 s (MATLAB allmargin)" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
run_fs nichols --num 24 --den "1 6 11 6" --points 50 --csv -
if [ "$rc" -eq 0 ] && [ "$(head -1 "$TMP/out")" = "w_rad_s,gain_db,phase_deg" ] && [ "$(wc -l < "$TMP/out")" -eq 51 ]; then
	pass "nichols --csv - writes w, gain dB and phase for every point"
else
	flunk "nichols --csv - writes w, gain dB and phase for every point" "exit $rc" "$(head -c 300 "$TMP/out")"
fi
run_fs rlocus --num 24 --den "1 6 11 6" --ts 0.3 --zoh --gains 0.1:10:100 --json -
if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
c = d["crossings"]
if d["plane"] != "z" or len(c) != 1 or abs(c[0]["gain"] - 1.41205) > 1e-4: sys.exit("crossings %r" % c)
' "$TMP/out" 2>&1); then
	pass "rlocus of the sampled Octave loop crosses at the gain margin 1.412"
else
	flunk "rlocus of the sampled Octave loop crosses at the gain margin 1.412" "exit $rc ${why:-}" "$(head -c 400 "$TMP/err")"
fi
expect_exit2 "margins with both --num and --zpk exits 2" "give one of" margins --num 1 --den "1 1" --zpk ";-1;1"

# A diverging run (Chapter VIII's servo loop, eq. 8.2: the preset's own
# second-order actuator at 100 Hz, zeta 0.7) is reported: "UNSTABLE" with
# the growth rate and when x0 left its bounds, no figures, exit 1; check
# and --json the same.
SERVO="--set actuator.kind=second_order --set actuator.bandwidth=100 --set actuator.zeta=0.7"
run_fs run presets/kroeger-ch7.yaml $SERVO
if [ "$rc" -eq 1 ] && grep -q "UNSTABLE: x0 grows as e^(118.1 t)" "$TMP/out" &&
   grep -q "left its bound of 0.25 in (live.stroke) at t = 0.04" "$TMP/out" &&
   ! grep -q "e+1[0-9][0-9]" "$TMP/out" && ! grep -q "peak to peak" "$TMP/out"; then
	pass "run: the 100 Hz servo run diverges and says so (exit 1, no figures)"
else
	flunk "run: the 100 Hz servo run diverges and says so" "exit $rc" "$(head -c 600 "$TMP/out")"
fi
run_fs check presets/kroeger-ch7.yaml $SERVO --json -
if [ "$rc" -eq 1 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
if not d.get("unstable") or abs(d["growth_per_s"] - 118.1) > 0.5 or "x0_pp" in d or "checks" in d: sys.exit("%r" % d)
' "$TMP/out" 2>&1); then
	pass "check --json: the diverging run is unstable, its growth rate 118.1 /s, no metrics"
else
	flunk "check --json: the diverging run" "exit $rc ${why:-}"
fi

# margins --live: the held computer's sampled loop (docs/live.md): its
# critical period from the eigenvalues, 63.57 us with no delay, 69.38 us
# with one period (worst over the burn)
for d in 0:6.3569e-05 1:6.9382e-05; do
	run_fs margins presets/kroeger-ch7.yaml --live --set live.computer=held --set live.delay_samples=${d%%:*} --critical 1e-5:1e-3 --json -
	if [ "$rc" -eq 0 ] && why=$(python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
if abs(d["critical_ts"] / float(sys.argv[2]) - 1) > 1e-3 or not d["stable"] or d["computer"] != "held": sys.exit("%r" % d)
' "$TMP/out" "${d#*:}" 2>&1); then
		pass "margins --live --critical: held, delay ${d%%:*}: T_c ${d#*:} s"
	else
		flunk "margins --live --critical: held, delay ${d%%:*}" "exit $rc ${why:-}" "$(head -c 300 "$TMP/err")"
	fi
done
run_fs margins presets/kroeger-ch7.yaml --live --set live.computer=held --set live.rate=12000
if [ "$rc" -eq 1 ] && grep -q "unstable: spectral radius 1.0000" "$TMP/out" && grep -q "use live.computer: model" "$TMP/out"; then
	pass "margins --live: the held computer at 12 kHz is unstable; the remedy named is the model computer (exit 1)"
else
	flunk "margins --live at 12 kHz" "exit $rc" "$(head -c 400 "$TMP/out")"
fi

finish
