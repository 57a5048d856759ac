#!/usr/bin/env bash
# test_live.sh - `flightstand live` and `flightstand log` as a user drives
# them: exit codes (0 done, 2 bad input, 4 tripped, 5 refused), the JSON
# fields, the trip reason in the log, SIGTERM as an abort, and a SIGKILL in
# the middle of a firing: `flightstand log` finds every flushed sample,
# reports the damaged tail, and those samples equal the same run's when it
# is not killed.  The sim rig runs --free-run (deterministic, not on the
# clock) except where the clock is the point.
#
# usage: tests/cli/test_live.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" live "$@"
# json_py EXPR: evaluates EXPR on the JSON in $TMP/j (bound to d); prints it.
json_py() { python3 -c "import json,sys; d=json.load(open('$TMP/j')); print($1)"; }

P=presets/kroeger-ch7-live.yaml

# --- a complete firing: exit 0, the JSON fields of the issue
run_fs live $P --backend sim --free-run --duration 0.5 --json "$TMP/j" --log "$TMP/a.log"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
if [ -z "$why" ]; then
	missing=$(json_py "[k for k in ['x0_pp','F_max','T_ind_err_max','T_ind_err_rel','xm_pp','trips','lost_samples','overruns','rate_hz','sched','latency_us','compute_us'] if k not in d] + [k for k in ['p50','p99','p99_9','max'] if k not in d['latency_us'] or k not in d['compute_us']]")
	[ "$missing" = "[]" ] || why="JSON lacks $missing"
fi
[ -z "$why" ] && [ "$(json_py "d['state'], d['lost_samples'], d['trips'], d['rate_hz'], d['sched'] in ('fifo','other')")" != "done 0 [] 20000 True" ] && why="JSON: $(json_py "d['state'], d['lost_samples'], d['trips'], d['rate_hz'], d['sched']")"
if [ -z "$why" ]; then pass "live: a complete sim firing exits 0 with state, trips, lost_samples, sched, latency_us/compute_us p50..max"; else flunk "live: complete firing" "$why"; fi

# --- the log of it: intact, closed, every firing sample
run_fs log "$TMP/a.log" --json "$TMP/j"
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && [ "$(json_py "d['intact'], d['closed'], d['firing_samples'], d['lost_samples'], d['trips']")" != "True True 10001 0 []" ] && why="$(json_py "d['intact'], d['closed'], d['firing_samples'], d['lost_samples']")"
if [ -z "$why" ]; then pass "log: the log of a complete firing verifies, 10001 samples (0.5 s at 20 kHz and t = 0), 0 lost"; else flunk "log: complete" "$why"; fi

# --- --paced: the same lock-step firing, paced to the clock (a demonstration)
run_fs live $P --backend sim --free-run --duration 0.5 --json "$TMP/free.json"
run_fs live $P --backend sim --paced --duration 0.5 --json "$TMP/j"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
[ -z "$why" ] && [ "$(python3 -c "import json; a=json.load(open('$TMP/free.json')); b=json.load(open('$TMP/j')); print(all(a[k] == b[k] for k in ('x0_pp','F_max','T_ind_err_max','xm_pp')), b['paced'], b['state'], b['overruns'])")" != "True True done 0" ] && why="$(head -c 400 "$TMP/j")"
if [ -z "$why" ]; then pass "live --paced: the free-running firing to the last bit (x0_pp, F_max, T_ind error, x_m), no overruns counted"; else flunk "live --paced" "$why"; fi
run_fs live $P --backend sim --paced --free-run --duration 0.5
if [ "$rc" -eq 2 ] && grep -q -- "--paced: give one of --free-run and --paced" "$TMP/err"; then pass "live: --paced with --free-run is bad input"; else flunk "live: --paced with --free-run" "exit $rc" "$(cat "$TMP/err")"; fi

