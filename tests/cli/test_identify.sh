#!/usr/bin/env bash
# test_identify.sh - `flightstand identify` from the command line
# (docs/live.md, "Identifying the rig"): on the sim rig whose strut K_om
# and Chapter VIII servo (100 Hz, zeta 0.7, eq. 8.2) are 10 % off the
# preset's and whose delay is one sample (--rig-set), it prints each
# estimate with its interval and writes them into the preset through the
# safe write; a firing of Figure 7-15 with the written preset against the
# same rig meets the continuous ideal stand; bad input exits 2; a tripped
# interlock exits 4 and writes nothing.
#
# usage: tests/cli/test_identify.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" identify "$@"

P="$TMP/servo.yaml"
sed "s|^model: ../models/|model: $ROOT/models/|" presets/kroeger-ch7.yaml >"$P"
printf 'actuator: {kind: second_order, bandwidth: 100, zeta: 0.7}\nlive: {rate_limit: 15}\n' >>"$P"
RIG=(--rig-set strut.k=776470.588 --rig-set actuator.bandwidth=110
     --rig-set actuator.zeta=0.77 --rig-set live.delay_samples=1)

run_fs identify "$P" --backend sim --rate 20000 "${RIG[@]}" --json "$TMP/id.json"
if [ "$rc" -eq 0 ] && grep -q "K_om .* +- .*lbf/in (95 %)" "$TMP/out" &&
   grep -q "wrote live.kom, actuator.bandwidth, actuator.zeta, live.delay_samples" "$TMP/out" &&
   python3 - "$TMP/id.json" "$P" <<'PY'
import json, sys, re
d = json.load(open(sys.argv[1]))
assert abs(d["kom"] / 776470.588 - 1) < 5e-3, d["kom"]
assert abs(d["bandwidth_hz"] / 110 - 1) < 1e-2, d["bandwidth_hz"]
assert abs(d["zeta"] / 0.77 - 1) < 1e-2, d["zeta"]
assert d["delay_samples"] == 1
assert d["kom_ci95"] > 0 and d["zeta_ci95"] > 0
text = open(sys.argv[2]).read()
assert re.search(r"bandwidth: 1(09\.9|10\.0)", text), text
assert re.search(r"delay_samples: 1\b", text), text
PY
then
	pass "identify: K_om, omega_n, zeta and the delay of a rig 10 % off, written into the preset"
else
	flunk "identify: K_om, omega_n, zeta and the delay of a rig 10 % off" "exit $rc" \
		"$(cat "$TMP/out")" "$(cat "$TMP/err")"
fi

# the firing with what identify wrote, against the same rig: x0 p-p of
# that rig's continuous ideal stand (0.0394557 in) within 0.5 %
run_fs live "$P" --backend sim --rate 20000 --free-run --set live.adc_bits=0 "${RIG[@]}" --json "$TMP/live.json"
if [ "$rc" -eq 0 ] && python3 - "$TMP/live.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["state"] == "done" and not d["trips"], d
assert abs(d["x0_pp"] / 0.0394557 - 1) < 5e-3, d["x0_pp"]
PY
then
	pass "live with the identified values: x0 p-p of the rig's continuous ideal stand within 0.5 %"
else
	flunk "live with the identified values" "exit $rc" "$(cat "$TMP/out")" "$(cat "$TMP/err")"
fi

# a limit the chirp passes: exit 4, the preset untouched
cp "$P" "$TMP/before.yaml"
run_fs identify "$P" --backend sim --set live.force_limit=1 "${RIG[@]}"
if [ "$rc" -eq 4 ] && grep -q "tripped" "$TMP/err" && cmp -s "$P" "$TMP/before.yaml"; then
	pass "identify: a tripped interlock exits 4 and writes nothing"
else
	flunk "identify: a tripped interlock exits 4 and writes nothing" "exit $rc" "$(cat "$TMP/err")"
fi

# bad input: exit 2, one line naming what is wrong
run_fs identify "$P" --backend sim --rig-set strut.nope=1 --dry-run
r1=$rc; e1=$(head -1 "$TMP/err")
run_fs identify "$P" --backend replay:"$P"
r2=$rc
run_fs live "$P" --backend udp:127.0.0.1:9 --rig-set strut.k=1
r3=$rc; e3=$(head -1 "$TMP/err")
if [ "$r1" -eq 2 ] && [[ "$e1" == *"strut.nope"* ]] && [ "$r2" -eq 2 ] && [ "$r3" -eq 2 ] &&
   [[ "$e3" == *"--rig-set: only with --backend sim"* ]]; then
	pass "bad --rig-set and backends exit 2 naming them"
else
	flunk "bad --rig-set and backends exit 2" "$r1 $e1" "$r2" "$r3 $e3"
fi

finish
