#!/usr/bin/env bash
# test_udp.sh - live mode over the wire (docs/live-protocol.md): `flightstand live
# --backend udp:HOST:PORT` against `flightstand rig` in a separate process
# on loopback.
#   - lock-step over UDP gives the same firing as the in-process sim rig
#     (docs/live-protocol.md: same physics, same order of operations): the
#     x0 command of every firing sample bit for bit, and x0_pp, F_max and
#     the T_ind error within 1e-9 relative, at 20 kHz (the issue asks for
#     5 kHz or more; Figure 7-15's sampled loop needs more than 17 kHz,
#     docs/live.md);
#   - every fault the rig injects is counted as the protocol says (the
#     rig's injection log is the reference) and handled: ridden through
#     (drops, duplicates, reordering, corruption, delay) or tripped (a run
#     of drops, NaN, a frozen or dead rig within live.stale_periods, a
#     force spike beyond live.force_limit), the log names the trip, and the
#     command never steps (every |dx0_cmd| within rate_limit x period);
#   - only loopback is bound by default.
# Every loop is bounded: the rig exits after one session or --idle-timeout,
# and the computer's lock-step wait is bounded by wait_us.
#
# usage: tests/cli/test_udp.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" udp "$@"
RIG_PID=""
cleanup() {
	[ -n "$RIG_PID" ] && kill "$RIG_PID" 2>/dev/null
	rm -rf "$TMP"
}
trap cleanup EXIT
# json_py FILE EXPR: EXPR on the JSON in FILE (bound to d).
json_py() { python3 -c "import json,sys; d=json.load(open('$1')); print($2)"; }

P=presets/kroeger-ch7-live.yaml
# The lock-step wait of the fault tests: long enough that a loaded
# machine seldom misses an answer (a missed one arrives in the next cycle
# and counts as late, not lost); the tests that compare with the sim bit
# for bit use --free-run's default of 200 ms.
WAIT=,wait_us=20000

# start_rig NAME ARGS...: the rig on 127.0.0.1, any free port, in the
# background; sets PORT (empty if it did not come up in 5 s).
start_rig() {
	local name=$1
	shift
	"$FS" rig --listen 127.0.0.1:0 $P --idle-timeout 20 --log "$TMP/$name.inj" "$@" \
		>"$TMP/$name.rig" 2>&1 &
	RIG_PID=$!
	PORT=""
	for _ in $(seq 100); do
		PORT=$(sed -n 's/^rig: listening on 127\.0\.0\.1:\([0-9]*\) .*/\1/p' "$TMP/$name.rig")
		[ -n "$PORT" ] && break
		sleep 0.05
	done
}
# wait_rig: the rig's exit code into rig_rc.
wait_rig() {
	wait "$RIG_PID"
	rig_rc=$?
	RIG_PID=""
}
# firing NAME RIG-ARGS...: a 0.08 s lock-step firing at 20 kHz (after a
# 0.01 s warm-up) against a rig with RIG-ARGS; rc, $TMP/NAME.json, NAME.log, NAME.inj, NAME.csv.
firing() {
	local name=$1
	shift
	start_rig "$name" --lockstep "$@"
	if [ -z "$PORT" ]; then
		rc=99
		return
	fi
	"$FS" live $P --backend "udp:127.0.0.1:$PORT$WAIT" --free-run --duration 0.08 \
		--set live.warmup=0.01 $RIDE --json "$TMP/$name.json" --log "$TMP/$name.log" >"$TMP/$name.out" 2>"$TMP/$name.err"
	rc=$?
	wait_rig
	"$FS" log "$TMP/$name.log" --csv "$TMP/$name.csv" --json "$TMP/$name.logj" >/dev/null 2>&1
}
# counter NAME KEY: a udp counter of the computer's report.
counter() {
	json_py "$TMP/$1.json" "__import__('re').search(r'(\d+) $2', d['rig_report']).group(1)"
}
# injected NAME KIND: lines of that kind in the rig's injection log, less
# those on the rig's last two samples: the last is its answer to the
# computer's last command, which the computer never reads, and a fault on
# the one before is seen only through the last (a drop is a gap only when
# a later sample comes; a reordered one goes after it; a duplicate that
# misses the final read is never read).
# A corrupted datagram is seen as it arrives, so for corrupt only the last
# sample is left out: one corrupted on the one before is read and counted
# (that case made the counts differ by one, about one run in thirty).
injected() {
	local last skip=1
	[ "$2" = corrupt ] && skip=0
	last=$(sed -n 's/.*; \([0-9]*\) samples sent.*/\1/p' "$TMP/$1.rig")
	awk -v k="$2" -v last="$last" -v skip="$skip" '$3 == k && $2 + skip < last + 0 {n++} END {print n + 0}' "$TMP/$1.inj"
}
# ramp_ok NAME: every firing and ramp |dx0_cmd| within rate_limit * period
# (10 in/s at 20 kHz), from the log's CSV.
ramp_ok() {
	python3 - "$TMP/$1.csv" <<'PY'
import csv, sys
x = [float(r['x0_cmd']) for r in csv.DictReader(open(sys.argv[1]))]
big = max((abs(b - a) for a, b in zip(x, x[1:])), default=0)
if not x or big > 10 / 20000 * (1 + 1e-9):
    print("largest |dx0_cmd| %g over %d cycles" % (big, len(x)))
PY
}
# trip_is NAME REASON: the live log's first trip.
trip_is() {
	local got
	got=$(json_py "$TMP/$1.logj" "d['trips'][0]['reason'] if d['trips'] else 'none'" 2>&1)
	[ "$got" = "$2" ] || echo "the log's trip is $got, want $2"
}

