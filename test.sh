#!/usr/bin/env bash
# test.sh - install what is missing, build, run the whole suite, then build
# again with AddressSanitizer and UBSan and run the suite under them.
# Closes with "N passed, N failed" counted over every test case.
set -uo pipefail
cd "$(dirname "$0")"
. scripts/setup.sh
set -e
fs_install_missing
fs_build build -Dtests=true
fs_build build-asan -Dtests=true -Db_sanitize=address,undefined -Db_lundef=false
set +e
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0
status=0
# Timeouts only catch hangs (no test asserts a time); on a busy machine
# they are multiplied, for meson's per-test limits and the CLI scripts'
# own, and more for the sanitizer build, which runs several times slower.
FS_TIMEOUT_MULT=${FS_TIMEOUT_MULT:-2} meson test -C build --print-errorlogs \
	--num-processes 2 --timeout-multiplier "${FS_TIMEOUT_MULT:-2}" || status=1
mult=${FS_ASAN_TIMEOUT_MULT:-4}
FS_TIMEOUT_MULT=$mult meson test -C build-asan --print-errorlogs --num-processes 2 \
	--timeout-multiplier "$mult" || status=1
python3 scripts/count-tests.py build/meson-logs/testlog.json \
	build-asan/meson-logs/testlog.json || status=1
exit $status
