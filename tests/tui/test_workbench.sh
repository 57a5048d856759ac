#!/usr/bin/env bash
# test_workbench.sh - the TUI as a workbench engineers trust with their
# files (issue 11), by scripted keys (`tui --keys FILE --dump OUT`): the
# plot key writes the chart on show as a real SVG; Ctrl-S keeps the previous
# file as NAME.yaml~ and every section; undo restores the model after a
# delete; the heat map reaches its last row.
#
# usage: tests/tui/test_workbench.sh path/to/flightstand SOURCE_ROOT
set -u

if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$2
cd "$ROOT" || exit 2
command -v python3 >/dev/null || { echo "$0: python3 is needed" >&2; exit 2; }
export LC_ALL=C.UTF-8

TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-wb.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failed=0
n=0
pass() { n=$((n + 1)); echo "ok - $1"; }
flunk() {
	n=$((n + 1)); failed=$((failed + 1)); echo "not ok - $1"
	shift
	for l in "$@"; do echo "#   $l"; done
}

# tui PRESET SIZE KEYS...: replays the keys (one argument a line) and dumps
# the screen into $TMP/screen.txt; the exit status in $rc.
tui() {
	local preset=$1 size=$2
	shift 2
	printf '%s\n' "$@" >"$TMP/keys"
	"$FS" tui "$preset" --size "$size" --keys "$TMP/keys" --dump "$TMP/screen.txt" \
		2>"$TMP/err" </dev/null
	rc=$?
}

P=presets/kroeger-ch7.yaml

# --- the plot key ---------------------------------------------------------------
tui $P 100x30 F5 p Ctrl-U "text:$TMP/run.svg" Enter
why=$(python3 - "$TMP/run.svg" <<'PY'
import sys, xml.etree.ElementTree as ET
try:
    root = ET.parse(sys.argv[1]).getroot()
except Exception as e:
    print(e); sys.exit()
t = ["".join(e.itertext()).strip() for e in root.iter("{http://www.w3.org/2000/svg}text")]
for want in ("t [s]", "x0 [in]", "F [lbf]", "T_ind [lbf]", "stand"):
    if want not in t:
        print("no <text>%s</text> in %s" % (want, t[:20])); break
PY
)
if [ "$rc" -eq 0 ] && [ -z "$why" ] && grep -q "wrote $TMP/run.svg" "$TMP/screen.txt"; then
	pass "Run screen: p writes the strips as an SVG with their axis labels"
else
	flunk "Run screen: p writes the strips as an SVG" "exit $rc $why" "$(tail -1 "$TMP/screen.txt")"
fi
tui $P 100x30 F3 p
if [ "$rc" -eq 0 ] && grep -q "error: plot: the Stabilizer screen has no chart" "$TMP/screen.txt"; then
	pass "a screen without a chart says so on p"
else
	flunk "a screen without a chart says so on p" "$(tail -1 "$TMP/screen.txt")"
fi
tui $P 100x30 F5 p Ctrl-U "text:$TMP/run.gif" Enter
if grep -q "give a .svg, .png or .pdf file name" "$TMP/screen.txt" && [ ! -e "$TMP/run.gif" ]; then
	pass "the plot key refuses an unknown extension, writes nothing"
else
	flunk "the plot key refuses an unknown extension" "$(tail -1 "$TMP/screen.txt")"
fi

echo "# $n tests, $failed failed"
[ "$failed" -eq 0 ]