# --- lock-step over UDP = the in-process sim rig --------------------------
"$FS" live $P --backend sim --free-run --duration 0.3 --json "$TMP/sim.json" \
	--log "$TMP/sim.log" >/dev/null 2>&1
src=$?
start_rig same --lockstep
"$FS" live $P --backend "udp:127.0.0.1:$PORT" --free-run --duration 0.3 \
	--json "$TMP/same.json" --log "$TMP/same.log" >"$TMP/same.out" 2>&1
rc=$?
wait_rig
why=""
[ "$src" -eq 0 ] && [ "$rc" -eq 0 ] && [ "$rig_rc" -eq 0 ] || why="exit sim $src, udp $rc, rig $rig_rc: $(head -c 300 "$TMP/same.out")"
if [ -z "$why" ]; then
	"$FS" log "$TMP/sim.log" --csv "$TMP/sim.csv" >/dev/null 2>&1
	"$FS" log "$TMP/same.log" --csv "$TMP/same.csv" >/dev/null 2>&1
	why=$(python3 - "$TMP/sim.json" "$TMP/same.json" "$TMP/sim.csv" "$TMP/same.csv" <<'PY'
import csv, json, sys
a, b = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
bad = ["%s %r vs %r" % (k, a[k], b[k]) for k in ("x0_pp", "F_max", "T_ind_err_max",
       "T_ind_err_rel") if not abs(a[k] - b[k]) <= 1e-9 * abs(a[k])]
def cmd(p):
    return [r['x0_cmd'] for r in csv.DictReader(open(p)) if int(r['flags']) & 64]
x, y = cmd(sys.argv[3]), cmd(sys.argv[4])
if len(x) != 6001 or x != y:
    bad.append("x0_cmd: %d vs %d firing samples, first difference at %s" % (len(x),
               len(y), next((i for i, (p, q) in enumerate(zip(x, y)) if p != q), None)))
print("; ".join(bad))
PY
)
fi
if [ -z "$why" ]; then pass "udp: lock-step firing over loopback at 20 kHz equals the sim backend (x0_cmd bit for bit over 6001 samples; x0_pp, F_max, T_ind error within 1e-9)"; else flunk "udp: lock-step = sim" "$why"; fi

why=$(json_py "$TMP/same.json" "'' if all(' 0 ' + k in ' ' + d['rig_report'] for k in ('lost','duplicate','reordered','late','corrupt','malformed')) else d['rig_report']")
if [ -z "$why" ]; then pass "udp: a clean lock-step run counts no anomaly"; else flunk "udp: clean counters" "$why"; fi

