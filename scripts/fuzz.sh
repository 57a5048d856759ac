#!/usr/bin/env bash
# scripts/fuzz.sh [SECONDS] - builds the libFuzzer harnesses of tests/fuzz
# with clang-14 (Debian: clang-14, libclang-rt-14-dev) under ASan and UBSan
# in build-fuzz/, then runs all of them for SECONDS in total (default 600),
# two at a time on a two-core machine, and prints per harness the
# executions, crashes, timeouts and leaks.  New inputs go to
# build-fuzz/corpus/NAME; the seeds in tests/fuzz/corpus/NAME stay as they
# are (copy a finding there, or to tests/fuzz/regress/, to keep it).
# Not part of ./test.sh, which replays the corpora without clang.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_TOTAL=${1:-600}
CLANG=${CLANG:-clang-14}
JOBS=${FUZZ_JOBS:-$(nproc)}
TARGETS=(preset set thrust points lint poly keys proto livelog)
command -v "$CLANG" >/dev/null || {
	echo "fuzz.sh: $CLANG not found (apt-get install clang-14 libclang-rt-14-dev)" >&2
	exit 2
}
if [ ! -f build-fuzz/build.ninja ]; then
	CC=$CLANG meson setup build-fuzz -Dfuzz=true -Dtests=false \
		-Db_sanitize=address,undefined -Db_lundef=false >/dev/null
fi
mkdir -p build-fuzz
ninja -C build-fuzz $(printf 'tests/fuzz/fuzz-%s ' "${TARGETS[@]}") >build-fuzz/build.log 2>&1 || {
	tail -20 build-fuzz/build.log >&2
	exit 2
}
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
per=$(( SECONDS_TOTAL * JOBS / ${#TARGETS[@]} ))
[ "$per" -ge 1 ] || per=1
out=build-fuzz/fuzz-logs
mkdir -p "$out"
run_one() {
	local t=$1 dir=build-fuzz/corpus/$1 art=build-fuzz/artifacts/$1/
	mkdir -p "$dir" "$art"
	local seeds=(tests/fuzz/corpus/"$t")
	[ -d tests/fuzz/regress/"$t" ] && seeds+=(tests/fuzz/regress/"$t")
	build-fuzz/tests/fuzz/fuzz-"$t" "$dir" "${seeds[@]}" \
		-dict=tests/fuzz/flightstand.dict -max_total_time="$per" \
		-timeout=10 -rss_limit_mb=2048 -max_len=16384 -print_final_stats=1 \
		-close_fd_mask=3 -artifact_prefix="$art" >"$out/$t.log" 2>&1 || true
}
echo "fuzz.sh: ${#TARGETS[@]} harnesses, $per s each, $JOBS at a time"
running=0
for t in "${TARGETS[@]}"; do
	run_one "$t" &
	running=$((running + 1))
	if [ "$running" -ge "$JOBS" ]; then
		wait -n
		running=$((running - 1))
	fi
done
wait
total=0 bad=0
printf '%-8s %12s %8s %9s %6s\n' harness executions crashes timeouts leaks
for t in "${TARGETS[@]}"; do
	ex=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$t.log" | tail -1)
	ex=${ex:-0}
	art=build-fuzz/artifacts/$t
	cr=$(find "$art" -name 'crash-*' -o -name 'oom-*' | wc -l)
	to=$(find "$art" -name 'timeout-*' -o -name 'slow-unit-*' | grep -c timeout || true)
	lk=$(find "$art" -name 'leak-*' | wc -l)
	printf '%-8s %12s %8s %9s %6s\n' "$t" "$ex" "$cr" "$to" "$lk"
	total=$((total + ex))
	bad=$((bad + cr + to + lk))
done
echo "total: $total executions, $bad findings (logs in $out, inputs in build-fuzz/artifacts)"
[ "$bad" -eq 0 ]
