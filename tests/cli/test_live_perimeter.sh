#!/usr/bin/env bash
# test_live_perimeter.sh - live mode's perimeter (docs/live.md, "The
# perimeter"): files that are never replaced or lost, numbers from outside
# that are checked before they become a period, a count or an index,
# signals that end every wait, and a log reader that resynchronises.  Each
# case runs under `timeout 5` where it once hung, and checks its exit code.
#
# usage: tests/cli/test_live_perimeter.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/lib.sh" live-perimeter "$@"
P=presets/kroeger-ch7-live.yaml

# run_t SECONDS ARGS...: run_fs under a timeout (rc 124 when it hung)
run_t() {
	local s=$1
	shift
	timeout -s KILL "$s" "$FS" "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
	rc=$?
}
# expect NAME CODE [GREP]: pass when rc is CODE (and stderr+stdout has GREP)
expect() {
	local why=""
	[ "$rc" -eq "$2" ] || why="exit $rc, want $2: $(head -c 300 "$TMP/err")"
	if [ -z "$why" ] && [ $# -ge 3 ] && ! cat "$TMP/err" "$TMP/out" | grep -q -- "$3"; then
		why="no '$3' in: $(head -c 300 "$TMP/err")"
	fi
	if [ -z "$why" ]; then pass "$1"; else flunk "$1" "$why"; fi
}

# ---- 1. files are never replaced or lost

# D1: rig --log through the safe write: a symlink stays a symlink and the
# file it names is written; a device stays a device
echo old >"$TMP/real"
ln -s real "$TMP/link"
run_t 5 rig --listen 127.0.0.1:0 $P --idle-timeout 0.2 --log "$TMP/link"
why=""
[ "$rc" -eq 3 ] || why="exit $rc"
[ -L "$TMP/link" ] || why="$why; the symlink was replaced"
head -1 "$TMP/real" | grep -q "injection log" || why="$why; the file the link names was not written"
ls "$TMP" | grep -q tmp && why="$why; a temp file was left: $(ls "$TMP")"
if [ -z "$why" ]; then pass "rig --log LINK writes the file the link names, the link stays (D1)"; else flunk "rig --log symlink" "$why"; fi
run_t 5 rig --listen 127.0.0.1:0 $P --idle-timeout 0.2 --log /dev/full
why=""
[ "$rc" -eq 3 ] || why="exit $rc"
[ -c /dev/full ] || why="$why; /dev/full is no longer a character device"
grep -q "/dev/full: cannot write" "$TMP/err" || why="$why; $(cat "$TMP/err")"
if [ -z "$why" ]; then pass "rig --log /dev/full: exit 3 naming the write, the device stays (D1)"; else flunk "rig --log /dev/full" "$why"; fi

# D12: an output that is an input is refused, exit 2, nothing touched
mkdir -p "$TMP/p/presets"
cp -r models "$TMP/p/"
cp $P "$TMP/p/presets/self.yaml"
sum0=$(cksum <"$TMP/p/presets/self.yaml")
run_t 5 live "$TMP/p/presets/self.yaml" --backend sim --free-run --duration 0.05 --log "$TMP/p/presets/self.yaml"
why=""
[ "$rc" -eq 2 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
[ "$(cksum <"$TMP/p/presets/self.yaml")" = "$sum0" ] || why="$why; the preset changed"
grep -q -- "--log: .* is the preset" "$TMP/err" || why="$why; $(head -c 200 "$TMP/err")"
if [ -z "$why" ]; then pass "live P --log P: refused, exit 2, the preset untouched (D12)"; else flunk "live --log self" "$why"; fi
run_t 20 live $P --backend sim --free-run --duration 0.05 --log "$TMP/rec.log"
[ "$rc" -eq 0 ] || flunk "live: a recording to replay" "exit $rc"
sum0=$(cksum <"$TMP/rec.log")
ln -s rec.log "$TMP/rec.link"
for out in "$TMP/rec.log" "$TMP/rec.link"; do
	run_t 5 live $P --backend "replay:$TMP/rec.link" --log "$out"
	why=""
	[ "$rc" -eq 2 ] || why="exit $rc"
	[ "$(cksum <"$TMP/rec.log")" = "$sum0" ] || why="$why; the recording changed"
	grep -q "is the --backend file" "$TMP/err" || why="$why; $(head -c 200 "$TMP/err")"
	if [ -z "$why" ]; then pass "live --backend replay:REC --log $(basename "$out"): the same inode, refused, exit 2 (D12)"; else flunk "live replay --log rec ($out)" "$why"; fi
done
run_t 5 live $P --backend "replay:$TMP/rec.log" --json "$TMP/rec.log"
expect "live --json over the replayed recording: refused, exit 2 (D12)" 2 "is the --backend file"
run_t 5 log "$TMP/rec.log" --csv "$TMP/rec.link"
expect "log REC --csv REC: refused, exit 2 (D12)" 2 "is the log itself"
run_t 5 rig --listen 127.0.0.1:0 "$TMP/p/presets/self.yaml" --idle-timeout 0.2 --log "$TMP/p/presets/self.yaml"
expect "rig P --log P: refused, exit 2 (D12)" 2 "is the preset"

# D13: a log to /dev/null or a FIFO: fsync's EINVAL is no failure
run_t 20 live $P --backend sim --free-run --duration 0.05 --log /dev/null
expect "live --log /dev/null: exit 0 (D13: fsync EINVAL on a device is success)" 0
mkfifo "$TMP/fifo"
cat "$TMP/fifo" >"$TMP/fifo.out" &
reader=$!
run_t 20 live $P --backend sim --free-run --duration 0.05 --log "$TMP/fifo"
wait $reader
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 200 "$TMP/err")"
[ -p "$TMP/fifo" ] || why="$why; the FIFO was replaced"
[ -s "$TMP/fifo.out" ] || why="$why; nothing came through the FIFO"
if [ -z "$why" ]; then pass "live --log FIFO: exit 0, the log comes through the FIFO (D13)"; else flunk "live --log FIFO" "$why"; fi

# ---- 3. every number from outside is checked

# forge.py LOG OUT WHAT VALUE: a copy of LOG with one field rewritten and
# its block's CRCs made valid again (docs/live.md, "The log": the header,
# little-endian, CRC-32 of the payload at 24 and of bytes 0-27 at 28)
cat >"$TMP/forge.py" <<'PY'
import struct, sys, zlib
src, dst, what, val = sys.argv[1:5]
b = bytearray(open(src, 'rb').read())
pos = 0
while pos + 32 <= len(b):
    magic, typ, size, seq = struct.unpack_from('<IIII', b, pos)
    pl = pos + 32
    if what == 'period' and typ == 1:   # fs_log_info: period_s at 24
        v = float(val)                   # and rate_hz at 16 to match
        struct.pack_into('<d', b, pl + 24, v)
        struct.pack_into('<d', b, pl + 16, 1 / v if v == v and v != 0 else 0.0)
    elif what == 'end_lost' and typ == 3:  # fs_log_end: lost_samples at 16
        struct.pack_into('<Q', b, pl + 16, int(val))
    else:
        pos = pl + size
        continue
    struct.pack_into('<I', b, pos + 24, zlib.crc32(bytes(b[pl:pl + size])))
    struct.pack_into('<I', b, pos + 28, zlib.crc32(bytes(b[pos:pos + 28])))
    pos = pl + size
open(dst, 'wb').write(b)
PY

# D6: a replay's period: 1e300, 0, negative, NaN, 1e-7 s, refused with file:line
for per in 1e300 0 -5e-5 nan 1e-7; do
	python3 "$TMP/forge.py" "$TMP/rec.log" "$TMP/per.log" period "$per" 2>"$TMP/py.err"
	run_t 5 live $P --backend "replay:$TMP/per.log" --free-run
	expect "replay of a log whose period is $per s: refused, exit 2, file:line (D6)" 2 "per.log:1:1: info block: period_s"
done
printf 't,F,xdd_m\n0,0,0\n1e300,0,0\n2e300,0,0\n' >"$TMP/big.csv"
run_t 5 live $P --backend "replay:$TMP/big.csv" --free-run
expect "replay of a CSV whose rows are 1e300 s apart: refused, exit 2, file:line (D6)" 2 "big.csv:3:1: t: the rows are"
printf 't,F,xdd_m\n0,0,0\n1e-7,0,0\n2e-7,0,0\n' >"$TMP/fast.csv"
run_t 5 live $P --backend "replay:$TMP/fast.csv" --free-run
expect "replay of a CSV 1e-7 s apart (10 MHz): refused, exit 2 (D6)" 2 "fast.csv:3:1"
printf 't,F,xdd_m\n0,0,0\n0,0,0\n' >"$TMP/zero.csv"
run_t 5 live $P --backend "replay:$TMP/zero.csv" --free-run
expect "replay of a CSV with a zero period: refused, exit 2, the line (D6)" 2 "zero.csv:3:1: t = 0 does not increase"

# D7: the preset's live fields have the CLI's bounds
run_t 5 live $P --backend sim --set live.duration=1e15
expect "live.duration=1e15: refused, exit 2, the field and its range (D7)" 2 "live.duration.*\[0, 1e5\]"
run_t 5 live $P --backend sim --set live.warmup=1e10
expect "live.warmup=1e10: refused, exit 2 (D3: the warm-up is bounded)" 2 "live.warmup.*\[0, 60\]"
run_t 5 live $P --backend sim --set live.rate=0.001
expect "live.rate=0.001: refused, exit 2 (a period past every abort's reach)" 2 "live.rate.*\[1, 1e6\]"
run_t 5 live $P --backend sim --rate 1e7
expect "--rate 1e7: refused, exit 2" 2 "--rate"

# D8, D4: --inject's numbers
for spec in nan@nan nan@inf nan@-1 nan@2.5 stall:10x1e30@5 stall:1e12@5 stall:nan@5 force@5 force:inf@5 stuck:3@5 bogus@5; do
	run_t 5 live $P --backend sim --free-run --inject "$spec"
	expect "--inject $spec: refused, exit 2 (D8, D4)" 2 "--inject"
done
run_t 20 live $P --backend sim --free-run --duration 0.05 --inject stall:1000x5@10 --json "$TMP/j"
expect "--inject stall:1000x5@10 (5 ms of stalls) is still taken, exit 0" 0

# D3: a signal during a long warm-up ends the session at once (SIGINT and
# SIGTERM; timeout(1) forwards the signal it gets and kills at 8 s)
for sig in INT TERM; do
	timeout -s KILL 8 "$FS" live $P --backend sim --no-fifo --set live.warmup=30 >"$TMP/out" 2>"$TMP/err" </dev/null &
	pid=$!
	sleep 0.5
	t0=$(date +%s%N)
	kill -$sig $pid
	wait $pid
	rc=$?
	ms=$(( ($(date +%s%N) - t0) / 1000000 ))
	expect "SIG$sig during a 30 s warm-up: refused to arm, exit 5, ended in ${ms} ms (< 5 s) (D3)" 5 "aborted by the operator before arming"
done

# D18: a rig that does not know the thrust (a CSV of t, F, xdd_m only):
# the T_ind error is "not measured", its check no failure
run_t 20 run $P --csv "$TMP/r.csv" --set run.duration=0.1
python3 - "$TMP/r.csv" "$TMP/nt.csv" <<'PY'
import csv, sys
rows = list(csv.reader(open(sys.argv[1])))
keep = [i for i, n in enumerate(rows[0]) if n in ('t', 'F', 'xdd_m')]
open(sys.argv[2], 'w').write('\n'.join(','.join(r[i] for i in keep) for r in rows) + '\n')
PY
run_t 20 live $P --backend "replay:$TMP/nt.csv" --free-run --json "$TMP/j"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
grep -q "T_ind error not measured" "$TMP/out" || why="$why; $(cat "$TMP/out")"
grep -q "n/a   T_ind_err_rel" "$TMP/out" || why="$why; the check is not n/a"
[ "$(python3 -c "import json; d=json.load(open('$TMP/j')); print(d['T_measured'], d['T_ind_err_rel'])")" = "False None" ] || why="$why; JSON $(head -c 300 "$TMP/j")"
if [ -z "$why" ]; then pass "replay without T: T_ind error not measured, its check n/a, exit 0 (D18)"; else flunk "NaN T" "$why"; fi

# D14: the log's lost count is one figure in text and JSON; a forged end
# block (more lost than cycles) is ignored and said so, exit 1
run_t 20 log "$TMP/rec.log" --json "$TMP/j"
t=$(grep -o "[0-9]* lost" "$TMP/out" | head -1)
[ "$t" = "$(python3 -c "import json; print(json.load(open('$TMP/j'))['lost_samples'])") lost" ] && pass "log: text and JSON give the same lost count ($t) (D14)" || flunk "log lost text vs JSON" "$t vs $(head -c 200 "$TMP/j")"
python3 "$TMP/forge.py" "$TMP/rec.log" "$TMP/forged.log" end_lost 9223372036854775809
run_t 5 log "$TMP/forged.log" --json "$TMP/j"
why=""
[ "$rc" -eq 1 ] || why="exit $rc"
grep -q "contradict the records" "$TMP/out" || why="$why; $(cat "$TMP/out")"
[ "$(python3 -c "import json; d=json.load(open('$TMP/j')); print(d['lost_samples'] >= 0, d['end_implausible'])")" = "True True" ] || why="$why; $(head -c 300 "$TMP/j")"
if [ -z "$why" ]; then pass "log: a forged end count of 2^63+1 lost: ignored, said so, no negative count, exit 1 (D14)"; else flunk "forged end" "$why"; fi

# ---- 5. readers that stream, resynchronise and never misread

# ten flipped bits spread through a log, one in each of ten record blocks
# (headers and payloads), drawn from every record block that has one after
# it, the block that holds the arm record among them: `log` exits 1, names
# each gap by its cycles, and recovers every record of every intact block,
# to the bit (the CSV rows of the damaged log are exactly the intact log's,
# less the ten blocks' cycles).  Blocks are contiguous: a block's cycles run
# from its first to the next one's first - 1; the block at arming holds 127
# cycles and the arm record (docs/live.md, "The log")
run_t 30 live $P --backend sim --free-run --duration 0.5 --log "$TMP/ten.log"
run_t 30 log "$TMP/ten.log" --csv "$TMP/ten.csv"
python3 - "$TMP/ten.log" "$TMP/flip.log" "$TMP/lost.txt" <<'PY'
import struct, sys
b = bytearray(open(sys.argv[1], 'rb').read())
blocks, pos = [], 0
while pos + 32 <= len(b):
    magic, typ, size, seq, first = struct.unpack_from('<IIIIQ', b, pos)
    if typ == 2:  # (pos, size, first, cycles, arm records)
        kinds = [b[pos + 32 + i * 112 + 108] for i in range(size // 112)]
        cyc = [struct.unpack_from('<Q', b, pos + 32 + i * 112)[0]
               for i, k in enumerate(kinds) if k == 0]
        blocks.append((pos, size, first, cyc, kinds.count(1)))
    pos += 32 + size
# contiguous: each block's cycles are first .. the next block's first - 1
for x, y in zip(blocks, blocks[1:]):
    if x[3] != list(range(x[2], y[2])):
        sys.exit('block at %d: cycles %d..%d, next block first %d' % (x[0], x[3][0], x[3][-1], y[2]))
cand = blocks[:-1]
arm = [i for i, x in enumerate(cand) if x[4]]
# ten spread over them (never two neighbours: they would make one gap),
# the drawn one nearest the arm block moved onto it
idx = [i * (len(cand) - 1) // 9 for i in range(10)]
near = min(range(10), key=lambda k: abs(idx[k] - arm[0]))
idx[near] = arm[0]
idx = sorted(set(idx))
if len(idx) != 10 or any(y - x < 2 for x, y in zip(idx, idx[1:])):
    sys.exit('cannot spread ten blocks over %d' % len(cand))
lost = []
for k, i in enumerate(idx):
    pos, size, first, cyc, narm = cand[i]
    off = pos + (k * 7 if k % 3 == 0 else 32 + (k * 997) % size)  # header or payload
    b[off] ^= 1 << (k % 8)
    lost.append('%d..%d %d' % (first, cyc[-1], len(cyc)))
open(sys.argv[2], 'wb').write(b)
open(sys.argv[3], 'w').write('\n'.join(lost) + '\n')
PY
[ $? -eq 0 ] || flunk "ten flipped bits: the intact log's blocks" "$(cat "$TMP/lost.txt" 2>/dev/null)"
run_t 5 log "$TMP/flip.log" --csv "$TMP/flip.csv" --json "$TMP/j"
why=""
[ "$rc" -eq 1 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
got=$(grep -o "cycles [0-9]*\.\.[0-9]* lost" "$TMP/out" | sed 's/cycles //; s/ lost//')
[ "$got" = "$(cut -d' ' -f1 "$TMP/lost.txt")" ] || why="$why; gaps named: $(echo $got) want $(echo $(cut -d' ' -f1 "$TMP/lost.txt"))"
python3 - "$TMP/ten.csv" "$TMP/flip.csv" "$TMP/lost.txt" <<'PY' || why="$why; the recovered rows differ"
import sys
full = open(sys.argv[1]).read().splitlines()
part = open(sys.argv[2]).read().splitlines()
gaps = [l.split() for l in open(sys.argv[3]).read().splitlines()]
n_lost = sum(int(g[1]) for g in gaps)
gaps = [tuple(map(int, g[0].split('..'))) for g in gaps]
want = [r for r in full[1:] if not any(a <= int(r.split(',')[0]) <= z for a, z in gaps)]
sys.exit(0 if part[0] == full[0] and part[1:] == want and len(want) == len(full) - 1 - n_lost else 1)
PY
grep -q "closed.: true" "$TMP/j" || why="$why; the end block after the gaps was not read"
if [ -z "$why" ]; then pass "log with 10 flipped bits (the arm block's among them): exit 1, 10 gaps named by cycle range, every intact block's record recovered bit for bit (item 5)"; else flunk "ten flipped bits" "$why"; fi

# D20: a log followed by a 2 GB sparse hole (a disk that kept the size and
# lost the data): streamed in bounded memory, the hole reported as the
# damaged tail after every block before it
cp "$TMP/ten.log" "$TMP/sparse.log"
truncate -s +2000000000 "$TMP/sparse.log"
/usr/bin/time -f "%M" -o "$TMP/rss" timeout -s KILL 120 "$FS" log "$TMP/sparse.log" >"$TMP/out" 2>"$TMP/err" </dev/null
rc=$?
kb=$(tail -1 "$TMP/rss")
why=""
[ "$rc" -eq 1 ] || why="exit $rc: $(head -c 200 "$TMP/err")"
grep -q "DAMAGED TAIL at byte $(stat -c %s "$TMP/ten.log"): no block magic" "$TMP/out" || why="$why; $(head -c 300 "$TMP/out")"
[ "${kb:-999999}" -lt 65536 ] || why="$why; peak RSS ${kb} kB"
if [ -z "$why" ]; then pass "log of a log + a 2 GB hole: exit 1, the hole is the damaged tail, peak RSS ${kb} kB (< 64 MB) (D20)"; else flunk "sparse log" "$why"; fi
rm -f "$TMP/sparse.log"

# D19: the replay CSV through the project's line reader
python3 - "$TMP" <<'PY'
import sys
d = sys.argv[1]
rows = ['%.6f,%g,%g' % (i * 5e-5, 10.0 * (i % 7), -1.0 * (i % 5)) for i in range(1200)]
# a line of 5000 bytes (an extra column): one row, not two
open(d + '/long.csv', 'w').write('t,F,xdd_m,note\n' + '\n'.join(r + ',' + 'x' * (5000 if i == 3 else 1) for i, r in enumerate(rows)) + '\n')
# a NUL byte on line 5
b = ('t,F,xdd_m\n' + '\n'.join(rows) + '\n').encode()
k = b.index(b'\n', b.index(b'\n', b.index(b'\n', b.index(b'\n') + 1) + 1) + 1) + 3
open(d + '/nul.csv', 'wb').write(b[:k] + b'\0' + b[k + 1:])
# 100 columns, xdd_m the 80th: read by name, whatever the count
names = ['c%d' % i for i in range(100)]
names[0], names[40], names[79] = 't', 'F', 'xdd_m'
out = [','.join(names)]
for i in range(1200):
    v = ['0'] * 100
    v[0], v[40], v[79] = '%.6f' % (i * 5e-5), '%g' % (10.0 * (i % 7)), '%g' % (-1.0 * (i % 5))
    out.append(','.join(v))
open(d + '/wide.csv', 'w').write('\n'.join(out) + '\n')
# a bad number after comment lines: its own line number
open(d + '/lineno.csv', 'w').write('# a comment\nt,F,xdd_m\n# another\n\n' + '\n'.join(rows[:5]) + '\n0.5,abc,0\n')
# more rows than a replay holds
with open(d + '/many.csv', 'w') as f:
    f.write('t,F,xdd_m\n')
    f.write(''.join('%d,0,0\n' % i for i in range(4194400)))
PY
printf 't,F,xdd_m\n' >"$TMP/narrow.csv"
python3 -c "print('\n'.join('%.6f,%g,%g' % (i * 5e-5, 10.0 * (i % 7), -1.0 * (i % 5)) for i in range(1200)))" >>"$TMP/narrow.csv"
run_t 20 live $P --backend "replay:$TMP/narrow.csv" --free-run --json "$TMP/narrow.json"
run_t 20 live $P --backend "replay:$TMP/long.csv" --free-run --json "$TMP/j"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
[ -z "$why" ] && [ "$(python3 -c "import json; a=json.load(open('$TMP/narrow.json')); b=json.load(open('$TMP/j')); print(a['firing_samples'] == b['firing_samples'] == 1200, a['x0_pp'] == b['x0_pp'])")" != "True True" ] && why="not the same replay: $(head -c 200 "$TMP/j")"
if [ -z "$why" ]; then pass "replay CSV with a 5000-byte line: one row, 1200 samples, the same firing (D19)"; else flunk "long CSV line" "$why"; fi
run_t 5 live $P --backend "replay:$TMP/nul.csv" --free-run
expect "replay CSV with a NUL byte: refused at file:line:col, exit 2 (D19)" 2 "nul.csv:5:3: NUL byte"
run_t 20 live $P --backend "replay:$TMP/wide.csv" --free-run --json "$TMP/j"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
[ -z "$why" ] && [ "$(python3 -c "import json; a=json.load(open('$TMP/narrow.json')); b=json.load(open('$TMP/j')); print(a['x0_pp'] == b['x0_pp'])")" != "True" ] && why="not the same replay"
if [ -z "$why" ]; then pass "replay CSV of 100 columns, xdd_m the 80th: the same firing as the narrow CSV (D19)"; else flunk "wide CSV" "$why"; fi
run_t 5 live $P --backend "replay:$TMP/lineno.csv" --free-run
expect "replay CSV: a bad number after comments and a blank line is named at its own line (D19)" 2 "lineno.csv:10:[0-9]*: F: 'abc'"
run_t 10 live $P --backend "replay:$TMP/many.csv" --free-run
expect "replay CSV of 4.2 M rows: refused at the first row past the cap, exit 2 (D19)" 2 "many.csv:4194306:1: more than 4194304 samples"
rm -f "$TMP/many.csv"

# ---- 6. the log says what ran

# a firing with an override; `log` prints its metrics and what ran, and
# `log --preset` writes the embedded preset back: re-run with no override,
# the x0 command of every firing sample is the same to the bit
run_t 30 live $P --backend sim --free-run --duration 0.5 --set reference.e=0.95 --log "$TMP/e.log" --json "$TMP/e.json"
run_t 10 log "$TMP/e.log" --preset "$TMP/out.yaml" --json "$TMP/ej"
why=""
[ "$rc" -eq 0 ] || why="exit $rc: $(head -c 300 "$TMP/err")"
grep -q "ran: override: reference.e=0.95" "$TMP/out" || why="$why; no override listed"
grep -q "ran: preset_sha256: $(sha256sum <"$TMP/out.yaml" | cut -c1-64)" "$TMP/out" || why="$why; the SHA-256 is not the written preset's (sha256sum)"
grep -q "ran: program: flightstand " "$TMP/out" || why="$why; no program version"
[ "$(python3 -c "import json; a=json.load(open('$TMP/e.json')); b=json.load(open('$TMP/ej')); print(a['x0_pp'] == b['x0_pp'], a['F_max'] == b['F_max'], b['T_measured'])")" = "True True True" ] || why="$why; log metrics differ from the run's: $(head -c 300 "$TMP/ej")"
want=$(python3 -c "import json; a=json.load(open('$TMP/e.json')); print('firing: x0 peak to peak %.5f, F max %.1f' % (a['x0_pp'], a['F_max']))")
grep -qF "$want" "$TMP/out" || why="$why; want '$want', got $(grep firing "$TMP/out")"
if [ -z "$why" ]; then pass "log: the firing's metrics as the run gave them, the override, the program, the preset's SHA-256 (item 6)"; else flunk "log says what ran" "$why"; fi
run_t 30 live "$TMP/out.yaml" --backend sim --free-run --log "$TMP/e2.log"
[ "$rc" -eq 0 ] || flunk "re-run of log --preset" "exit $rc: $(head -c 300 "$TMP/err")"
run_t 10 log "$TMP/e.log" --csv "$TMP/e.csv"
run_t 10 log "$TMP/e2.log" --csv "$TMP/e2.csv"
cmp=$(python3 - "$TMP/e.csv" "$TMP/e2.csv" <<'PY'
import csv, sys, struct
def cmds(p):
    return [struct.pack('<d', float(r['x0_cmd'])) for r in csv.DictReader(open(p)) if int(r['flags']) & 64]
a, b = cmds(sys.argv[1]), cmds(sys.argv[2])
print(len(a), len(b), a == b)
PY
)
[ "$cmp" = "10001 10001 True" ] && pass "live on log --preset's file: the same 10001 x0 commands to the bit, with no --set (item 6)" || flunk "re-run bit for bit" "$cmp"
run_t 5 log "$TMP/e.log" --preset "$TMP/e.log"
expect "log L --preset L: refused, exit 2 (D12)" 2 "is the log itself"

# ---- 7. messages a user can act on

# a remote rig without --bind: the loopback default cannot reach it; say so
run_t 5 live $P --backend udp:192.0.2.7:9750 --free-run
expect "live --backend udp:REMOTE without --bind: exit 2, says to give --bind" 2 "give --bind ADDR"

finish