# --- a trip: exit 4, reason in the log and in the CSV
run_fs live $P --backend sim --free-run --duration 0.5 --inject nan@2000 --json "$TMP/j" --log "$TMP/t.log"
why=""
[ "$rc" -eq 4 ] || why="exit $rc, expected 4"
[ -z "$why" ] && [ "$(json_py "d['trips'][0]['reason'], d['state']")" != "nonfinite safe" ] && why="$(json_py "d['trips'], d['state']")"
[ -z "$why" ] && [ "$(json_py "d['max_cmd_step'] <= d['rate_limit_step']*(1+1e-12)")" != "True" ] && why="a command step: $(json_py "d['max_cmd_step'], d['rate_limit_step']")"
if [ -z "$why" ]; then pass "live: a NaN force trips (exit 4), state safe, no command step above rate_limit x period"; else flunk "live: trip" "$why"; fi
run_fs log "$TMP/t.log" --csv "$TMP/t.csv"
why=""
[ "$rc" -eq 0 ] || why="exit $rc"
[ -z "$why" ] && ! grep -q "trip: nonfinite" "$TMP/out" && why="summary lacks the trip: $(cat "$TMP/out")"
[ -z "$why" ] && [ "$(head -1 "$TMP/t.csv" | cut -d, -f1-7)" != "cycle,rig_seq,t,t_rig,F,xdd_m,x0_cmd" ] && why="CSV header: $(head -1 "$TMP/t.csv")"
[ -z "$why" ] && ! grep -q ",nonfinite," "$TMP/t.csv" && why="CSV has no nonfinite row"
if [ -z "$why" ]; then pass "log: the trip's reason in the summary and the --csv export"; else flunk "log: trip" "$why"; fi

# --- refusal to arm: the held computer's sampled loop unstable at 8 kHz,
# exit 5 with the reason
run_fs live $P --backend sim --free-run --rate 8000 --set live.computer=held
why=""
[ "$rc" -eq 5 ] || why="exit $rc, expected 5"
[ -z "$why" ] && ! grep -q "refused to arm: margins: .*unstable" "$TMP/out" && why="$(cat "$TMP/out")"
if [ -z "$why" ]; then pass "live: refuses to arm at 8 kHz, where the margins say the sampled loop is unstable (exit 5)"; else flunk "live: refusal" "$why"; fi

