#!/usr/bin/env bash
# test_tmux.sh - drives the real TUI in a real terminal (tmux, 100x30):
# edits M1 in the Model table (digits typed there and into the save
# prompt stay in the editor, not switching screens), runs, and reads on the Run screen the x0 peak
# to peak that `flightstand run --set vehicle.masses.M1.m=1.6` prints; reads
# the Routh right-half-plane count and the phase margin on the Stability
# screen and compares them with `flightstand routh` / `margins`; starts and
# cancels a long sweep without freezing; shrinks the window below 80x24 and
# back; quits with q, answers the prompt, and checks the exit status and
# that the terminal is clean.
#
# usage: tests/tui/test_tmux.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed, 0
# with "ok - ... skipped" lines when tmux is not installed.
set -u

if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$2
cd "$ROOT" || exit 2
if ! command -v tmux >/dev/null; then
	echo "ok - tui tmux: skipped: no tmux"
	exit 0
fi
command -v python3 >/dev/null || { echo "$0: python3 is needed" >&2; exit 2; }

TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-tmux.XXXXXX")
SOCK=fs-tui-test-$$
T() { tmux -L "$SOCK" "$@"; }
trap 'T kill-server 2>/dev/null; rm -rf "$TMP"' EXIT
PRESET=presets/kroeger-ch7.yaml
SET=vehicle.masses.M1.m=1.6

PANE=tui
. "$(dirname "$0")/tmux_lib.sh"
# same_digits SHOWN VALUE: VALUE rounded to SHOWN's significant digits
same_digits() {
	python3 - "$1" "$2" <<'EOF'
import sys
shown, value = sys.argv[1], float(sys.argv[2])
digits = len(shown.lstrip('-+').split('e')[0].replace('.', '').lstrip('0')) or 1
sys.exit(0 if float(f"{value:.{digits}g}") == float(shown) else 1)
EOF
}

cat >"$TMP/tmux.conf" <<'EOF'
set -g remain-on-exit on
set -g status off
EOF
T -f "$TMP/tmux.conf" new-session -d -s tui -x 100 -y 30 \
	"sh -c 'LC_ALL=C.UTF-8 \"$FS\" tui $PRESET; echo \$? > \"$TMP/rc\"'"

# --- Model: edit M1 ------------------------------------------------------
if wait_for "Masses" && T send-keys -t tui Right Enter && wait_for "^M1 m \[" &&
   T send-keys -t tui C-u "1.6" Enter && wait_for "M1 m .* = 1\.6" &&
   screen | grep -qE "^│1  M1 +1\.6 "; then
	pass "tui tmux: edit M1 to 1.6 in the Model table"
else
	flunk "tui tmux: edit M1 to 1.6 in the Model table" "$(dump_on_fail)"
fi

# --- digits type into the field being edited, never switch screens --------
# (4 and 7 are the Run and Live screens' keys when nothing is edited)
if T send-keys -t tui Enter && wait_for "^M1 m \[.*: 1\.6" &&
   T send-keys -t tui 4 7 && wait_for "^M1 m \[.*: 1\.647" &&
   screen | grep -q "Masses" && ! screen | grep -qE "Summary|Rig"; then
	pass "tui tmux: digits typed while a cell is edited go into it (no screen switch)"
else
	flunk "tui tmux: digits typed while a cell is edited go into it (no screen switch)" "$(dump_on_fail)"
fi
T send-keys -t tui Escape
if wait_for "edit cancelled" && screen | grep -qE "^│1  M1 +1\.6 "; then
	T send-keys -t tui C-s
	if wait_for "^save preset to: " && T send-keys -t tui 6 && wait_for "^save preset to: .*6" &&
	   screen | grep -q "Masses"; then
		pass "tui tmux: a digit typed into the save prompt stays in it"
	else
		flunk "tui tmux: a digit typed into the save prompt stays in it" "$(dump_on_fail)"
	fi
	T send-keys -t tui Escape
	wait_for "edit cancelled" >/dev/null
else
	flunk "tui tmux: Esc cancels the edit and keeps M1 at 1.6" "$(dump_on_fail)"
fi

# --- Run: x0 peak to peak ---------------------------------------------------
T send-keys -t tui F5
if wait_for "x0 p-p +[0-9]"; then
	shown=$(screen | sed -n 's/.*x0 p-p *\([-+0-9.e]*\).*/\1/p' | head -1)
	cli=$("$FS" run $PRESET --set $SET --json - |
	      python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["x0_pp"]))')
	if [ -n "$shown" ] && same_digits "$shown" "$cli"; then
		pass "tui tmux: Run screen x0 p-p $shown = flightstand run --set $SET ($cli)"
	else
		flunk "tui tmux: Run screen x0 p-p equals flightstand run" "screen '$shown', cli '$cli'"
	fi
