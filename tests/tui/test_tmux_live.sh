#!/usr/bin/env bash
# test_tmux_live.sh - the Live screen (docs/live-protocol.md) in a real terminal (tmux,
# 100x30) on the sim rig: a asks before arming and n cancels; y arms
# (warm-up, arming checks) and holds at the fire gate; f fires; two
# captures during the firing differ and the charts have points; after it
# the summary shows the x0 peak to peak that `flightstand live --backend
# sim --free-run` gives for the same preset (the sim rig runs in lock-step:
# the same firing whatever the clock does) and the log's path, and
# `flightstand log` finds all the firing's samples there; a second firing
# aborted with x trips on the operator's abort from the TUI and ramps to
# hold (the state and trip lines say so, and the log's reason is
# abort_tui, not a signal's abort, its final state safe and its largest
# command step within the rate limit); after arming the status line says
# armed; a rate whose sampled loop is unstable is refused to arm with the
# margins' reason on screen.  Before the terminal cases, without tmux: a
# scripted firing (--keys: 7 c a y f) ends the same way five times (the
# script waits for the firing after f rather than racing it).
#
# The machine running the tests is shared and loaded, so the screen's
# timing check is turned off (t) and the preset's overrun policy set to
# tolerate: the loop still runs on the clock and counts its overruns, but
# the test does not depend on this machine meeting a 50 us deadline.
#
# usage: tests/tui/test_tmux_live.sh path/to/flightstand SOURCE_ROOT
# Prints "ok - NAME" / "not ok - NAME" per case; exits 1 if any failed, 0
# with an "ok - ... skipped" line when tmux is not installed.
set -u

