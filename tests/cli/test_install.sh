#!/usr/bin/env bash
# test_install.sh - `meson install` into a DESTDIR as a Debian package
# build does it: the binary, the modules, the man page, the bash
# completion, models/ and presets/ in their FHS places; the installed
# binary run from / finds the installed default preset (beside its own
# prefix), opens it in the TUI, checks the installed presets, loads its
# modules; moved away from its prefix it says which paths it looked in.
#
# usage: tests/cli/test_install.sh path/to/flightstand SOURCE_ROOT BUILD_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed.
. "$(dirname "$0")/lib.sh" install "$@"
BUILD=${3:?usage: $0 FLIGHTSTAND SOURCE_ROOT BUILD_ROOT}
DEST=$TMP/dest

if meson install -C "$BUILD" --destdir "$DEST" --no-rebuild --quiet >"$TMP/install.log" 2>&1; then
	pass "meson install --destdir exits 0"
else
	flunk "meson install --destdir exits 0" "$(tail -5 "$TMP/install.log")"
	finish
	exit
fi
BIN=$(find "$DEST" -path '*/bin/flightstand' -type f | head -1)
PREFIX=${BIN%/bin/flightstand}
DATA=$PREFIX/share/flightstand
MODS=$(dirname "$(find "$DEST" -name fs-plot.so | head -1)")
why=""
for f in "$BIN" "$DATA/presets/kroeger-ch7.yaml" "$DATA/models/kroeger-ch7.yaml" \
	 "$PREFIX/share/man/man1/flightstand.1" \
	 "$PREFIX/share/bash-completion/completions/flightstand" "$MODS/fs-plot.so"; do
	[ -e "$f" ] || why="$why missing ${f#$DEST}"
done
[ "$(ls "$DATA/presets" | wc -l)" -eq "$(ls presets/*.yaml | wc -l)" ] || why="$why presets/ incomplete"
case "$MODS" in */lib*/flightstand) ;; *) why="$why modules in ${MODS#$DEST}" ;; esac
if [ -z "$why" ]; then
	pass "binary, modules, man page, completion, models/ and presets/ in their FHS places"
else
	flunk "binary, modules, man page, completion, models/ and presets/ in their FHS places" "$why" \
		"$(cd "$DEST" && find . | head -30)"
fi

# from /, no argument: the usage names the installed default preset
(cd / && "$BIN" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 2 ] && grep -qF "opens the TUI on $DATA/presets/kroeger-ch7.yaml." "$TMP/err"; then
	pass "the installed flightstand with no argument, from /, finds the installed default preset"
else
	flunk "the installed flightstand with no argument, from /, finds the installed default preset" \
		"exit $rc" "$(tail -2 "$TMP/err")"
fi

# from /, the TUI opens it (scripted: quit at once), Figure 7-15's masses
echo q >"$TMP/q.keys"
(cd / && "$BIN" tui --keys "$TMP/q.keys" --dump "$TMP/screen.txt" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 0 ] && grep -q "1  M1        1.554" "$TMP/screen.txt"; then
	pass "the installed TUI from / opens the installed default preset"
else
	flunk "the installed TUI from / opens the installed default preset" "exit $rc" \
		"$(cat "$TMP/err")" "$(head -5 "$TMP/screen.txt" 2>/dev/null)"
fi

# the installed presets' model: paths hold where they are installed
(cd / && "$BIN" check "$DATA"/presets/*.yaml --tap - </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 0 ] && grep -q "^1\.\.[0-9]" "$TMP/out" && ! grep "^not ok" "$TMP/out" | grep -vq "# TODO"; then
	pass "check of the installed presets from / exits 0"
else
	flunk "check of the installed presets from / exits 0" "exit $rc" "$(head -3 "$TMP/err")"
fi

# the installed modules (FLIGHTSTAND_MODULE_DIR: the binary's own libdir is
# the real prefix's, not the DESTDIR's)
(cd / && FLIGHTSTAND_MODULE_DIR=$MODS "$BIN" run "$DATA/presets/kroeger-ch7.yaml" \
	--plot "$TMP/f.svg" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 0 ] && head -c 400 "$TMP/f.svg" | grep -q "<svg"; then
	pass "the installed binary loads the installed plot module (--plot)"
else
	flunk "the installed binary loads the installed plot module (--plot)" "exit $rc" "$(cat "$TMP/err")"
fi

# moved away from its prefix, from /: it says where it looked, exit 2
mkdir -p "$TMP/elsewhere"
cp "$BIN" "$TMP/elsewhere/flightstand"
(cd / && "$TMP/elsewhere/flightstand" tui --keys "$TMP/q.keys" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 2 ] && [ "$(wc -l <"$TMP/err")" -eq 1 ] &&
   grep -q "^flightstand tui: no default preset: looked for /presets/kroeger-ch7.yaml and /.*share/flightstand/presets/kroeger-ch7.yaml; give a PRESET$" "$TMP/err"; then
	pass "no default preset anywhere: one line naming the paths it looked in, exit 2"
else
	flunk "no default preset anywhere: one line naming the paths it looked in, exit 2" \
		"exit $rc" "$(cat "$TMP/err")"
fi
(cd / && "$TMP/elsewhere/flightstand" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 2 ] && grep -q "no default preset for the TUI: looked for /presets/kroeger-ch7.yaml and " "$TMP/err"; then
	pass "no argument and no default preset: the usage says where it looked, exit 2"
else
	flunk "no argument and no default preset: the usage says where it looked, exit 2" \
		"exit $rc" "$(tail -2 "$TMP/err")"
fi
(cd / && FLIGHTSTAND_DATA_DIR=$DATA "$TMP/elsewhere/flightstand" tui --keys "$TMP/q.keys" </dev/null >"$TMP/out" 2>"$TMP/err")
rc=$?
if [ "$rc" -eq 0 ]; then
	pass "FLIGHTSTAND_DATA_DIR names the data directory of a moved binary"
else
	flunk "FLIGHTSTAND_DATA_DIR names the data directory of a moved binary" "exit $rc" "$(cat "$TMP/err")"
fi

finish
