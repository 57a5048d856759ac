#!/usr/bin/env bash
# test_scan_cuts.sh - no screen cuts a number: scan_cuts.py (a digit or a
# unit run into a box's border, a text ending at a border without the cut
# mark, a number cut by the mark) finds nothing in the golden screens, nor
# in every screen and its help drawn at sizes from 80x24 up, braille and
# --ascii; and it does find the cuts put into copies of a golden on purpose.
#
# usage: tests/tui/test_scan_cuts.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME"; exits 1 if any failed.
set -u

if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$2
cd "$ROOT" || exit 2
DIR=tests/tui
SCAN="python3 $DIR/scan_cuts.py"
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-cuts.XXXXXX")
trap 'rm -rf "$TMP"' EXIT
export LC_ALL=C.UTF-8
unset NO_COLOR
failed=0
pass() { echo "ok - $1"; }
flunk() {
	failed=$((failed + 1)); echo "not ok - $1"
	shift
	for f in "$@"; do sed 's/^/#   /' "$f"; done
}

# 1. the goldens
goldens=()
for g in "$DIR"/golden/*.txt "$DIR"/mc/*.txt; do
	case $(basename "$g") in
	tabbar.txt) continue ;;
	esac
	goldens+=("$g")
done
if $SCAN "${goldens[@]}" >"$TMP/goldens.out"; then
	pass "scan_cuts: no cut number in the ${#goldens[@]} golden screens"
else
	flunk "scan_cuts: no cut number in the ${#goldens[@]} golden screens" "$TMP/goldens.out"
fi

# 2. the scanner finds cuts made on purpose in copies of run.txt: a number
# run into the Summary box's border, a number cut by the mark, and (in
# --ascii, run_both.txt) a unit run into a '|' border
sed '2s/in    │$/in 0.3│/' "$DIR/golden/run.txt" >"$TMP/border.txt"
sed '2s/0\.0369595   in/0.03…  in/' "$DIR/golden/run.txt" >"$TMP/mark.txt"
sed '3s/in   |$/in 12|/' "$DIR/golden/run_both.txt" >"$TMP/ascii.txt"
check_finds() { # NAME FILE EXPECTED-REGEX
	if $SCAN "$2" >"$TMP/$1.out"; then
		flunk "scan_cuts finds $1 (exit 1)" "$TMP/$1.out"
	elif grep -qE "$3" "$TMP/$1.out"; then
		pass "scan_cuts finds $1: $(head -n 1 "$TMP/$1.out" | sed "s|$TMP/||")"
	else
		flunk "scan_cuts finds $1, naming the row and column" "$TMP/$1.out"
	fi
}
check_finds "a number run into a border" "$TMP/border.txt" \
	"border.txt:2:[0-9]+: '0.3' runs into the box's border"
check_finds "a number cut with the mark" "$TMP/mark.txt" \
	"mark.txt:2:[0-9]+: '0.03…' is a number cut with the mark"
check_finds "a number run into an --ascii border" "$TMP/ascii.txt" \
	"ascii.txt:3:[0-9]+: '12' runs into the box's border"

# 3. every screen of the tab bar, and its help, at sizes from
# 80x24 up, and beside the tour's panel at 80x24 and 120x40 (the screens'
# digits read from the tab bar, so a new screen is scanned too)
printf 'q\n' >"$TMP/bar.keys"
"$FS" tui presets/kroeger-ch7.yaml --size 200x60 --keys "$TMP/bar.keys" --dump "$TMP/bar.txt" </dev/null
screens=$(head -n 1 "$TMP/bar.txt" | grep -oE ' [1-9] [A-Za-z]+' | awk '{print $1}' | tr '\n' ' ')
screens=$(echo $screens)
sizes="80x24 81x25 90x28 100x30 120x40 132x43 160x50 200x60"
n=0
for size in $sizes; do
	for scr in $screens; do
		for help in "" "?"; do
			for args in "" "--ascii"; do
				[ -n "$args" ] && [ "$size" != 80x24 ] && [ "$size" != 120x40 ] && continue
				k=$TMP/s$scr$help.keys
				printf '%s\n' "$scr" >"$k"
				# the Sweep screen with its sweep run
				grep -q " $scr Sweep" "$TMP/bar.txt" && printf 'r\nwait\n' >>"$k"
				[ -n "$help" ] && printf '?\n' >>"$k"
				out=$TMP/dump-$size-$scr${help:+-help}${args:+-ascii}.txt
				# shellcheck disable=SC2086
				"$FS" tui presets/kroeger-ch7.yaml $args --size "$size" --keys "$k" \
					--dump "$out" </dev/null 2>"$TMP/err" || { flunk "tui $size screen $scr: exit" "$TMP/err"; continue; }
				n=$((n + 1))
			done
		done
	done
done
# and with the tour's panel under them (fewer rows for the screen)
for size in 80x24 120x40; do
	for scr in $screens; do
		k=$TMP/t$scr.keys
		printf '?\nt\n%s\n' "$scr" >"$k"
		grep -q " $scr Sweep" "$TMP/bar.txt" && printf 'r\nwait\n' >>"$k"
		"$FS" tui presets/kroeger-ch7.yaml --size "$size" --keys "$k" \
			--dump "$TMP/dump-$size-$scr-tour.txt" </dev/null 2>"$TMP/err" ||
			{ flunk "tui $size screen $scr with the tour: exit" "$TMP/err"; continue; }
		n=$((n + 1))
	done
done
if $SCAN "$TMP"/dump-*.txt >"$TMP/sizes.out"; then
	pass "scan_cuts: no cut number on screens $screens, their help or beside the tour, $n dumps at 80x24 to 200x60"
else
	flunk "scan_cuts: no cut number on screens $screens, their help or beside the tour, $n dumps at 80x24 to 200x60" \
		"$TMP/sizes.out"
fi
exit $((failed > 0))
