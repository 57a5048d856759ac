#!/usr/bin/env bash
# test_perimeter.sh - the perimeter's messages and outputs (docs/live.md,
# "The perimeter"; docs/cli.md, "Exit codes"): every write to standard
# output checked (D11), a Monte Carlo run with no sample that ran (D22),
# the rig's WELCOME and the preset's correlations checked (D23, D24), a
# period stable only by aliasing refused (D26), refusals and field errors
# that name their cause and the next step (item 7), and the identified rig
# in the log (item 6).  Each case runs under a timeout and checks its exit
# code (the one table of ui/cli/cli.h).
#
# usage: tests/cli/test_perimeter.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" perimeter "$@"
P=presets/kroeger-ch7-live.yaml

# run_t SECONDS ARGS...: as run_fs, under a timeout (rc 137 when it hung)
run_t() {
	local s=$1
	shift
	timeout -s KILL "$s" "$FS" "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
	rc=$?
}
# expect NAME CODE [GREP...]: pass when rc is CODE and stderr+stdout has
# every GREP (fixed strings)
expect() {
	local name=$1 code=$2 why=""
	shift 2
	[ "$rc" -eq "$code" ] || why="exit $rc, want $code: $(head -c 300 "$TMP/err")"
	for g in "$@"; do
		[ -z "$why" ] && ! cat "$TMP/err" "$TMP/out" | grep -qF -- "$g" && why="no '$g' in: $(head -c 400 "$TMP/err")"
	done
	if [ -z "$why" ]; then pass "$name"; else flunk "$name" "$why"; fi
}
# one_line: stderr is one line
one_line() { [ "$(wc -l <"$TMP/err")" -eq 1 ]; }

# ---- D11: every write to stdout is checked, at the root
[ -w /dev/full ] || { echo "# no /dev/full"; finish; exit; }
run_t 30 live $P --backend sim --free-run --duration 0.05 --log "$TMP/s.log"
for cmd in "run $P" "routh $P" "margins $P --json -" "check $P" "log $TMP/s.log" \
	"log $TMP/s.log --csv -" "tour --list" "--version" "help run"; do
	timeout -s KILL 30 "$FS" $cmd >/dev/full 2>"$TMP/err" </dev/null
	rc=$?
	why=""
	[ "$rc" -eq 3 ] || why="exit $rc"
	grep -q "standard output: cannot write: " "$TMP/err" || why="$why; stderr: $(head -c 200 "$TMP/err")"
	one_line || why="$why; not one line: $(cat "$TMP/err")"
	if [ -z "$why" ]; then pass "flightstand $cmd > /dev/full: exit 3, said once on stderr (D11)"
	else flunk "flightstand $cmd > /dev/full" "$why"; fi
done
timeout 10 "$FS" run "$TMP/none.yaml" >/dev/full 2>"$TMP/err"
rc=$?
expect "run of a missing preset > /dev/full: its own exit 2, not 3 (D11)" 2 "none.yaml"
timeout 10 "$FS" run $P >"$TMP/ok.txt" 2>"$TMP/err"
rc=$?
expect "run P > a file: exit 0, nothing said (D11)" 0
[ -s "$TMP/ok.txt" ] && [ ! -s "$TMP/err" ] && pass "run P > a file: the report written, stderr empty" \
	|| flunk "run P > a file" "$(head -c 200 "$TMP/err")"

# ---- D22: mc where every sample fails: exit 3 with the first reason
M=$(cd "$ROOT/models" && pwd)
cat >"$TMP/allfail.yaml" <<EOF
name: every sample fails (a motor mass below zero)
model: $M/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
run: {duration: 0.05}
uncertainty:
  samples: 4
  params:
    - {path: motor.mass, dist: uniform, min: -2, max: -1}
EOF
run_t 30 mc "$TMP/allfail.yaml"
expect "mc where every sample fails: exit 3, the count and the first reason (D22)" 3 \
	"all 4 samples failed to run (first: " "motor.mass"

