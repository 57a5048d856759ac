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

finish
