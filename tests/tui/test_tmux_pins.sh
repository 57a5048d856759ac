#!/usr/bin/env bash
# test_tmux_pins.sh - overlaid runs on the Run screen in a real terminal
# (tmux, 100x30), Figure 7-14's way of showing the e family: pins three
# stand runs at e = 0.998, 0.997, 0.996 (P, e), and sees a three-entry
# legend and three series: in colour, three distinct colours in the legend
# and in the x0 strip (tmux capture-pane -e); under NO_COLOR, each pin's
# own glyph (o x #) in the strip beside the braille of the current run.
# D drops them.
#
# usage: tests/tui/test_tmux_pins.sh path/to/flightstand SOURCE_ROOT
set -u
if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
cd "$2" || exit 2
if ! command -v tmux >/dev/null; then
	echo "ok - tui pins: skipped: no tmux"
	exit 0
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-pins.XXXXXX")
# each phase on a tmux server of its own: a new session on the socket of a
# server still exiting can fail under load
PHASE=0
SOCK=fs-tui-pins-$$-0
T() { tmux -L "$SOCK" "$@"; }
trap 'for p in 1 2; do tmux -L fs-tui-pins-$$-$p kill-server 2>/dev/null; done; rm -rf "$TMP"' EXIT
PANE=pins
. "$(dirname "$0")/tmux_lib.sh"
cat >"$TMP/tmux.conf" <<'EOF2'
set -g remain-on-exit on
set -g status off
set -g default-terminal "screen-256color"
EOF2

LEGEND="^o e=0\.998 f=1  x e=0\.997 f=1  # e=0\.996 f=1  "
# pin_three ENV: a TUI with ENV, three pins, the legend on show
pin_three() {
	T kill-server 2>/dev/null
	PHASE=$((PHASE + 1))
	SOCK=fs-tui-pins-$$-$PHASE
	T -f "$TMP/tmux.conf" new-session -d -s pins -x 100 -y 30 \
		"sh -c '$1 LC_ALL=C.UTF-8 \"$FS\" tui presets/kroeger-ch7.yaml; echo \$? > \"$TMP/rc\"'"
	wait_for "4 Run" && T send-keys -t pins 4 && wait_for "Summary" 20 &&
	T send-keys -t pins P && wait_for "pinned e=0\.998 f=1 \(1 of 6" &&
	T send-keys -t pins e && wait_for "e = 0\.997 " && T send-keys -t pins P &&
	wait_for "pinned e=0\.997 f=1 \(2 of 6" &&
	T send-keys -t pins e && wait_for "e = 0\.996 " && T send-keys -t pins P &&
	wait_for "pinned e=0\.996 f=1 \(3 of 6" && T send-keys -t pins e &&
	wait_for "e = 0\.995 " && wait_for "$LEGEND"
}
# the x0 strip: the rows between " x0 [in]" and " F [lbf]", chart columns only
x0_strip() { awk '/^ x0 \[in\]/ {on = 1; next} /^ F \[lbf\]/ {on = 0} on' | cut -c11-70; }

# --- colour ------------------------------------------------------------------
if pin_three ""; then
	T capture-pane -e -p -t pins >"$TMP/esc"
	# the legend's entries, each with the SGR colour it is drawn in
	ncol=$(python3 - "$TMP/esc" <<'PY'
import re, sys
text = open(sys.argv[1], encoding="utf-8", errors="replace").read().split("\n")
row = next(l for l in text if re.sub(r"\x1b\[[0-9;]*m", "", l).startswith("o e=0.998"))
cols = set()
for m in re.finditer(r"((?:\x1b\[[0-9;]*m)+)([ox#]) e=", row):
    cols.add(m.group(1))
print(len(cols))
PY
)
	# distinct colours drawn in the x0 strip (pins and the current run)
	nstrip=$(python3 - "$TMP/esc" <<'PY'
import re, sys
lines = open(sys.argv[1], encoding="utf-8", errors="replace").read().split("\n")
plain = [re.sub(r"\x1b\[[0-9;]*m", "", l) for l in lines]
a = next(i for i, l in enumerate(plain) if l.startswith(" x0 [in]"))
b = next(i for i, l in enumerate(plain) if l.startswith(" F [lbf]"))
cols = set()
for l in lines[a + 1:b]:
    for m in re.finditer(r"\x1b\[([0-9;]*)m[^\x1b]*[\u2801-\u28ff]", l):
        cols.add(m.group(1))
print(len(cols))
PY
)
	if [ "$ncol" = 3 ] && [ "${nstrip:-0}" -ge 4 ]; then
		pass "tui pins: three pins at e = 0.998, 0.997, 0.996: a three-entry legend in 3 colours, $nstrip colours in the x0 strip"
	else
		flunk "tui pins: three pins in colour" "legend colours '$ncol', strip colours '$nstrip'" "$(dump_on_fail)"
	fi
	T send-keys -t pins D
	if wait_for "dropped 3 pinned runs" && ! screen | grep -qE "$LEGEND"; then
		pass "tui pins: D drops the three"
	else
		flunk "tui pins: D drops the three" "$(dump_on_fail)"
	fi
else
	flunk "tui pins: three pins in colour" "$(dump_on_fail)"
fi

# --- NO_COLOR: glyphs --------------------------------------------------------
if pin_three "NO_COLOR=1"; then
	strip=$(screen | x0_strip)
	missing=""
	for g in o x '#'; do printf '%s' "$strip" | grep -qF -- "$g" || missing="$missing $g"; done
	if [ -z "$missing" ] && screen | grep -qE "${LEGEND}braille now" &&
	   printf '%s' "$strip" | python3 -c 'import sys; sys.exit(0 if any(0x2801 <= ord(c) <= 0x28ff for c in sys.stdin.read()) else 1)'; then
		pass "tui pins: under NO_COLOR the three pins are drawn as o, x, # beside the braille of the current run, legend 'o ... x ... # ... braille now'"
	else
		flunk "tui pins: under NO_COLOR each pin its glyph" "missing:$missing" "$(dump_on_fail)"
	fi
else
	flunk "tui pins: NO_COLOR" "$(dump_on_fail)"
fi
T send-keys -t pins q
sleep 0.3
T send-keys -t pins y 2>/dev/null
[ "$failed" -eq 0 ]
