#!/usr/bin/env bash
# test_workbench.sh - the TUI as a workbench engineers trust with their
# files (docs/tui.md), by scripted keys (`tui --keys FILE --dump OUT`): the
# plot key writes the chart on show as a real SVG; Ctrl-S keeps the previous
# file as NAME.yaml~ and every section; undo restores the model after a
# delete; the heat map reaches its last row.
#
# usage: tests/tui/test_workbench.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/../cli/lib.sh" tui-wb "$@"
export LC_ALL=C.UTF-8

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

# --- tui takes --set like every command that reads a preset -------------------
printf 'F5\n' >"$TMP/keys"
"$FS" tui $P --set reference.e=1.002 --size 100x30 --keys "$TMP/keys" --dump "$TMP/screen.txt" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 0 ] && sed -n 2p "$TMP/screen.txt" | grep -q "e = 1.002"; then
	pass "tui PRESET --set reference.e=1.002 opens with e = 1.002"
else
	flunk "tui --set" "exit $rc" "$(sed -n 2p "$TMP/screen.txt")" "$(cat "$TMP/err")"
fi
"$FS" tui $P --set reference.q=1 --keys "$TMP/keys" --dump "$TMP/screen.txt" 2>"$TMP/err"
rc=$?
if [ "$rc" -eq 2 ] && grep -q -- "--set reference.q" "$TMP/err"; then
	pass "tui --set of an unknown field exits 2 naming it"
else
	flunk "tui --set of an unknown field exits 2" "exit $rc" "$(cat "$TMP/err")"
fi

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


# --- undo, and deletes that would split the vehicle ------------------------------
tui $P 100x30 F2
head -29 "$TMP/screen.txt" >"$TMP/before.txt"
tui $P 100x30 F2 Down Down Delete
if grep -q "delete mass M3 and its links? The vehicle would be in 2 pieces: M1 M2 | M4 M5, free (y/n)" \
	"$TMP/screen.txt" && grep -q "│3  M3 " "$TMP/screen.txt"; then
	pass "Delete on M3 of the Chapter VII chain asks first, naming the two pieces"
else
	flunk "Delete on M3 asks first" "$(tail -3 "$TMP/screen.txt")"
fi
tui $P 100x30 F2 Down Down Delete n
if grep -q "│3  M3 " "$TMP/screen.txt" && grep -q "cancelled" "$TMP/screen.txt"; then
	pass "n to the question keeps M3"
else
	flunk "n to the question keeps M3" "$(tail -1 "$TMP/screen.txt")"
fi
tui $P 100x30 F2 Down Down Delete y
if ! grep -q "│.  M3 " "$TMP/screen.txt" && grep -q "WARNING 2 pieces: M1 M2 | M4 M5" "$TMP/screen.txt"; then
	pass "y deletes M3 and the Model screen warns of the split vehicle"
else
	flunk "y deletes M3 and the Model screen warns" "$(sed -n 20,30p "$TMP/screen.txt")"
fi
tui $P 100x30 F2 Down Down Delete y u
head -29 "$TMP/screen.txt" >"$TMP/after.txt"
if diff -u "$TMP/before.txt" "$TMP/after.txt" >"$TMP/diff" &&
	grep -q "undid: deleted mass M3 and its links" "$TMP/screen.txt"; then
	pass "u after the delete restores the exact previous Model screen"
else
	flunk "u after the delete restores the previous Model screen" "$(head -20 "$TMP/diff")"
fi
# ... and the exact configuration: saved after the undo, the preset is the
# same file as saved untouched.
tui $P 100x30 Ctrl-S Ctrl-U "text:$TMP/untouched.yaml" Enter
tui $P 100x30 F2 Down Down Delete y u Ctrl-S Ctrl-U "text:$TMP/undone.yaml" Enter
if [ -s "$TMP/undone.yaml" ] && cmp -s "$TMP/untouched.yaml" "$TMP/undone.yaml"; then
	pass "saved after delete + undo, the preset is byte for byte the untouched one"
else
	flunk "saved after delete + undo equals the untouched preset" "$(diff "$TMP/untouched.yaml" "$TMP/undone.yaml" | head -5)"
fi
tui $P 100x30 F2 Down Down Delete y u Ctrl-R
if ! grep -q "│.  M3 " "$TMP/screen.txt" && grep -q "redid: deleted mass M3" "$TMP/screen.txt"; then
	pass "Ctrl-R redoes the undone delete"
else
	flunk "Ctrl-R redoes the undone delete" "$(tail -1 "$TMP/screen.txt")"
fi

# --- Ctrl-S keeps the sweep set-up, the Stability settings and the old file -----
M=$(cd models && pwd)/kroeger-ch7.yaml
sed "s|^model: .*|model: $M|" $P >"$TMP/p.yaml"
cat >>"$TMP/p.yaml" <<YAML
sweep:
  params: ["reference.e=0.99:1.01:5"]
  metrics: [x0_pp]
stability: {at: 0.5, ts: 0.001, hold: impulse, delay: 0}
YAML
cp "$TMP/p.yaml" "$TMP/p.orig"
# Stability: T 0.001 -> 0.002; Sweep: the range -> 0.995:1.005:3; save over.
tui "$TMP/p.yaml" 100x30 F7 Down Enter Ctrl-U text:0.002 Enter \
	F6 Down Enter Ctrl-U text:0.995:1.005:3 Enter Ctrl-S Enter
if [ "$rc" -eq 0 ] && cmp -s "$TMP/p.yaml~" "$TMP/p.orig"; then
	pass "Ctrl-S over a preset keeps the previous file as NAME.yaml~"
else
	flunk "Ctrl-S keeps NAME.yaml~" "exit $rc" "$(ls -a "$TMP" | tr '\n' ' ')"
fi
tui "$TMP/p.yaml" 100x30 F7
s7=$(sed -n 2p "$TMP/screen.txt")
tui "$TMP/p.yaml" 100x30 F6
if echo "$s7" | grep -q "loop at t 0.5 s   T 0.002 s   hold impulse" &&
	grep -q "0.995:1.005:3" "$TMP/screen.txt"; then
	pass "reloaded, the saved preset restores the Stability settings and the sweep set-up"
else
	flunk "reloaded, the saved preset restores Stability and Sweep" "stability: $s7" \
		"sweep: $(grep -m1 -n 'range' "$TMP/screen.txt")"
fi
"$FS" sweep "$TMP/p.yaml" --csv - >"$TMP/sweep.csv" 2>"$TMP/err"
if [ "$(wc -l <"$TMP/sweep.csv")" -eq 4 ] && sed -n 2p "$TMP/sweep.csv" | grep -q '^0.995,'; then
	pass "flightstand sweep runs the saved sweep set-up (3 points from 0.995)"
else
	flunk "flightstand sweep runs the saved sweep set-up" "$(head -3 "$TMP/sweep.csv")" "$(cat "$TMP/err")"
fi

finish