if [ $# -ne 2 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
ROOT=$2
cd "$ROOT" || exit 2

# --- scripted: after f the script waits for the firing; five runs agree ------
SCR=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-live-keys.XXXXXX")
printf '7\nc\na\ny\nf\nwait\n' >"$SCR/fire.keys"
firing_box() { sed -n '19,24p' "$1" | python3 -c 'import sys; [print(l.rstrip("\n")[72:99].rstrip()) for l in sys.stdin]'; }
same=0
for i in 1 2 3 4 5; do
	TMPDIR=$SCR "$FS" tui presets/kroeger-ch7-live.yaml --set live.duration=0.2 \
		--set live.overrun_policy=tolerate --size 100x30 --keys "$SCR/fire.keys" \
		--dump "$SCR/dump.$i" 2>"$SCR/err.$i" || break
	firing_box "$SCR/dump.$i" >"$SCR/box.$i"
	grep -qE "result +done" "$SCR/box.$i" && cmp -s "$SCR/box.1" "$SCR/box.$i" && same=$((same + 1))
done
if [ "$same" = 5 ]; then
	echo "ok - tui live scripted: 7 c a y f fires to the end, 5 of 5 runs the same ($(grep 'x0 p-p' "$SCR/box.1" | tr -s ' '))"
else
	echo "not ok - tui live scripted: 5 runs of 7 c a y f end done and the same ($same did)"
	for i in 1 2 3 4 5; do [ -f "$SCR/box.$i" ] && sed "s/^/#   $i: /" "$SCR/box.$i"; done
	failed_scripted=1
fi
rm -rf "$SCR"

if ! command -v tmux >/dev/null; then
	echo "ok - tui live tmux: skipped: no tmux"
	exit "${failed_scripted:-0}"
fi
command -v python3 >/dev/null || { echo "$0: python3 is needed" >&2; exit 2; }
export LC_ALL=C.UTF-8 # sed and grep count characters (frames, braille)

TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-tui-live.XXXXXX")
# Each phase gets a tmux server of its own: a new session on the socket of
# a server still exiting after its last session was killed fails with
# "server exited unexpectedly" on a loaded machine.
phase=0
SOCK=fs-tui-live-$$-$phase
T() { tmux -L "$SOCK" "$@"; }
new_server() { T kill-server 2>/dev/null; phase=$((phase + 1)); SOCK=fs-tui-live-$$-$phase; }
trap 'T kill-server 2>/dev/null; rm -rf "$TMP"' EXIT
PRESET=presets/kroeger-ch7-live.yaml

PANE=live
. "$(dirname "$0")/tmux_lib.sh"
# cols FROM TO: characters FROM..TO (1-based) of every line (cut -c counts
# bytes, and the frames and braille cells are three bytes each)
cols() { python3 -c 'import sys; a, b = int(sys.argv[1]), int(sys.argv[2]); [print(l.rstrip("\n")[a - 1:b]) for l in sys.stdin]' "$1" "$2"; }
# the log's path as the Firing box shows it: the lines after "log:", joined
shown_log() { screen | cols 73 99 | sed -n '/^log:/,$p' | sed '1d' | sed '/^ *$/q' | tr -d ' \n'; }
same_digits() {
	python3 - "$1" "$2" <<'EOF'
import sys
shown, value = sys.argv[1], float(sys.argv[2])
digits = len(shown.lstrip('-+').split('e')[0].replace('.', '').lstrip('0')) or 1
sys.exit(0 if float(f"{value:.{digits}g}") == float(shown) else 1)
EOF
}
json_py() { python3 -c "import json,sys; d=json.load(open('$TMP/j')); print($1)"; }

cat >"$TMP/tmux.conf" <<'EOF'
set -g remain-on-exit on
set -g status off
set -sg escape-time 0
EOF
start_tui() { # start_tui NAME ARGS...: a TUI in session "live"
	new_server
	T -f "$TMP/tmux.conf" new-session -d -s live -x 100 -y 30 \
		"sh -c 'TMPDIR=\"$TMP\" LC_ALL=C.UTF-8 \"$FS\" tui $*; echo \$? > \"$TMP/rc\"'"
	wait_for "7 Live" && T send-keys -t live 7 && wait_for "state +idle"
}

DUR=6 # s: room for two captures during the firing on a loaded machine
start_tui $PRESET --set live.overrun_policy=tolerate --set live.duration=$DUR || flunk "tui live: the Live screen opens" "$(dump_on_fail)"
T send-keys -t live t
wait_for "timing OFF" >/dev/null

# --- a asks; n cancels -------------------------------------------------------
T send-keys -t live a
if wait_for "arm the stand on sim at 20000 Hz for a $DUR s firing\? \(y/n\)"; then
	T send-keys -t live n
	if wait_for "cancelled" && screen | grep -qE "state +idle"; then
		pass "tui live: a asks before arming and n leaves the stand idle"
	else
		flunk "tui live: n cancels arming" "$(dump_on_fail)"
	fi
else
	flunk "tui live: a asks before arming" "$(dump_on_fail)"
fi

# --- y arms (warm-up, checks) and holds at the fire gate ---------------------
T send-keys -t live a
wait_for "\(y/n\)" >/dev/null
T send-keys -t live y
if wait_for "state +ARMED: f fires" 20 && wait_for "session 1 armed: f fires"; then
	pass "tui live: y arms: warm-up and arming checks pass, held at the fire gate, the status line says armed"
else
	flunk "tui live: y arms and holds at the fire gate" "$(dump_on_fail)"
fi

# --- f fires; the charts move -------------------------------------------------
# two captures taken while the state line says FIRING: the first once the
# charts have points, the second once they differ from it (polled, not
# slept: the machine may be loaded)
# the strip charts of a capture: rows 2..17 right of the left column
charts_of() { sed -n '2,17p' <<<"$1" | sed 's/^.\{41\}//'; }
# braille cells with dots (U+2801 .. U+28FF) in them
points_of() { grep -oP '[\x{2801}-\x{28FF}]' <<<"$1" | wc -l; }
firing_capture() { # firing_capture NOT_THIS: charts during the firing, with points, unlike NOT_THIS
	local i c
	for ((i = 0; i < 400; i++)); do
		c=$(screen)
		if grep -qE "state +FIRING" <<<"$c"; then
			c=$(charts_of "$c")
			[ "$c" != "$1" ] && [ "$(points_of "$c")" -gt 0 ] && { printf '%s' "$c"; return 0; }
		fi
		sleep 0.02
	done
	return 1
}
T send-keys -t live f
if wait_for "state +FIRING" 10 && a=$(firing_capture "") && b=$(firing_capture "$a"); then
	pa=$(points_of "$a")
	pb=$(points_of "$b")
	pass "tui live: f fires and the strip charts move ($pa, then $pb braille cells with points, both during the firing)"
else
	flunk "tui live: f fires and the strip charts move during the firing" "$(dump_on_fail)"
fi

# --- the summary and the log after the firing ---------------------------------
if wait_for "result +done" 40 && wait_for "firing done"; then
	shown=$(screen | sed -n 's/.*x0 p-p *\([-+0-9.e]*\) .*/\1/p' | head -1)
	cli=$("$FS" live $PRESET --backend sim --free-run --set live.duration=$DUR --json - 2>/dev/null |
	      python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["x0_pp"]))')
	if [ -n "$shown" ] && [ -n "$cli" ] && same_digits "$shown" "$cli"; then
		pass "tui live: the summary's x0 p-p $shown = flightstand live --backend sim --free-run ($cli)"
	else
		flunk "tui live: the summary's x0 p-p = flightstand live" "screen '$shown', cli '$cli'" "$(dump_on_fail)"
	fi
	# the log's path: the Firing box's lines after "log:", joined
	log=$(shown_log)
	if [ -n "$log" ] && [ -f "$log" ] && "$FS" log "$log" --json "$TMP/j" >/dev/null 2>&1 &&
	   [ "$(json_py "d['state'], d['firing_samples'], d['lost_samples'], len(d['trips'])")" = "done $((DUR * 20000 + 1)) 0 0" ]; then
		pass "tui live: the log's path is shown and flightstand log finds the $((DUR * 20000 + 1)) samples there"
	else
		flunk "tui live: the log's path is shown and the log holds the firing" "path '$log'" "$(dump_on_fail)"
	fi