# --- each injected fault --------------------------------------------------
# The faults that are ridden through run with live.stale_periods 40 (RIDE):
# in lock-step every drop, corrupted or reordered sample costs the computer
# one stale period by construction (a held sample goes out only after the
# next, which needs the computer's next command, so it first waits out
# wait_us), and on a loaded machine the rig process (SCHED_FIFO one below
# the loop, or a normal one) is now and then kept off both CPUs by other
# sessions' loops catching up at priority 80: four waits of 20 ms in a row
# then trip stale though nothing was lost.  Their subject is the counting;
# the stale trip has its own cases below (a run of drops, a freeze, a
# death), at the default of 4.
RIDE="--set live.stale_periods=40"
firing drop --drop 0.02
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/drop.err")"
[ -z "$why" ] && { inj=$(injected drop drop); got=$(counter drop lost); [ "$inj" -ge 10 ] && [ "$got" = "$inj" ] || why="lost $got, injected $inj"; }
[ -z "$why" ] && why=$(ramp_ok drop)
if [ -z "$why" ]; then pass "udp: 2 % drops ($inj in the rig's log) counted as lost ($got) and ridden through (held last value, the firing completes)"; else flunk "udp: 2 % drops" "$why"; fi

RIDE="" firing run --drop-run 0.05:6
why=""
[ "$rc" -eq 4 ] || why="exit $rc, want 4"
[ -z "$why" ] && why=$(trip_is run stale)
[ -z "$why" ] && why=$(json_py "$TMP/run.json" "'' if 0.05 <= d['trips'][0]['t'] <= 0.05 + 4 / 20000 + 1e-9 else 'trip at %r' % d['trips'][0]['t']")
[ -z "$why" ] && why=$(ramp_ok run)
if [ -z "$why" ]; then pass "udp: 6 drops in a row (more than live.stale_periods 4) trip stale within 4 periods, the log says stale, the command ramps"; else flunk "udp: a run of drops" "$why"; fi

firing dup --duplicate 0.03
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && { inj=$(injected dup duplicate); got=$(counter dup duplicate); [ "$inj" -ge 10 ] && [ "$got" = "$inj" ] || why="duplicate $got, injected $inj"; }
[ -z "$why" ] && [ "$(counter dup lost)" != 0 ] && why="lost $(counter dup lost)"
if [ -z "$why" ]; then pass "udp: duplicated samples ($inj) discarded by sequence number, each counted"; else flunk "udp: duplicates" "$why"; fi

firing reo --reorder 0.03
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && { inj=$(injected reo reorder); got=$(counter reo reordered); [ "$inj" -ge 10 ] && [ "$got" = "$inj" ] || why="reordered $got, injected $inj"; }
[ -z "$why" ] && [ "$(counter reo lost)" != 0 ] && why="lost $(counter reo lost) (a reordered sample arrives: not lost)"
if [ -z "$why" ]; then pass "udp: reordered samples ($inj) discarded by sequence number, counted, none counted lost"; else flunk "udp: reordering" "$why"; fi

firing bad --corrupt 0.03
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && { inj=$(injected bad corrupt); got=$(( $(counter bad corrupt) + $(counter bad malformed) )); [ "$inj" -ge 10 ] && [ "$got" = "$inj" ] && [ "$(counter bad corrupt)" -gt 0 ] || why="corrupt+malformed $got, injected $inj"; }
if [ -z "$why" ]; then pass "udp: corrupted samples ($inj, one bit flipped) fail the CRC-32 (or the header check) and are discarded, each counted"; else flunk "udp: corruption" "$why"; fi

RIDE=""
WAIT="" firing late --delay 300:200
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && why=$(python3 - "$TMP/sim.csv" "$TMP/late.csv" <<'PY'
import csv, sys
def cmd(p, n):
    return [r['x0_cmd'] for r in csv.DictReader(open(p)) if int(r['flags']) & 64][:n]
a, b = cmd(sys.argv[1], 1601), cmd(sys.argv[2], 1601)
if len(b) != 1601 or a != b:
    print("%d samples; differs from the sim at %s" % (len(b), next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), None)))