# ---- D23, D24: the correlations
corr() { # corr NAME ROWS...: a preset with three parameters and these correlations
	local f=$TMP/$1.yaml
	shift
	cat >"$f" <<EOF
name: correlations
model: $M/kroeger-ch7.yaml
thrust: {shape: step, peak: 2800}
stabilizer: {kind: damper, attach: M2, omega: 20}
run: {duration: 0.05}
uncertainty:
  samples: 4
  params:
    - {path: motor.mass, dist: normal, sigma: 0.01}
    - {path: motor.isp, dist: normal, sigma: 2}
    - {path: strut.actuator_k, dist: normal, sigma: 2}
  correlations:
EOF
	for r in "$@"; do echo "    - $r" >>"$f"; done
}
corr dup "{a: motor.mass, b: motor.isp, rho: 0.3}" "{a: motor.isp, b: motor.mass, rho: -0.2}"
run_t 10 mc "$TMP/dup.yaml"
expect "correlations: one pair with two values: exit 2 at file:line, the pair and both values (D24)" 2 \
	"dup.yaml:14:8: uncertainty.correlations[1]: motor.isp with motor.mass has rho -0.2 here and 0.3 in uncertainty.correlations[0] at line 13"
one_line || flunk "D24: one line" "$(cat "$TMP/err")"
corr same "{a: motor.mass, b: motor.isp, rho: 0.3}" "{a: motor.isp, b: motor.mass, rho: 0.3}"
run_t 30 mc "$TMP/same.yaml"
expect "correlations: one pair given twice with one value: taken, exit 0 (D24)" 0
corr pd "{a: motor.mass, b: motor.isp, rho: 0.9}" "{a: motor.isp, b: strut.actuator_k, rho: 0.9}"
run_t 10 mc "$TMP/pd.yaml"
expect "correlations not positive definite: exit 2 at the file:line of the one that makes them so (D23)" 2 \
	"pd.yaml:14:8: uncertainty.correlations[1]: motor.isp with strut.actuator_k at rho 0.9"

# ---- D23: the rig's WELCOME: a mode of 7, a delay of 2^32 - 1
cat >"$TMP/fakerig.py" <<'PY'
# fakerig.py PORTFILE MODE DELAY: answers HELLOs with a WELCOME of MODE and
# DELAY (docs/live-protocol.md: big-endian, CRC-32 of the rest at the end)
import socket, struct, sys, zlib
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
s.bind(('127.0.0.1', 0))
open(sys.argv[1] + '.tmp', 'w').write(str(s.getsockname()[1]))
__import__('os').rename(sys.argv[1] + '.tmp', sys.argv[1])
s.settimeout(5)
try:
    while True:
        b, peer = s.recvfrom(2048)
        if len(b) < 32 or b[5] != 1:
            continue
        period = struct.unpack_from('>Q', b, 24)[0]
        pl = struct.pack('>QII', period, int(sys.argv[2]), int(sys.argv[3])) + b'fake'.ljust(48, b'\0')
        h = struct.pack('>IBBHQQ', 0x46535444, 2, 2, len(pl), 1, 0) + pl
        s.sendto(h + struct.pack('>I', zlib.crc32(h)), peer)
except socket.timeout:
    pass
PY
welcome() { # welcome MODE DELAY: live against the fake rig
	rm -f "$TMP/port"
	python3 "$TMP/fakerig.py" "$TMP/port" "$1" "$2" &
	local pid=$!
	for _ in $(seq 100); do [ -s "$TMP/port" ] && break; sleep 0.05; done
	run_t 5 live $P --backend "udp:127.0.0.1:$(cat "$TMP/port")" --duration 0.05
	kill $pid 2>/dev/null
	wait $pid 2>/dev/null
}
welcome 7 0
expect "a WELCOME of mode 7: the session refused at the handshake, exit 3, one line (D23)" 3 \
	"the rig's WELCOME has mode 7, which is neither 0 (free-running) nor 1 (lock-step)"
one_line || flunk "D23 mode: one line" "$(cat "$TMP/err")"
welcome 0 4294967295
expect "a WELCOME delay of 2^32 - 1 samples: refused, exit 3, its error once (D23)" 3 \
	"transport delay of 4294967295 samples, beyond the computer's 64"
one_line || flunk "D23 delay: one line" "$(cat "$TMP/err")"

# ---- D26: a period stable only by aliasing is refused
for r in 1 2 400; do # (at 1 Hz the loop's matrix alone takes a second or two)
	run_t 60 live $P --backend sim --free-run --rate $r
	expect "live --rate $r: refused to arm, exit 5, the band of unstable shorter periods and the rate that works (D26)" 5 \
		"only past a band of unstable shorter ones" "raise live.rate above 526 Hz"