else
	flunk "tui live: the summary appears after the firing" "$(dump_on_fail)"
	flunk "tui live: the log's path is shown"
fi

# --- a second firing, aborted: trip on abort, ramp to hold -------------------
T send-keys -t live a
wait_for "\(y/n\)" >/dev/null
T send-keys -t live y
wait_for "state +ARMED: f fires" 20 >/dev/null
T send-keys -t live f
if wait_for "state +FIRING" 10 && sleep 0.4 && T send-keys -t live x &&
   wait_for "state +TRIPPED, safe at hold" 10 && wait_for "trip +abort_tui: ramped to hold" &&
   wait_for "│abort +TRIPPED"; then
	pass "tui live: x aborts the second firing: tripped on the TUI's abort, ramped to hold, safe"
else
	flunk "tui live: x aborts the second firing with a ramp to hold" "$(dump_on_fail)"
fi
log=$(shown_log)
step=$(python3 -c "print(10 / 20000)") # live.rate_limit / live.rate, in per period
if [ -n "$log" ] && "$FS" log "$log" --json "$TMP/j" >/dev/null 2>&1 &&
   [ "$(json_py "d['trips'][0]['reason'], d['state']")" = "abort_tui safe" ] &&
   [ "$(json_py "d['max_cmd_step'] <= $step * (1 + 1e-9)")" = True ]; then
	pass "tui live: the aborted firing's log says abort_tui (the operator's abort from the TUI), ends safe, never stepped beyond $step in a period"
else
	flunk "tui live: the aborted firing's log says abort and ramp" "path '$log'" \
		"$(cat "$TMP/j" 2>/dev/null)" "$(dump_on_fail)"
fi
[ -n "${FS_TUI_LIVE_CAPTURE:-}" ] && screen >"$FS_TUI_LIVE_CAPTURE"