PY
)
if [ -z "$why" ]; then pass "udp: samples delayed 300-500 us: lock-step waits for them and the firing equals the sim's bit for bit"; else flunk "udp: delay" "$why"; fi

firing nan --nan-at 0.05
why=""
[ "$rc" -eq 4 ] || why="exit $rc, want 4"
[ -z "$why" ] && why=$(trip_is nan nonfinite)
[ -z "$why" ] && why=$(json_py "$TMP/nan.json" "'' if abs(d['trips'][0]['t'] - 0.05) < 1e-9 else 'trip at %r' % d['trips'][0]['t']")
[ -z "$why" ] && why=$(ramp_ok nan)
if [ -z "$why" ]; then pass "udp: F = NaN from t = 0.05 s trips nonfinite on that sample, the log says so, the command ramps"; else flunk "udp: NaN" "$why"; fi

firing frz --freeze-at 0.05
why=""
[ "$rc" -eq 4 ] || why="exit $rc, want 4"
[ -z "$why" ] && why=$(trip_is frz stale)
[ -z "$why" ] && why=$(json_py "$TMP/frz.json" "'' if 0.05 <= d['trips'][0]['t'] <= 0.05 + 4 / 20000 + 1e-9 else 'trip at %r' % d['trips'][0]['t']")
[ -z "$why" ] && [ "$(counter frz duplicate)" -lt 1 ] && why="the frozen frames were not counted as duplicates"
[ -z "$why" ] && why=$(ramp_ok frz)
if [ -z "$why" ]; then pass "udp: a rig frozen at 0.05 s (sequence number stuck) trips stale within 4 periods, the log says stale, the command ramps"; else flunk "udp: freeze" "$why"; fi

firing die --die-at 0.05
why=""
[ "$rc" -eq 4 ] || why="exit $rc, want 4"
[ -z "$why" ] && grep -q "died at firing time 0.050000 s" "$TMP/die.rig" || why="${why:-the rig did not say it died: $(cat "$TMP/die.rig")}"
[ -z "$why" ] && why=$(trip_is die stale)
[ -z "$why" ] && why=$(json_py "$TMP/die.json" "'' if 0.05 <= d['trips'][0]['t'] <= 0.05 + 4 / 20000 + 1e-9 else 'trip at %r' % d['trips'][0]['t']")
[ -z "$why" ] && why=$(ramp_ok die)
if [ -z "$why" ]; then pass "udp: a rig that dies at 0.05 s (the process exits) trips stale within 4 periods, the log says stale, the command ramps"; else flunk "udp: die" "$why"; fi

firing spk --force-spike 0.05:8000
why=""
[ "$rc" -eq 4 ] || why="exit $rc, want 4"
[ -z "$why" ] && why=$(trip_is spk force)
[ -z "$why" ] && why=$(json_py "$TMP/spk.json" "'' if abs(d['trips'][0]['t'] - 0.05) < 1e-9 and d['trips'][0]['F'] > 6000 else 'trip %r' % d['trips'][0]")
[ -z "$why" ] && why=$(ramp_ok spk)
if [ -z "$why" ]; then pass "udp: a force spike of +8000 lbf at 0.05 s (beyond live.force_limit 6000) trips force on that sample, the command ramps"; else flunk "udp: force spike" "$why"; fi

# --- loopback only by default --------------------------------------------
start_rig bind --lockstep
"$FS" live $P --backend "udp:127.0.0.1:$PORT" --free-run --duration 1 >"$TMP/bind.out" 2>&1 &
LIVE_PID=$!
sock=""
for _ in $(seq 100); do
	# the computer's socket is the one connected to the rig's port
	sock=$(ss -H -u -a -n 2>/dev/null | awk -v p="127.0.0.1:$PORT" '$5 == p {print $4}')
	[ -n "$sock" ] && break
	sleep 0.05