else
	flunk "tui tmux: Run screen x0 p-p equals flightstand run" "$(dump_on_fail)"
fi

# --- e up one fine step re-runs at once --------------------------------------
T send-keys -t tui E
if wait_for "e = 0\.999 " && wait_for "set reference\.e=0\.999"; then
	shown=$(screen | sed -n 's/.*x0 p-p *\([-+0-9.e]*\).*/\1/p' | head -1)
	cli=$("$FS" run $PRESET --set $SET --set reference.e=0.999 --json - |
	      python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["x0_pp"]))')
	if same_digits "$shown" "$cli"; then
		pass "tui tmux: E re-runs with e = 0.999 (x0 p-p $shown)"
	else
		flunk "tui tmux: E re-runs with e = 0.999" "screen '$shown', cli '$cli'"
	fi
else
	flunk "tui tmux: E re-runs with e = 0.999" "$(dump_on_fail)"
fi
T send-keys -t tui e
wait_for "e = 0\.998 " >/dev/null

# --- Stability: Routh RHP count and a margin -------------------------------
T send-keys -t tui F7
if wait_for "RHP roots: [0-9]+"; then
	rhp=$(screen | sed -n 's/.*RHP roots: \([0-9]*\).*/\1/p' | head -1)
	cli=$("$FS" routh --preset $PRESET --set $SET |
	      sed -n 's/^first column: \([0-9]*\) sign changes.*/\1/p')
	if [ -n "$rhp" ] && [ "$rhp" = "$cli" ]; then
		pass "tui tmux: Stability screen Routh RHP count $rhp = flightstand routh"
	else
		flunk "tui tmux: Stability screen Routh RHP count = flightstand routh" "screen '$rhp', cli '$cli'"
	fi
	pm=$(screen | sed -n 's/.*PM \([-+0-9.e]*\) deg.*/\1/p' | head -1)
	cli=$("$FS" margins --preset $PRESET --set $SET |
	      sed -n 's/^smallest phase margin: \([-+0-9.e]*\) deg.*/\1/p')
	if [ -n "$pm" ] && [ -n "$cli" ] && same_digits "$pm" "$cli"; then
		pass "tui tmux: Stability screen phase margin $pm deg = flightstand margins ($cli)"
	else
		flunk "tui tmux: Stability screen phase margin = flightstand margins" "screen '$pm', cli '$cli'"
	fi
else
	flunk "tui tmux: Stability screen Routh RHP count" "$(dump_on_fail)"
	flunk "tui tmux: Stability screen phase margin"
fi

# --- Sweep: a long grid shows progress and cancels ---------------------------
T send-keys -t tui F6 Down Enter C-u "0.9:1.1:4000" Enter r
if wait_for "running on the core's threads|sweep cancelled|sweep done" &&
   T send-keys -t tui c && wait_for "sweep cancelled|sweep done" 20; then
	pass "tui tmux: a 4000-point sweep shows progress and cancels with c"
else
	flunk "tui tmux: a 4000-point sweep shows progress and cancels with c" "$(dump_on_fail)"
fi

# --- resize below 80x24 and back ---------------------------------------------
T resize-window -t tui -x 70 -y 20
if wait_for "terminal too small: 70x20"; then
	pass "tui tmux: at 70x20 it says the terminal is too small"
else
	flunk "tui tmux: at 70x20 it says the terminal is too small" "$(dump_on_fail)"
fi
T resize-window -t tui -x 100 -y 30
if wait_for "1 Model .*6 Stability" && ! screen | grep -q "too small"; then
	pass "tui tmux: back at 100x30 it draws the screens again"
else
	flunk "tui tmux: back at 100x30 it draws the screens again" "$(dump_on_fail)"
fi

# --- quit: asks (unsaved edits), y quits with 0, terminal clean -------------
T send-keys -t tui q
if wait_for "quit without saving\? \(y/n\)"; then
	pass "tui tmux: q with unsaved edits asks"
else
	flunk "tui tmux: q with unsaved edits asks" "$(dump_on_fail)"
fi
T send-keys -t tui y
i=0
while [ ! -s "$TMP/rc" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
rc=$(cat "$TMP/rc" 2>/dev/null)
if [ "$rc" = 0 ]; then
	pass "tui tmux: y quits with exit status 0"
else
	flunk "tui tmux: y quits with exit status 0" "exit status '${rc:-none}'"
fi
if ! screen | grep -qE "flightstand +1 Model|Summary|Routh"; then
	pass "tui tmux: the terminal is clean after quitting"
else
	flunk "tui tmux: the terminal is clean after quitting" "$(dump_on_fail)"
fi
exit $((failed > 0))