# --- bad input: exit 2, one line naming the field or option
cat >"$TMP/badlive.yaml" <<YAML
name: live preset with a misspelt key
model: $ROOT/models/kroeger-ch7.yaml
thrust: {shape: trapezoid, peak: 2800, rise: 0.001, fall: 0.001, impulse: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
live:
  rate: 20000
  strok: 0.2
YAML
run_fs live "$TMP/badlive.yaml" --backend sim
why=""
[ "$rc" -eq 2 ] || why="exit $rc, expected 2"
[ -z "$why" ] && ! grep -qF "$TMP/badlive.yaml:7:3:" "$TMP/err" && why="no file:line:col: $(cat "$TMP/err")"
[ -z "$why" ] && ! grep -q "strok" "$TMP/err" && why="does not name the key: $(cat "$TMP/err")"
[ -z "$why" ] && [ "$(wc -l <"$TMP/err")" -ne 1 ] && why="not one line: $(cat "$TMP/err")"
if [ -z "$why" ]; then pass "live: an unknown live: key exits 2 naming file:line:col and the key"; else flunk "live: bad key" "$why"; fi
run_fs live $P --backend tcp
why=""
[ "$rc" -eq 2 ] && grep -q "backend" "$TMP/err" || why="exit $rc: $(cat "$TMP/err")"
if [ -z "$why" ]; then pass "live: an unknown --backend exits 2"; else flunk "live: bad backend" "$why"; fi
# the registry's refusals, each from a row's parser or flags (rig.h)
why=""
for args in "sim:fast|takes no argument" "replay:|recording is missing" \
	    "tcp|expected sim, replay:FILE" \
	    "sim --bind 0.0.0.0|--bind: only with --backend udp" \
	    "replay:$TMP/a.log --inject nan@5|--inject: only with --backend sim"; do
	spec=${args%%|*}
	run_fs live $P --backend $spec
	{ [ "$rc" -eq 2 ] && grep -q -- "${args#*|}" "$TMP/err" && [ "$(wc -l <"$TMP/err")" -eq 1 ]; } ||
		why="$why [--backend $spec: exit $rc: $(cat "$TMP/err")]"
done
if [ -z "$why" ]; then pass "live: the rig registry refuses sim:ARG, replay: without a file, an unknown name (listing the specs), --bind and --inject where the backend's row says no (exit 2, one line)"; else flunk "live: registry refusals" "$why"; fi
run_fs log "$P"
why=""
[ "$rc" -eq 2 ] && grep -q "not a flightstand live log" "$TMP/err" || why="exit $rc: $(cat "$TMP/err")"
if [ -z "$why" ]; then pass "log: a file that is not a log exits 2"; else flunk "log: not a log" "$why"; fi

# --- SIGTERM during a firing: the operator's abort, exit 4
# armed LOG: the log holds the arm record (docs/live.md, "The log":
# records are blocks of type 2, each record's kind at byte 108 of 112)
armed() {
	python3 - "$1" <<'PY'
import struct, sys
try:
    b = open(sys.argv[1], 'rb').read()
except OSError:
    sys.exit(1)
pos = 0
while pos + 32 <= len(b):
    typ, size = struct.unpack_from('<II', b, pos + 4)
    if typ == 2 and any(b[pos + 32 + i * 112 + 108] == 1 for i in range(size // 112)
                        if pos + 32 + i * 112 + 112 <= len(b)):
        sys.exit(0)
    pos += 32 + size
sys.exit(1)
PY
}
# (the signal goes once the log holds the arm record: the arming checks
# take their own time, longer on a loaded machine)
"$FS" live $P --backend sim --free-run --duration 600 --json "$TMP/j" --log "$TMP/term.log" \
	>"$TMP/out" 2>"$TMP/err" &
pid=$!
for _ in $(seq $((400 * ${FS_TIMEOUT_MULT:-1}))); do
	armed "$TMP/term.log" && break
	sleep 0.05
done
sleep 0.2
kill -TERM $pid
wait $pid
rc=$?
why=""
[ "$rc" -eq 4 ] || why="exit $rc, expected 4: $(head -c 300 "$TMP/err")"
[ -z "$why" ] && [ "$(json_py "d['trips'][0]['reason']")" != "abort" ] && why="$(json_py "d['trips']")"
if [ -z "$why" ]; then pass "live: SIGTERM during a firing trips 'abort', ramps to hold, exit 4"; else flunk "live: SIGTERM" "$why"; fi

# --- SIGKILL during a firing
"$FS" live $P --backend sim --free-run --duration 600 --log "$TMP/k.log" >/dev/null 2>&1 &
pid=$!
# kill it once the log has grown to 4 MB (about 37,000 cycles of some
# 112 bytes: the warm-up and some thousands of firing samples), not after
# a fixed time: the arming checks take longer under a sanitizer on a
# loaded machine, and a free-running firing writes 100 MB a second
# (4 MB after the arm record: the wait for the arming checks is logged too)
base=""
for ((i = 0; i < 3000 * ${FS_TIMEOUT_MULT:-1}; i++)); do
	[ -z "$base" ] && armed "$TMP/k.log" && base=$(stat -c %s "$TMP/k.log")
	[ -n "$base" ] && [ "$(stat -c %s "$TMP/k.log" 2>/dev/null || echo 0)" -ge $((base + 4000000)) ] && break
	sleep 0.02
done
kill -KILL $pid
wait $pid 2>/dev/null
run_fs log "$TMP/k.log" --csv "$TMP/k.csv" --json "$TMP/j"
why=""
[ "$rc" -eq 1 ] || why="exit $rc, expected 1 (no end block)"
[ -z "$why" ] && [ "$(json_py "d['closed']")" != "False" ] && why="the killed log says it was closed"
[ -z "$why" ] && ! grep -q "no end block\|DAMAGED TAIL" <("$FS" log "$TMP/k.log") && why="no damage reported"
nk=$(json_py "d['firing_samples']")
[ -z "$why" ] && [ "$nk" -lt 1000 ] && why="only $nk samples flushed"
if [ -z "$why" ]; then
	# the same run, not killed, long enough to cover what was flushed
	dur=$(python3 -c "print(($nk + 100) / 20000)")
	"$FS" live $P --backend sim --free-run --duration "$dur" --log "$TMP/f.log" >/dev/null 2>&1
	"$FS" log "$TMP/f.log" --csv "$TMP/f.csv" >/dev/null 2>&1
	why=$(python3 - "$TMP/k.csv" "$TMP/f.csv" <<'PY'
import csv, sys
def firing(p):
    return [r for r in csv.DictReader(open(p)) if int(r['flags']) & 64]
k, f = firing(sys.argv[1]), firing(sys.argv[2])
# (rig_seq and t_rig count the arming wait too, which varies: not compared)
keys = ['t', 'F', 'xdd_m', 'x0_cmd', 'x0', 'T_ind', 'xdd_r', 'T', 'x_m']
if len(f) < len(k):
    print("the full run has fewer samples"); sys.exit()
for i, (a, b) in enumerate(zip(k, f)):
    if any(a[x] != b[x] for x in keys):
        print("sample %d differs: %s vs %s" % (i, a['x0_cmd'], b['x0_cmd'])); sys.exit()
PY
)
fi
if [ -z "$why" ]; then pass "log: after SIGKILL every flushed sample ($nk) is found, the missing end reported, and they equal the unkilled run's"; else flunk "log: SIGKILL" "$why"; fi

# a torn last block (as a kill mid-write leaves it) is detected, not misread
cp "$TMP/k.log" "$TMP/torn.log"
size=$(stat -c %s "$TMP/torn.log")
truncate -s $((size - 1000)) "$TMP/torn.log"
run_fs log "$TMP/torn.log" --json "$TMP/j"
why=""
[ "$rc" -eq 1 ] || why="exit $rc"
[ -z "$why" ] && [ "$(json_py "d['intact']")" != "False" ] && why="not reported damaged"
[ -z "$why" ] && ! grep -q "DAMAGED TAIL" "$TMP/out" && why="$(cat "$TMP/out")"
if [ -z "$why" ]; then pass "log: a block cut short at the end is reported as the damaged tail"; else flunk "log: torn" "$why"; fi

# --- replay of a complete log: x0 bit for bit
run_fs live $P --backend "replay:$TMP/a.log" --free-run --log "$TMP/r.log"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err") $(cat "$TMP/out")"
if [ -z "$why" ]; then
	"$FS" log "$TMP/a.log" --csv "$TMP/a.csv" >/dev/null 2>&1
	"$FS" log "$TMP/r.log" --csv "$TMP/r.csv" >/dev/null 2>&1
	why=$(python3 - "$TMP/a.csv" "$TMP/r.csv" <<'PY'
import csv, sys
def cmd(p):
    return [r['x0_cmd'] for r in csv.DictReader(open(p)) if int(r['flags']) & 64]
a, r = cmd(sys.argv[1]), cmd(sys.argv[2])
if len(a) != len(r) or a != r:
    print("%d vs %d samples, first difference at %s" % (len(a), len(r),
          next((i for i, (x, y) in enumerate(zip(a, r)) if x != y), None)))
PY
)
fi
if [ -z "$why" ]; then pass "live: replay:LOG reproduces the logged x0 command bit for bit (17 digits)"; else flunk "live: replay" "$why"; fi

finish