done
rsock=$(ss -H -u -a -n 2>/dev/null | awk -v p=":$PORT" 'substr($4, length($4) - length(p) + 1) == p {print $4}')
kill -TERM "$LIVE_PID" 2>/dev/null
wait "$LIVE_PID"
wait_rig
why=""
case "$sock" in 127.0.0.1:*) ;; *) why="the computer's socket is bound to '$sock'" ;; esac
case "$rsock" in 127.0.0.1:*) ;; *) why="$why; the rig's socket is '$rsock'" ;; esac
if [ -z "$why" ]; then pass "udp: by default the computer binds $sock and the rig $rsock, loopback only (ss)"; else flunk "udp: loopback only" "$why"; fi

# --- bad input -----------------------------------------------------------
"$FS" live $P --backend udp:nowhere >"$TMP/o" 2>&1
rc=$?
"$FS" rig --listen 127.0.0.1:99999 $P >"$TMP/o2" 2>&1
rc2=$?
if [ "$rc" -eq 2 ] && grep -q "HOST:PORT" "$TMP/o" && [ "$rc2" -eq 2 ] && grep -q -- "--listen" "$TMP/o2"; then
	pass "udp: a bad address is bad input (exit 2) naming the option"
else
	flunk "udp: bad address" "live exit $rc: $(cat "$TMP/o")" "rig exit $rc2: $(cat "$TMP/o2")"
fi
"$FS" live $P --backend udp:127.0.0.1:9 >"$TMP/o" 2>&1
rc=$?
if [ "$rc" -eq 3 ] && grep -q "no WELCOME" "$TMP/o"; then
	pass "udp: no rig at the address: exit 3 after the bounded HELLO retries"
else
	flunk "udp: no rig" "exit $rc: $(cat "$TMP/o")"
fi

# --- the operator stops the rig: SIGTERM ends it at once, exit 0
"$FS" rig --listen 127.0.0.1:0 $P --no-fifo --idle-timeout 60 >"$TMP/stop.rig" 2>&1 &
spid=$!
for i in $(seq 50); do grep -q "listening on" "$TMP/stop.rig" && break; sleep 0.1; done
kill -TERM "$spid"
for i in $(seq 50); do kill -0 "$spid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$spid" 2>/dev/null; then
	kill -KILL "$spid"
	flunk "udp: SIGTERM stops the rig" "still running 5 s after SIGTERM (idle timeout 60 s)"
else
	wait "$spid"
	rc=$?
	if [ "$rc" -eq 0 ] && grep -q "stopped by the operator" "$TMP/stop.rig"; then
		pass "udp: SIGTERM stops an idle rig within 5 s (not its 60 s idle timeout), exit 0, 'stopped by the operator'"
	else
		flunk "udp: SIGTERM stops the rig" "exit $rc: $(cat "$TMP/stop.rig")"
	fi
fi

# D16: a second computer's HELLO never steals a running session: the rig
# refuses it with a FAULT ("busy") to that computer alone, and the first
# firing runs to its end
start_rig busy --lockstep
"$FS" live $P --backend "udp:127.0.0.1:$PORT$WAIT" --paced --duration 2 --json "$TMP/first.json" >"$TMP/first.out" 2>&1 </dev/null &
first=$!
sleep 1 # the first is firing (paced: a 2 s firing takes 2 s)
run_fs live $P --backend "udp:127.0.0.1:$PORT$WAIT" --free-run --duration 0.1
second_rc=$rc
second_err=$(cat "$TMP/err")
wait $first
first_rc=$?
wait_rig
why=""
[ "$first_rc" -eq 0 ] || why="the first session: exit $first_rc: $(head -c 300 "$TMP/first.out")"
[ "$second_rc" -ne 0 ] || why="$why; the second was served"
echo "$second_err" | grep -q "busy: serving 127.0.0.1:" || why="$why; second: $second_err"
[ -z "$why" ] && [ "$(json_py "$TMP/first.json" "d['state'], d['firing_samples']")" != "done 40001" ] && why="first: $(head -c 300 "$TMP/first.json")"
if [ -z "$why" ]; then pass "udp: a second live on a busy rig is refused (exit $second_rc, 'busy'), the first firing completes (D16)"; else flunk "udp: second HELLO" "$why"; fi

finish
