# lib.sh - what every tests/cli/test_*.sh shares: its arguments, a scratch
# directory, and the TAP-like "ok - NAME" / "not ok - NAME" lines with the
# closing count.  Sourced as
#     . "$(dirname "$0")/lib.sh" NAME "$@"
# with NAME the scratch directory's tag (arguments after the first two
# are the script's own: it checks them).  Sets FS (the flightstand binary,
# absolute), ROOT (the source root, the working directory from here on),
# TMP (removed at exit), and defines pass, flunk, run_fs (output to
# $TMP/out and $TMP/err, exit code in rc) and finish (the closing line and
# the script's status).
set -u

if [ $# -lt 3 ]; then
	echo "usage: $0 FLIGHTSTAND SOURCE_ROOT" >&2
	exit 2
fi
FS=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
[ -x "$FS" ] || { echo "$0: $FS is not executable" >&2; exit 2; }
cd "$3" || exit 2
ROOT=$(pwd)
command -v python3 >/dev/null || { echo "$0: python3 is needed" >&2; exit 2; }

TMP=$(mktemp -d "${TMPDIR:-/tmp}/fs-$1.XXXXXX")
trap 'rm -rf "$TMP"' EXIT

failed=0
n=0
pass() { n=$((n + 1)); echo "ok - $1"; }
flunk() {
	n=$((n + 1)); failed=$((failed + 1)); echo "not ok - $1"
	shift
	for l in "$@"; do echo "#   $l"; done
}
run_fs() {
	"$FS" "$@" >"$TMP/out" 2>"$TMP/err" </dev/null
	rc=$?
}
finish() {
	echo "# $n tests, $failed failed"
	[ "$failed" -eq 0 ]
}
