#!/usr/bin/env bash
# test_fidelity.sh - `flightstand fidelity` and reference.compensation end to
# end: the JSON schema of docs/fidelity.md, the stand and flight peak interface
# forces of the 0.010 s ramp that `run` reports (docs/fidelity.md quotes 3141 and
# about 2858 lbf), the compensation through run, sweep and tune, and bad
# input refused with exit 2 naming file:line:col and the field.
#
# usage: tests/cli/test_fidelity.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" fidelity "$@"
# check NAME PYTHON-EXPR-ON-d FILE: the JSON in FILE satisfies the expression
check() {
	if python3 -c "import json,sys; d=json.load(open('$3')); sys.exit(0 if ($2) else 1)"; then
		pass "$1"
	else
		flunk "$1" "$(head -c 600 "$3")"
	fi
}

P=presets/kroeger-ch7-ramp010.yaml

# --- schema ------------------------------------------------------------------
run_fs fidelity $P --json "$TMP/fid.json"
if [ "$rc" -eq 0 ]; then pass "fidelity: exit 0"; else flunk "fidelity: exit 0" "exit $rc: $(cat "$TMP/err")"; fi
check "fidelity --json: channels carry name, stand_peak, flight_peak, ratio_peak, ratio_rms, nrmse, lag_s" \
	"[c['name'] for c in d['channels']] == ['F_interface','x0','xdd_m','xdd_M1','xdd_M2','xdd_M3','xdd_M4','xdd_M5'] and all(set(['name','stand_peak','flight_peak','ratio_peak','ratio_rms','nrmse','lag_s']) <= set(c) for c in d['channels'])" \
	"$TMP/fid.json"
check "fidelity --json: five modes with freq_flight_hz, freq_stand_hz, zeta_flight, zeta_stand, amplitude_ratio" \
	"len(d['modes']) == 5 and all(set(['freq_flight_hz','freq_stand_hz','zeta_flight','zeta_stand','amplitude_ratio']) <= set(m) for m in d['modes']) and all(d['modes'][i]['freq_flight_hz'] < d['modes'][i+1]['freq_flight_hz'] for i in range(4))" \
	"$TMP/fid.json"
check "fidelity --json: predicted ratio 1 + e M_m/M_v = 1.0998 (e = 0.998, M_m/M_v = 0.1)" \
	"abs(d['predicted_ratio'] - 1.0998) < 1e-9 and d['compensation'] == 'none'" "$TMP/fid.json"
if grep -q "predicted ratio .* = 1.09980 at ignition" "$TMP/out"; then
	pass "fidelity: the text report shows the prediction"
else
	flunk "fidelity: the text report shows the prediction" "$(head -5 "$TMP/out")"
fi

# --- the interface force is run's F of both modes (docs/fidelity.md: 3141, ~2858 lbf) ----
"$FS" run $P --json "$TMP/st.json" >/dev/null
"$FS" run $P --mode flight --json "$TMP/fl.json" >/dev/null
if python3 - "$TMP/fid.json" "$TMP/st.json" "$TMP/fl.json" <<'PY'
import json, sys
f, s, l = (json.load(open(p)) for p in sys.argv[1:])
c = f['channels'][0]
ok = abs(c['stand_peak'] - s['F_max']) < 1e-6 * s['F_max'] and \
     abs(c['flight_peak'] - l['F_max']) < 1e-6 * l['F_max'] and \
     round(s['F_max']) == 3141 and abs(l['F_max'] - 2858) < 1
sys.exit(0 if ok else 1)
PY
then pass "fidelity: F_interface peaks are run's F_max on the stand (3141) and in flight (2858)"
else flunk "fidelity: F_interface peaks are run's F_max on the stand (3141) and in flight (2858)"; fi

# --- compensated ----------------------------------------------------------------
run_fs fidelity $P --set reference.compensation=dalembert --json -
echo "$(cat "$TMP/out")" >"$TMP/comp.json"
check "fidelity dalembert: every channel's peak-to-peak within 1 % of flight, NRMSE of F_interface <= 1 %" \
	"d['compensation'] == 'dalembert' and all(abs(c['stand_pp']/c['flight_pp'] - 1) < 0.01 for c in d['channels']) and d['channels'][0]['nrmse'] <= 0.01" \
	"$TMP/comp.json"
