#!/usr/bin/env bash
# test_recipe_rig.sh - docs/hacking.md's "Adding a rig backend", applied:
# in a scratch copy of the tree, a throwaway backend "const:F"
# (tests/recipes/rig_const.c, a constant strut force, lock-step) is added
# by the recipe and nothing else: its file, one row in the registry
# (src/live/rig.c), its line in src/live/meson.build, its test
# (tests/recipes/test_rig_const.c) and that test's line in
# tests/meson.build.  The scratch tree is built and the backend is run
# through its own test and through `flightstand live --backend const:0`,
# which arms on it, fires and says so in the JSON; its parser's refusal
# and the registry's (--bind on a backend without options) are exit 2.
#
# usage: tests/cli/test_recipe_rig.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" recipe-rig "$@"

T="$TMP/tree"
mkdir -p "$T"
tar -C "$ROOT" --exclude='./build*' --exclude='./.git' -cf - . | tar -C "$T" -xf -

# 1. the backend's own file
cp tests/recipes/rig_const.c "$T/src/live/rig_const.c"
# 2. one row in the registry's table
python3 - "$T/src/live/rig.c" <<'PY'
import sys
p = sys.argv[1]; s = open(p).read()
anchor = "\tX(udp, "
assert s.count(anchor) == 1, "the udp row moved: update the recipe test"
row = '\tX(const, "F", FS_RIG_LOCKSTEP, "a constant force (the recipe test)") \\\n'
open(p, "w").write(s.replace(anchor, row + anchor))
PY
# 3. its line in the core's sources
sed -i "s|^  'rig.c',|  'rig.c',\n  'rig_const.c',|" "$T/src/live/meson.build"
# 4. its test and the test's line
cp tests/recipes/test_rig_const.c "$T/tests/test_rig_const.c"
sed -i "s|^  'rig',|  'rig',\n  'rig_const',|" "$T/tests/meson.build"

why=""
for f in src/live/rig.c src/live/meson.build tests/meson.build; do
	d=$(diff "$ROOT/$f" "$T/$f" | grep -c '^[<>]')
	[ "$d" -eq 1 ] || why="$why $f: $d lines changed, not 1;"
done
new=$(cd "$T" && diff -rq --exclude='build*' --exclude=.git "$ROOT" . | grep -c '^Only in \.')
[ "$new" -eq 2 ] || why="$why $new new files, not 2;"
if [ -z "$why" ]; then pass "recipe: a new backend is its file, one registry row, one meson line, its test and the test's line (3 files changed by one line, 2 new)"
else flunk "recipe: the edits" "$why"; fi

if (cd "$T" && meson setup build -Dtests=true >"$TMP/setup.log" 2>&1 &&
    ninja -C build -j2 ui/cli/flightstand tests/test-rig_const tests/test-rig >"$TMP/build.log" 2>&1); then
	pass "recipe: the scratch tree with the const backend builds"
else
	flunk "recipe: the scratch tree builds" "$(tail -20 "$TMP/build.log" "$TMP/setup.log" 2>/dev/null)"
	finish
	exit 1
fi

if "$T/build/tests/test-rig_const" >"$TMP/t.out" 2>&1; then pass "recipe: the backend's own test passes"
else flunk "recipe: the backend's test" "$(tail -10 "$TMP/t.out")"; fi
if "$T/build/tests/test-rig" >"$TMP/r.out" 2>&1; then pass "recipe: the registry's test passes unchanged with the new row"
else flunk "recipe: the registry's test with the new row" "$(tail -10 "$TMP/r.out")"; fi

SF="$T/build/ui/cli/flightstand"
# the live preset without its checks (a constant force fires no thrust)
sed '/^checks:/,$d' presets/kroeger-ch7-live.yaml >"$TMP/const.yaml"
sed -i "s|^model: \.\./|model: $ROOT/|" "$TMP/const.yaml"
"$SF" live "$TMP/const.yaml" --backend const:0 --free-run --duration 0.05 \
	--json "$TMP/j" >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
got=$(python3 -c "import json; d=json.load(open('$TMP/j')); print(d['backend'], d['armed'], d['state'], d['trips'], d['x0_pp'] == 0)" 2>/dev/null)
if [ "$rc" -eq 0 ] && [ "$got" = "const:0 True done [] True" ]; then
	pass "recipe: flightstand live --backend const:0 arms, fires 0.05 s and ends done (x0 stays at hold)"
else
	flunk "recipe: live on the const backend" "exit $rc: $got" "$(head -c 400 "$TMP/err")"
fi
"$SF" live presets/kroeger-ch7-live.yaml --backend const:lots >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 2 ] && grep -q "const:lots: expected a force" "$TMP/err"; then pass "recipe: the backend's parser refuses const:lots (exit 2)"
else flunk "recipe: const:lots" "exit $rc" "$(cat "$TMP/err")"; fi
"$SF" live presets/kroeger-ch7-live.yaml --backend const:0 --bind 0.0.0.0 >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 2 ] && grep -q -- "--bind" "$TMP/err"; then pass "recipe: --bind on a backend without options is bad input (its row's flags)"
else flunk "recipe: --bind on const" "exit $rc" "$(cat "$TMP/err")"; fi
"$SF" live presets/kroeger-ch7-live.yaml --backend const:0 --inject nan@10 >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
if [ "$rc" -eq 2 ] && grep -q -- "--inject" "$TMP/err"; then pass "recipe: --inject on a backend that injects no faults is bad input (its row's flags)"
else flunk "recipe: --inject on const" "exit $rc" "$(cat "$TMP/err")"; fi

finish
