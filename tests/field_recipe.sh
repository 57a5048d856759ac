#!/bin/bash
# field_recipe.sh SOURCE_ROOT - docs/hacking.md's "Adding a preset field",
# done by a script: a scratch copy of the tree gets one new field,
# run.probe (its member in src/model/config.h and its row in src/model/field.c, the
# recipe's two edits), its docs tables are regenerated, it is built, and
# the new field is shown read from a preset, set by --set, refused out of
# its range with the field named, saved by the TUI's Ctrl-S and read back,
# and listed in docs/presets.md and the bash completion; test-field (every
# row: read, set, refused, saved, listed) passes with it.  Prints
# "ok - NAME" / "not ok - NAME"; exits 1 when any is not ok.
set -u
SRC=$(cd "$1" && pwd)
TMP=$(mktemp -d /tmp/fs-recipe-XXXXXX)
trap 'rm -rf "$TMP"' EXIT
fails=0
ok() { echo "ok - $1"; }
notok() { echo "not ok - $1"; fails=$((fails + 1)); }
check() { if eval "$2"; then ok "$1"; else notok "$1"; fi; }

# the tree as it is, without build directories
mkdir "$TMP/tree"
tar -C "$SRC" --exclude='./build*' --exclude=./.git -cf - . | tar -C "$TMP/tree" -xf -
T=$TMP/tree

# --- the recipe: a member and a row -----------------------------------
# 1. the member, in the section's struct (src/model/config.h)
sed -i 's|^\tdouble record_filter_hz;$|&\n\tdouble probe_s;     /* the recipe test'"'"'s field, s */|' "$T/src/model/config.h"
# 2. the row, where the field belongs in its section (src/model/field.c)
sed -i '/^\tROW("run.record_filter"/a\
\tROW("run.probe", NONNEG, run.probe_s, 0.5, "s", "the recipe test'"'"'s field", .range = "[0, 2]"),' \
	"$T/src/model/field.c"
changed=$(diff -rq "$SRC/src" "$T/src" | wc -l)
check "the recipe edits two files (src/model/config.h, src/model/field.c): $changed" \
	'[ "$changed" -eq 2 ] && diff -rq "$SRC/src" "$T/src" | grep -q config.h && diff -rq "$SRC/src" "$T/src" | grep -q field.c'
check "nothing else of the tree differs (ui/, tests/, docs/)" \
	'[ "$(diff -rq "$SRC/ui" "$T/ui" | wc -l)" -eq 0 ] && [ "$(diff -rq "$SRC/tests" "$T/tests" | wc -l)" -eq 0 ] && diff -q "$SRC/docs/presets.md" "$T/docs/presets.md" >/dev/null'

# --- build the scratch tree ---------------------------------------------
if ! meson setup "$TMP/b" "$T" -Dtests=true >"$TMP/setup.log" 2>&1 ||
   ! ninja -C "$TMP/b" -j2 ui/cli/flightstand ui/cli/completion/flightstand \
	tests/test-field tests/field-doc >"$TMP/build.log" 2>&1; then
	notok "the scratch tree builds with the new row"
	tail -20 "$TMP/setup.log" "$TMP/build.log" | sed 's/^/#   /'
	exit 1
fi
ok "the scratch tree builds with the new row"
FS=$TMP/b/ui/cli/flightstand

# --- docs: the stale tables are caught, regenerated, then true ----------
check "field-doc --check catches the docs without run.probe" \
	'! "$TMP/b/tests/field-doc" --check "$T/docs/presets.md" 2>/dev/null'
"$TMP/b/tests/field-doc" --update "$T/docs/presets.md"
check "docs/presets.md lists run.probe after field-doc --update" \
	'grep -q "^| \`run.probe\` | number in \[0, 2\] | 0.5 | s | the recipe test.s field |$" "$T/docs/presets.md" && "$TMP/b/tests/field-doc" --check "$T/docs/presets.md"'
check "the bash completion offers run.probe" \
	'grep -q "run.probe" "$TMP/b/ui/cli/completion/flightstand"'

# --- read, --set, validated ---------------------------------------------
P=$TMP/probe.yaml
cat >"$P" <<EOF
model: "$T/models/kroeger-ch7.yaml"
thrust: {shape: step, peak: 100}
stabilizer: {attach: M2}
run: {duration: 0.05, probe: 1.25}
EOF
check "a preset's run: {probe: 1.25} is read" \
	'"$FS" run "$P" --json /dev/null >/dev/null 2>"$TMP/e1"'
sed 's/probe: 1.25/probe: -1/' "$P" >"$TMP/bad.yaml"
"$FS" run "$TMP/bad.yaml" --json /dev/null >/dev/null 2>"$TMP/e2"; rc=$?
check "a bad value in the file is exit 2 naming file:line:col and run.probe" \
	'[ $rc -eq 2 ] && grep -q "bad.yaml:4:[0-9]*: run.probe: expected a finite non-negative number in s (got .-1.)" "$TMP/e2"'
check "--set run.probe=1.5 is accepted" \
	'"$FS" run "$P" --set run.probe=1.5 --json /dev/null >/dev/null 2>"$TMP/e3"'
"$FS" run "$P" --set run.probe=3 --json /dev/null >/dev/null 2>"$TMP/e4"; rc=$?
check "--set run.probe=3 is refused by the row's range, naming the field" \
	'[ $rc -eq 2 ] && grep -q "^flightstand: --set run.probe=...: must be in \[0, 2\] s (got 3)$" "$TMP/e4"'

# --- saved (Ctrl-S) and read back ---------------------------------------
printf 'Ctrl-S\nCtrl-U\ntext:%s\nEnter\n' "$TMP/saved.yaml" >"$TMP/save.keys"
"$FS" tui "$P" --set run.probe=1.75 --keys "$TMP/save.keys" --dump "$TMP/save.txt" 2>"$TMP/e5"
check "Ctrl-S saves run.probe and the saved preset reads back" \
	'grep -q "probe: 1.75" "$TMP/saved.yaml" && "$FS" run "$TMP/saved.yaml" --json /dev/null >/dev/null 2>"$TMP/e6"'

# --- every row, the new one included ------------------------------------
check "test-field passes with the new row (read, set, refused, saved, listed)" \
	'"$TMP/b/tests/test-field" >"$TMP/tf.log" 2>&1'
[ $fails -eq 0 ] || sed 's/^/#   /' "$TMP"/e[0-9] "$TMP/tf.log" 2>/dev/null | tail -20
exit $((fails > 0))
