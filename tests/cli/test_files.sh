#!/usr/bin/env bash
# test_files.sh - presets written by flightstand run from where they land
# and never lose the file they replace: tune --write into another
# directory rewrites the relative model: path, a second write keeps the
# first as NAME.yaml~, and check refuses a vehicle split in two unless the
# preset says it is meant (intended: {split: true}).
#
# usage: tests/cli/test_files.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" files "$@"

P=presets/kroeger-ch7.yaml
TUNE=(tune $P --vary reference.e --objective x0_pp --bounds reference.e=0.99:1.01
	--max-evals 4)

# --- tune --write into another directory ----------------------------------
mkdir -p "$TMP/elsewhere/deeper"
run_fs "${TUNE[@]}" --write "$TMP/elsewhere/deeper/tuned.yaml"
model=$(sed -n 's/^model: *//p' "$TMP/elsewhere/deeper/tuned.yaml")
if [ "$rc" -eq 0 ] && [ -n "$model" ] && [ "${model#/}" = "$model" ] &&
	[ -f "$TMP/elsewhere/deeper/$model" ] &&
	cmp -s "$TMP/elsewhere/deeper/$model" models/kroeger-ch7.yaml; then
	pass "tune --write elsewhere rewrites model: as a path relative to the new place ($model)"
else
	flunk "tune --write elsewhere rewrites model:" "exit $rc, model: '$model'" "$(head -c 300 "$TMP/err")"
fi
(cd / && "$FS" run "$TMP/elsewhere/deeper/tuned.yaml" --json - >"$TMP/run.json" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 0 ] && python3 -c 'import json,sys; json.load(open(sys.argv[1]))["x0_pp"]' "$TMP/run.json"; then
	pass "run accepts the written preset (from another working directory)"
else
	flunk "run accepts the written preset" "exit $rc" "$(cat "$TMP/err")"
fi
if grep -q '^# Figure 7-15' "$TMP/elsewhere/deeper/tuned.yaml"; then
	pass "tune --write keeps the preset's comments"
else
	flunk "tune --write keeps the preset's comments" "$(head -3 "$TMP/elsewhere/deeper/tuned.yaml")"
fi
cp "$TMP/elsewhere/deeper/tuned.yaml" "$TMP/first.yaml"
run_fs "${TUNE[@]}" --max-evals 6 --write "$TMP/elsewhere/deeper/tuned.yaml"
if [ "$rc" -eq 0 ] && cmp -s "$TMP/elsewhere/deeper/tuned.yaml~" "$TMP/first.yaml" &&
	[ -z "$(ls -A "$TMP/elsewhere/deeper" | grep -v '^tuned.yaml~\?$')" ]; then
	pass "a second tune --write keeps the first as tuned.yaml~ (no temporary left)"
else
	flunk "a second tune --write keeps tuned.yaml~" "exit $rc" "$(ls -A "$TMP/elsewhere/deeper")"
fi

# --- check and a split vehicle -------------------------------------------
run_fs check tests/preset/split-vehicle.yaml
if [ "$rc" -eq 1 ] && grep -q "FAIL  connectivity: the vehicle is in 2 pieces: M1 M2 | M4 M5" "$TMP/out" &&
	grep -q "intended: {split: true}" "$TMP/out" && grep -q ": 1 check, FAILED$" "$TMP/out"; then
	pass "check refuses the Chapter VII vehicle without M3 (2 pieces), exit 1, saying how to mean it"
else
	flunk "check refuses the split vehicle" "exit $rc" "$(tail -3 "$TMP/out")"
fi
run_fs check tests/preset/split-vehicle.yaml --json -
if [ "$rc" -eq 1 ] && python3 -c 'import json,sys
d = json.load(open(sys.argv[1]))
sys.exit(d["passed"] or d["connectivity"]["passed"])' "$TMP/out"; then
	pass "check --json reports the connectivity failure"
else
	flunk "check --json reports the connectivity failure" "exit $rc"
fi
run_fs check tests/preset/split-vehicle-intended.yaml
if [ "$rc" -eq 0 ] && ! grep -q connectivity "$TMP/out"; then
	pass "check accepts the split vehicle when the preset says intended: {split: true}"
else
	flunk "check accepts an intended split" "exit $rc" "$(tail -2 "$TMP/out")"
fi
run_fs check $P
if [ "$rc" -eq 0 ]; then pass "check passes the whole Chapter VII vehicle"; else flunk "check passes the whole vehicle" "exit $rc"; fi
run_fs run tests/preset/split-vehicle.yaml
if [ "$rc" -eq 0 ]; then pass "run still simulates a split vehicle (only check refuses it)"; else flunk "run simulates a split vehicle" "exit $rc"; fi

finish