run_fs run $P --set reference.compensation=dalembert --csv "$TMP/comp.csv" --json "$TMP/comprun.json"
if head -1 "$TMP/comp.csv" | tr ',' '\n' | grep -qx F_rb &&
	python3 - "$TMP/comprun.json" "$TMP/fl.json" <<'PY'
import json, sys
s, l = (json.load(open(p)) for p in sys.argv[1:])
# the strut carries the flight interface force plus the motor's rigid-body
# load M_m T / (M_v + M_m) = 0.518 * 2800 / 5.698
sys.exit(0 if abs(s['F_max'] - (l['F_max'] + 0.518 * 2800 / 5.698)) < 0.005 * l['F_max'] else 1)
PY
then pass "run dalembert: CSV has F_rb; F_max = flight F_max + M_m T/(M_v + M_m)"
else flunk "run dalembert: CSV has F_rb; F_max = flight F_max + M_m T/(M_v + M_m)" "$(head -c 300 "$TMP/comprun.json")"; fi

# sweep and tune run the compensated stand (their points are run's)
run_fs sweep $P --set reference.compensation=dalembert --param reference.e=0.998,1.0 \
	--metric F_max --json "$TMP/sweep.json"
if [ "$rc" -eq 0 ] && python3 - "$TMP/sweep.json" "$TMP/comprun.json" <<'PY'
import json, sys
w, s = (json.load(open(p)) for p in sys.argv[1:])
sys.exit(0 if abs(w['points'][0]['metrics']['F_max'] - s['F_max']) < 1e-9 * s['F_max'] else 1)
PY
then pass "sweep: --set reference.compensation=dalembert gives run's compensated F_max"
else flunk "sweep: --set reference.compensation=dalembert gives run's compensated F_max" "$(cat "$TMP/err")"; fi
run_fs tune $P --set reference.compensation=dalembert --set run.duration=1 --set run.output_rate=2000 \
	--vary reference.e --objective drift_amplitude --bounds reference.e=0.99:1.01 --json "$TMP/tune.json"
check "tune: the compensated stand tunes e (exit 0, e inside its bounds)" \
	"0.99 <= d['optimum']['reference.e'] <= 1.01 and d['evaluations'] > 1" "$TMP/tune.json"
[ "$rc" -eq 0 ] || flunk "tune: exit 0 with the compensation" "exit $rc: $(cat "$TMP/err")"

# --- bad input ------------------------------------------------------------------
cat >"$TMP/bad.yaml" <<YAML
model: $ROOT/models/kroeger-ch7.yaml
thrust: {shape: trapezoid, peak: 2800, rise: 0.010, fall: 0.010, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
reference:
  e: 0.998
  compensation: dalember
YAML
run_fs fidelity "$TMP/bad.yaml"
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] &&
	grep -qF "$TMP/bad.yaml:6:17" "$TMP/err" && grep -q "reference.compensation" "$TMP/err" &&
	grep -q "none, dalembert\|none dalembert" "$TMP/err"; then
	pass "fidelity: a misspelt compensation exits 2 naming file:line:col, the field and the choices"
else
	flunk "fidelity: a misspelt compensation exits 2 naming file:line:col, the field and the choices" "exit $rc" "$(cat "$TMP/err")"
fi
run_fs fidelity $P --set reference.compensation=bogus
if [ "$rc" -eq 2 ] && grep -q "reference.compensation" "$TMP/err"; then pass "fidelity: --set reference.compensation=bogus exits 2"
else flunk "fidelity: --set reference.compensation=bogus exits 2" "exit $rc: $(cat "$TMP/err")"; fi
run_fs fidelity
if [ "$rc" -eq 2 ] && grep -q "missing PRESET" "$TMP/err"; then pass "fidelity: no PRESET exits 2"
else flunk "fidelity: no PRESET exits 2" "exit $rc: $(cat "$TMP/err")"; fi
run_fs fidelity $P --frobnicate 1
if [ "$rc" -eq 2 ] && grep -q "frobnicate" "$TMP/err"; then pass "fidelity: an unknown option exits 2 naming it"
else flunk "fidelity: an unknown option exits 2 naming it" "exit $rc: $(cat "$TMP/err")"; fi
run_fs fidelity $P --json /nonexistent-dir/x.json
if [ "$rc" -eq 3 ]; then pass "fidelity: an unwritable --json exits 3"
else flunk "fidelity: an unwritable --json exits 3" "exit $rc"; fi

finish