done
run_t 20 live $P --backend sim --free-run --rate 1000 --duration 0.05
expect "live --rate 1000 (above the critical rate): arms and fires, exit 0 (D26)" 0
run_t 10 margins $P --ts 1 --delay 2 --json "$TMP/m.json"
expect "margins --ts 1 --delay 2: the delay margin is beyond the lag given, and the note says stable by aliasing (D26)" 0 \
	"delay margin: 0.201789 s more than the 2 s lag given (2.20179 s in all)" \
	"note: stable at T = 1 s only past a band of unstable shorter periods"
[ "$(python3 -c "import json; d=json.load(open('$TMP/m.json')); print(d['closed_loop_stable'], d['unstable_shorter_ts'] > 0)")" = "True True" ] \
	&& pass "margins --json: unstable_shorter_ts with the stable verdict (D26)" || flunk "margins JSON band" "$(head -c 300 "$TMP/m.json")"
run_t 10 margins $P --ts 5e-5 --json "$TMP/m.json"
[ "$(python3 -c "import json; d=json.load(open('$TMP/m.json')); print(d['unstable_shorter_ts'])")" = "None" ] \
	&& pass "margins --ts 5e-5: no band below (D26)" || flunk "margins no band" "$(head -c 300 "$TMP/m.json")"

# ---- item 7: refusals that name their cause and the next step
run_t 10 live $P --backend sim --rate 1000000 --duration 0.01
expect "live at 1 MHz: the warm-up's overruns refuse it, exit 5, and say what to try (item 7)" 5 \
	"timing: the warm-up's overruns are the reason (" \
	"try --paced for a demonstration, --rate N, or a machine with SCHED_FIFO"
mkdir -p "$TMP/p/presets"
cp -r models "$TMP/p/"
for f in "cpu: 9999:live.cpu: this machine has CPUs 0 to" "priority: 500:live.priority: must be in [1, 99]" \
	"adc_bits: 99:live.adc_bits: must be in [0, 32]" \
	"delay_samples: 4294967295:live.delay_samples: must be in [0, 64]" \
	"ring_samples: 3:live.ring_samples: must be in [1024, 1e7]"; do
	kv=${f%%:live.*}
	msg=live.${f#*:live.}
	# the key's own line under live: (in place of the preset's, or added)
	python3 - $P "$TMP/p/presets/f.yaml" "${kv%%:*}" "${kv#*: }" <<'PY'
import sys
src, dst, key, val = sys.argv[1:5]
lines = open(src).read().split('\n')
at = [i for i, l in enumerate(lines) if l.startswith('  %s:' % key)]
if at:
    lines[at[0]] = '  %s: %s' % (key, val)
else:
    lines.insert(lines.index('live:') + 1, '  %s: %s' % (key, val))
open(dst, 'w').write('\n'.join(lines))
PY
	line=$(grep -n "^  ${kv%%:*}:" "$TMP/p/presets/f.yaml" | cut -d: -f1)
	run_t 10 live "$TMP/p/presets/f.yaml" --backend sim --free-run --duration 0.05
	expect "live with live.$kv: exit 2 at file:line, naming the field (item 7)" 2 "f.yaml:$line:" "$msg"
	one_line || flunk "live.$kv: one line" "$(cat "$TMP/err")"
done

# ---- item 6: the log says which rig ran
cp $P "$TMP/p/presets/id.yaml"
run_t 30 identify "$TMP/p/presets/id.yaml" --backend sim --rig-set strut.k=7.8e5
[ "$rc" -eq 0 ] || flunk "identify" "exit $rc: $(head -c 300 "$TMP/err")"
kom=$(sed -n 's/^  kom: //p' "$TMP/p/presets/id.yaml")
run_t 30 live "$TMP/p/presets/id.yaml" --backend sim --free-run --duration 0.05 --log "$TMP/id.log"
run_t 10 log "$TMP/id.log"
kom17=$(python3 -c "print('%.17g' % $kom)")
expect "log of an identified rig's firing: the identified K_om and delay, with the time (item 6)" 0 \
	"ran: identified: " " UTC (live.identified " "live.kom $kom17" "live.delay_samples 0"
run_t 10 log "$TMP/s.log"
if [ "$rc" -eq 0 ] && ! grep -q "identified" "$TMP/out"; then pass "log of a rig never identified: no identified line (item 6)"
else flunk "log: no identified line" "exit $rc"; fi

finish
