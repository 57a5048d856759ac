#!/usr/bin/env bash
# test_recent.sh - the TUI keeps the presets it opened, newest first, and
# the open prompt's Up and Down bring them back (docs/tui.md, "Opening a
# preset"): the list is written through the safe write, a scripted TUI
# touches no list but FS_RECENT_FILE's, and a list that cannot be written
# is said on the status line without stopping the TUI.
#
# usage: tests/tui/test_recent.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME"; exits 1 if any failed.
set -u
FS=$(realpath "$1")
ROOT=$(realpath "$2")
cd "$ROOT" || exit 1
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-recent.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
failed=0
pass() { echo "ok - $1"; }
flunk() { echo "not ok - $1"; shift; for l in "$@"; do echo "#   $l"; done; failed=1; }
tui() { # PRESET KEYS... : a scripted TUI, its screen in $TMP/screen.txt
	local preset=$1
	shift
	printf '%s\n' "$@" >"$TMP/k.keys"
	"$FS" tui "$preset" --keys "$TMP/k.keys" --dump "$TMP/screen.txt" </dev/null 2>"$TMP/err"
}
export FS_RECENT_FILE=$TMP/state/flightstand/recent
P=$ROOT/presets

# opening two presets, then a third through the prompt, lists them newest first
tui presets/kroeger-ch7.yaml q
tui presets/kroeger-appb-stand.yaml q
tui presets/kroeger-ch7.yaml o "text:kroeger-ch7-st" Tab Enter q
want="$P/kroeger-ch7-step.yaml
$P/kroeger-ch7.yaml
$P/kroeger-appb-stand.yaml"
if [ "$(cat "$FS_RECENT_FILE" 2>/dev/null)" = "$want" ]; then
	pass "recent: three presets opened, newest first, each once, absolute"
else
	flunk "recent: the list" "$(cat "$FS_RECENT_FILE" 2>&1)"
fi

# Up goes past the preset on show: the first Up is the one before it
tui presets/kroeger-ch7-step.yaml o Up Enter
if grep -q "Kroeger Figure 7-15" "$TMP/screen.txt" && head -n 1 "$FS_RECENT_FILE" | grep -q "/kroeger-ch7.yaml$"; then
	pass "recent: o, Up, Enter opens the preset opened before this one (Figure 7-15)"
else
	flunk "recent: o Up Enter" "$(tail -n 2 "$TMP/screen.txt")"
fi
tui presets/kroeger-ch7.yaml o Up Up
if grep -q "open preset (Up Down: recent): $P/kroeger-appb-stand.yaml" "$TMP/screen.txt"; then
	pass "recent: a second Up shows the one before that in the prompt"
else
	flunk "recent: o Up Up" "$(tail -n 2 "$TMP/screen.txt")"
fi

# a scripted TUI without FS_RECENT_FILE reads and writes no list of the user's
( unset FS_RECENT_FILE; HOME=$TMP/home XDG_STATE_HOME='' tui presets/kroeger-ch7.yaml q )
if [ ! -e "$TMP/home" ]; then
	pass "recent: a scripted TUI leaves \$HOME alone (tests never change the user's list)"
else
	flunk "recent: a scripted TUI wrote under \$HOME" "$(find "$TMP/home")"
fi

# a list that cannot be written: said once, the TUI runs on, exit 0
FS_RECENT_FILE=/dev/null/recent tui presets/kroeger-ch7.yaml
rc=$?
if [ "$rc" -eq 0 ] && grep -q "recent presets not kept: .*cannot write" "$TMP/screen.txt"; then
	pass "recent: an unwritable list is said on the status line, exit 0"
else
	flunk "recent: unwritable list" "exit $rc" "$(tail -n 2 "$TMP/screen.txt")" "$(cat "$TMP/err")"
fi
exit $failed
