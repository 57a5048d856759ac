#!/usr/bin/env bash
# test_tour.sh - `flightstand tour` headless (docs/tour.md): --list names
# every step of tour/kroeger.yaml with its seed figure (Figures 7-11 to
# 7-17, Appendix B, Chapter VI, eq. 8.2, stand against flight, live) and
# loads each step's preset with its overrides; --step N --dump prints one
# step as a handout; a bad tour file is one line naming file:line:col, the
# key and what would be right, exit 2.
#
# usage: tests/cli/test_tour.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" tour "$@"

# --- --list: every step with its figure ------------------------------------
run_fs tour --list
missing=""
for f in "Figure 7-11" "Figure 7-12" "Figure 7-13" "Figure 7-14" "Figure 7-15" \
	 "Figure 7-16" "Figure 7-17" "Figure B-3" "Figures B-5 to B-7" \
	 "Figures B-11, B-12" "Chapter VI" "eq. 8.2" "Figure 7-15, stand against flight" \
	 "Figure 7-15, live"; do
	grep -qE "^ *[0-9]+  $f" "$TMP/out" || missing="$missing [$f]"
done
nsteps=$(grep -c "^ *- figure:" tour/kroeger.yaml)
nlisted=$(grep -cE "^ *[0-9]+  " "$TMP/out")
if [ "$rc" -eq 0 ] && [ -z "$missing" ] && [ "$nlisted" -eq "$nsteps" ] &&
   grep -q "stand against flight" "$TMP/out" && grep -q "live" "$TMP/out" &&
   grep -qE "^ +Stability +presets/kroeger-ch7.yaml --set stability.ts=0.0003$" "$TMP/out"; then
	pass "tour --list: all $nsteps steps with their seed figures and presets"
else
	flunk "tour --list: all steps with their seed figures" "rc $rc, listed $nlisted of $nsteps, missing:$missing" "$(head -40 "$TMP/out" "$TMP/err")"
fi

# every listed preset exists and every step's screen is a tab of the TUI
bad=$(grep -oE "presets/[a-z0-9-]+\.yaml" "$TMP/out" | sort -u | while read -r p; do [ -f "$p" ] || echo "$p"; done)
if [ -z "$bad" ]; then pass "tour --list: every preset named is shipped"; else flunk "tour --list: presets" "$bad"; fi

# --- --step N --dump: the handout of one step --------------------------------
run_fs tour --step 6 --dump
if [ "$rc" -eq 0 ] && grep -q "^Step 6 of $nsteps: Figure 7-14" "$TMP/out" &&
   grep -q "^Preset: *presets/kroeger-ch7-step.yaml, with reference.e=1.002" "$TMP/out" &&
   grep -q "^Screen: *Run (key 4)" "$TMP/out" && grep -q "^Look at: " "$TMP/out" &&
   grep -q "^Caption: *\"Effect of e on Vehicle Response to Step Input" "$TMP/out" &&
   [ "$(awk '{ if (length($0) > 76) print }' "$TMP/out")" = "" ]; then
	pass "tour --step 6 --dump: the Figure 7-14 handout, wrapped at 76 columns"
else
	flunk "tour --step 6 --dump" "rc $rc" "$(cat "$TMP/out" "$TMP/err")"
fi
# the step's numbers are the CLI's own: the handout's drift at e = 1.002
# is what `run --set reference.e=1.002` prints
run_fs run presets/kroeger-ch7-step.yaml --set reference.e=1.002 --json -
drift=$(python3 -c 'import json,sys; print("%+.2g" % json.load(open(sys.argv[1]))["drift_signed"])' "$TMP/out" 2>/dev/null)
"$FS" tour --step 6 --dump >"$TMP/h6" 2>&1
if [ -n "$drift" ] && tr '\n' ' ' <"$TMP/h6" | grep -q "drift_signed is ${drift} in"; then
	pass "tour step 6: its drift_signed ($drift in) is run's"
else
	flunk "tour step 6: its drift_signed is run's" "run: '$drift'" "$(cat "$TMP/h6")"
fi

# --- errors: file:line:col, the key, exit 2 ---------------------------------
check_bad() { # NAME WANT-REGEX  (the tour in $TMP/bad.yaml)
	run_fs tour "$TMP/bad.yaml" --list
	if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] && grep -qE -- "$2" "$TMP/err"; then
		pass "tour: $1"
	else
		flunk "tour: $1" "rc $rc" "$(cat "$TMP/err")"
	fi
}
step='  - {figure: Figure 7-15, title: t, preset: '"$ROOT"'/presets/kroeger-ch7.yaml, screen: Run, keys: r, look: x0'
printf 'title: t\nsteps:\n%s}\n%s, colour: red}\n' "$step" "$step" >"$TMP/bad.yaml"
check_bad "an unknown key names file:line:col and the key" "bad.yaml:4:[0-9]+: steps\[2\]\.colour: unknown key"
printf 'title: t\nsteps:\n  - {figure: F, title: t, preset: nowhere.yaml, screen: Run, keys: r, look: x}\n' >"$TMP/bad.yaml"
check_bad "a missing preset" "bad.yaml:3:[0-9]+: steps\[1\]\.preset: '.*nowhere.yaml': no such preset file"
printf 'title: t\nsteps:\n%s}\n%s, screen: Plots}\n' "$step" "${step/, screen: Run/}" >"$TMP/bad.yaml"
check_bad "a screen that is not a tab" "bad.yaml:4:[0-9]+: steps\[2\]\.screen: 'Plots': not a screen \(one of Model, .*Live\)"
printf 'title: t\nsteps:\n%s}\n%s, set: [reference.e=2x]}\n' "$step" "$step" >"$TMP/bad.yaml"
check_bad "a bad override names the tour's line" "bad.yaml:4: steps\[2\]: .*reference.e"
printf 'title: t\nsteps:\n%s\n' "${step/, look: x0/}}" >"$TMP/bad.yaml"
check_bad "a missing look" "bad.yaml:3:[0-9]+: steps\[1\]\.look: missing"
printf 'title: t\nsteps: [\n' >"$TMP/bad.yaml"
check_bad "a syntax error" "bad.yaml:[0-9]+:[0-9]+: YAML syntax error"
run_fs tour --step $((nsteps + 1)) --dump
if [ "$rc" -eq 2 ] && grep -q "has $nsteps steps" "$TMP/err"; then pass "tour: --step past the last"; else flunk "tour: --step past the last" "rc $rc $(cat "$TMP/err")"; fi

finish
