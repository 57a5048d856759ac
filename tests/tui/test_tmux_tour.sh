#!/usr/bin/env bash
# test_tmux_tour.sh - `flightstand tour` in a real terminal (tmux, 100x30):
# walks every step of tour/kroeger.yaml with > (each step's bar, figure and
# screen), runs the Figure 7-14 e sweep on its step, steps e on the Run
# screen and saves it (Ctrl-S goes to the step's copy tour-06-...yaml in the
# working directory, with the new e), reads T = 0.0003 s on the eq. 8.2
# step, fires the live step on the sim rig paced (c, a, y, f), goes back
# with <, replays with T, leaves with Esc, opens the tour again from the
# help (? then t) and quits.  The shipped presets, models and tour are
# byte-identical afterwards (sha256sum before and after).
#
# usage: tests/tui/test_tmux_tour.sh path/to/flightstand SOURCE_ROOT
set -u
if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$(cd "$2" && pwd)
cd "$ROOT" || exit 2
if ! command -v tmux >/dev/null; then
	echo "ok - tui tour: skipped: no tmux"
	exit 0
fi
TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-tour.XXXXXX")
SOCK=fs-tui-tour-$$
T() { tmux -L "$SOCK" "$@"; }
trap 'T kill-server 2>/dev/null; rm -rf "$TMP"' EXIT

PANE=tour
. "$(dirname "$0")/tmux_lib.sh"
sums() { (cd "$ROOT" && sha256sum presets/* models/* tour/*); }
sums >"$TMP/before"

TOUR=$ROOT/tour/kroeger.yaml
N=$(grep -c "^ *- figure:" "$TOUR")
# the figures and screens of the steps, in order, as --list gives them
"$FS" tour "$TOUR" --list >"$TMP/list" || flunk "tui tour: tour --list" "$(cat "$TMP/list")"

cat >"$TMP/tmux.conf" <<'EOF2'
set -g remain-on-exit on
set -g status off
set -sg escape-time 0
EOF2
T -f "$TMP/tmux.conf" new-session -d -s tour -x 100 -y 30 -c "$TMP" \
	"sh -c 'TMPDIR=\"$TMP\" LC_ALL=C.UTF-8 \"$FS\" tour \"$TOUR\"; echo \$? > \"$TMP/rc\"'"

# step I's figure (from the list)
fig() { sed -nE "s/^ *$1  (.*[^ ]) {2,}.*/\1/p" "$TMP/list" | sed 's/  .*//'; }
scr() { awk -v n="$1" '$1 == n { getline; print $1; exit }' "$TMP/list"; }
esc() { printf '%s' "$1" | sed 's/[][\.*^$()+?{}|]/\\&/g'; }

walked=0
for ((i = 1; i <= N; i++)); do
	f=$(fig "$i"); s=$(scr "$i")
	[ "$i" -gt 1 ] && T send-keys -t tour '>'
	if ! wait_for "^ Tour $i/$N  $(esc "$f"):" 20; then
		flunk "tui tour: step $i ($f) shows its bar" "$(dump_on_fail)"
		break
	fi
	case $s in
	Run) wait_for "Summary" 20 ;;
	Sweep) wait_for "Sweep|params" 10 ;;
	Stabilizer) wait_for "Omega" 10 ;;
	Stability) wait_for "Routh" 20 ;;
	Live) wait_for "state +idle" 10 ;;
	esac || { flunk "tui tour: step $i shows the $s screen" "$(dump_on_fail)"; break; }
	case $i in
	5) # the e family: the sweep runs to its last row
		T send-keys -t tour r
		if wait_for "sweep done: 13 points" 60; then pass "tui tour: step 5 runs Figure 7-14's e sweep"
		else flunk "tui tour: step 5 runs Figure 7-14's e sweep" "$(dump_on_fail)"; fi ;;
	6) # e = 1.002 on Run; e steps it down, Ctrl-S saves the copy
		if wait_for "e = 1\.002" 10 && T send-keys -t tour e && wait_for "e = 1\.001 " 10 &&
		   T send-keys -t tour C-s && wait_for "tour-06-kroeger-ch7-step\.yaml" 5 &&
		   T send-keys -t tour Enter && wait_for "saved tour-06-kroeger-ch7-step\.yaml" 10 &&
		   grep -qE "e: 1\.001\b" "$TMP/tour-06-kroeger-ch7-step.yaml"; then
			pass "tui tour: step 6 edits e and saves it to its copy, tour-06-kroeger-ch7-step.yaml"
		else
			flunk "tui tour: step 6 edits e and saves its copy" "$(ls "$TMP")" "$(dump_on_fail)"
		fi ;;
	13) if wait_for "0\.0003" 10; then pass "tui tour: step 13 samples the loop at T = 0.0003 s"
	    else flunk "tui tour: step 13 samples at T = 0.0003 s" "$(dump_on_fail)"; fi ;;
	"$N") # live: paced, timing check off, arm, fire
		T send-keys -t tour c && wait_for "paced" 5
		T send-keys -t tour t && wait_for "timing OFF" 5
		T send-keys -t tour a
		if wait_for "\(y/n\)" 10 && T send-keys -t tour y && wait_for "state +ARMED: f fires" 30 &&
		   T send-keys -t tour f && wait_for "result +done" 60; then
			pass "tui tour: the live step fires on the sim rig, paced"
		else
			flunk "tui tour: the live step fires on the sim rig, paced" "$(dump_on_fail)"
		fi ;;
	esac
	walked=$i
done
[ "$walked" -eq "$N" ] && pass "tui tour: > walks all $N steps, each on its screen"

# the last step refuses >; < goes back, T replays it afresh, Esc leaves
T send-keys -t tour '>'
if wait_for "the last step of the tour" 5 && T send-keys -t tour '<' &&
   wait_for "^ Tour $((N - 1))/$N " 10 && T send-keys -t tour m &&
   T send-keys -t tour T && wait_for "^ Tour $((N - 1))/$N " 10 &&
   wait_for "tour step $((N - 1)) of $N" 10; then
	pass "tui tour: < goes back, T replays the step"
else
	flunk "tui tour: < goes back, T replays the step" "$(dump_on_fail)"
fi
T send-keys -t tour Escape
if wait_for "left the tour at step $((N - 1))" 5 && ! screen | grep -q "^ Tour "; then
	pass "tui tour: Esc leaves the tour"
else
	flunk "tui tour: Esc leaves the tour" "$(dump_on_fail)"
fi
T send-keys -t tour '?' t
if wait_for "^ Tour 1/$N " 10; then pass "tui tour: ? then t opens it again at step 1"
else flunk "tui tour: ? then t opens it" "$(dump_on_fail)"; fi
T send-keys -t tour q
for ((i = 0; i < 100; i++)); do [ -s "$TMP/rc" ] && break; sleep 0.05; done
if [ "$(cat "$TMP/rc" 2>/dev/null)" = 0 ]; then pass "tui tour: q quits, exit 0"
else flunk "tui tour: q quits" "rc '$(cat "$TMP/rc" 2>/dev/null)'" "$(dump_on_fail)"; fi

sums >"$TMP/after"
if cmp -s "$TMP/before" "$TMP/after"; then
	pass "tui tour: the shipped presets, models and tour are byte-identical after the walk"
else
	flunk "tui tour: shipped files unchanged" "$(diff "$TMP/before" "$TMP/after")"
fi
[ "$failed" -eq 0 ]