# --- c: the same firing on paced simulated time (a demonstration) -------------
# the sim rig runs in lock-step, so the paced firing is the free-running
# one; the latency box has no real-time latency to show
T send-keys -t live c
wait_for "rate +20000 Hz, $DUR s, paced \(c\)" >/dev/null
T send-keys -t live a
wait_for "\(y/n\)" >/dev/null
T send-keys -t live y
wait_for "state +ARMED: f fires" 20 >/dev/null
T send-keys -t live f
if wait_for "state +FIRING" 10 && wait_for "no real-time latency" &&
   wait_for "result +done" 40 && wait_for "firing done"; then
	shown=$(screen | sed -n 's/.*x0 p-p *\([-+0-9.e]*\) .*/\1/p' | head -1)
	[ -n "${cli:-}" ] || cli=$("$FS" live $PRESET --backend sim --free-run --set live.duration=$DUR --json - 2>/dev/null |
	      python3 -c 'import json,sys; print(repr(json.load(sys.stdin)["x0_pp"]))')
	if [ -n "$shown" ] && same_digits "$shown" "$cli"; then
		pass "tui live: c paces the firing on simulated time: x0 p-p $shown, the free-running firing's"
	else
		flunk "tui live: the paced firing is the free-running one" "screen '$shown', cli '$cli'" "$(dump_on_fail)"
	fi
else
	flunk "tui live: c paces a firing to its end" "$(dump_on_fail)"
fi

# --- quit: y leaves with 0 ----------------------------------------------------
T send-keys -t live q
i=0
while [ ! -s "$TMP/rc" ] && [ $i -lt 100 ]; do sleep 0.05; i=$((i + 1)); done
if [ "$(cat "$TMP/rc" 2>/dev/null)" = 0 ]; then
	pass "tui live: q quits with exit status 0"
else
	flunk "tui live: q quits with exit status 0" "exit status '$(cat "$TMP/rc" 2>/dev/null)'"
fi

# --- a rate whose sampled loop is unstable: refused, the reason shown --------
rm -f "$TMP/rc"
start_tui $PRESET --set live.rate=12000 --set live.computer=held || true
T send-keys -t live t a
wait_for "\(y/n\)" >/dev/null
T send-keys -t live y
if wait_for "state +not fired \(refused\)" 20 && wait_for "│margins: the sampled loop" &&
   screen | grep -q "not fired: margins"; then
	pass "tui live: at 12 kHz arming is refused with the margins' reason on screen"
else
	flunk "tui live: at 12 kHz arming is refused with the margins' reason" "$(dump_on_fail)"
fi
T send-keys -t live q

# --- without SCHED_FIFO: the screen says so, with the reason ------------------
# (the reason is the core's note, long: the status line's two rows above it)
# As root the loop gets SCHED_FIFO; run the TUI as nobody (setpriv) so that it
# is refused, as it is for a user without CAP_SYS_NICE or an rtprio limit.
wrap=
if [ "$(id -u)" = 0 ] && command -v setpriv >/dev/null; then
	wrap="setpriv --reuid=65534 --regid=65534 --clear-groups"
	mkdir -m 1777 "$TMP/nobody" && chmod 755 "$TMP"
fi
new_server
T -f "$TMP/tmux.conf" new-session -d -s live -x 100 -y 30 \
	"sh -c 'TMPDIR=\"$TMP/nobody\" LC_ALL=C.UTF-8 $wrap \"$FS\" tui $PRESET --set live.duration=0.2'"
if wait_for "7 Live" && T send-keys -t live 7 t a && wait_for "\(y/n\)" &&
   T send-keys -t live y && wait_for "thread +(normal|SCHED_FIFO)" 20; then
	if screen | grep -qE "thread +SCHED_FIFO"; then
		pass "tui live: no SCHED_FIFO note: skipped: this user is granted SCHED_FIFO"
	elif screen | grep -qE "thread +normal, SCHED_FIFO refused" &&
	     wait_for "loop thread: " &&
	     screen | sed -n '28,29p' | sed 's/^ //' | tr -d '\n' | grep -q "SCHED_FIFO refused (Operation not permitted)"; then
		pass "tui live: without SCHED_FIFO the Rig box and the status line say why (a normal thread)"
	else
		flunk "tui live: without SCHED_FIFO the screen says why" "$(dump_on_fail)"
	fi
else
	flunk "tui live: without SCHED_FIFO the screen says why" "$(dump_on_fail)"
fi
T send-keys -t live x q
exit $((failed > 0 || ${failed_scripted:-0}))
