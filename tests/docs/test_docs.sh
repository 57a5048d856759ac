#!/usr/bin/env bash
# test_docs.sh - README.md and docs/ cannot go stale: every "$ " transcript
# prints what it shows (scripts/update-readme.py --check; timings masked
# only in blocks marked "timing") and every relative link resolves
# (scripts/check-links.py).  Both checkers are also shown to fail: on a
# copy with one number of a README transcript changed, and with one link
# broken.
#
# usage: tests/docs/test_docs.sh path/to/flightstand SOURCE_ROOT
. "$(dirname "$0")/../cli/lib.sh" docs "$@"

if python3 scripts/check-links.py . >"$TMP/links.out" 2>&1; then
	pass "docs: every relative link in README.md and docs/ resolves ($(tail -1 "$TMP/links.out"))"
else
	flunk "docs: every relative link in README.md and docs/ resolves" "$(cat "$TMP/links.out")"
fi
if python3 scripts/update-readme.py --check --fs "$FS" . >"$TMP/tr.out" 2>&1; then
	pass "docs: every transcript in README.md and docs/ prints what it shows"
else
	flunk "docs: every transcript in README.md and docs/ prints what it shows" "$(cat "$TMP/tr.out")"
fi

# the checkers fail on a stale number and a broken link: a copy of the
# docs beside the same models and presets
C=$TMP/copy
mkdir -p "$C"
cp -r README.md docs models presets scripts tour "$C"/
mkdir -p "$C/tests" && cp -r tests/data "$C/tests/"
python3 - "$C/README.md" <<'PY'
import sys, re
p = sys.argv[1]
s = open(p).read()
old = "  x0 peak to peak      0.03968 in"
if old not in s:
    sys.exit("README.md has no run transcript with x0 peak to peak 0.03968")
open(p, "w").write(s.replace(old, "  x0 peak to peak      0.03969 in", 1))
PY
line=$(grep -n "x0 peak to peak      0.03969 in" "$C/README.md" | head -1 | cut -d: -f1)
python3 scripts/update-readme.py --check --fs "$FS" "$C" README.md >"$TMP/stale.out" 2>&1
rc=$?
if [ "$rc" -eq 1 ] && grep -q "^README.md:$line: the transcript is stale" "$TMP/stale.out" &&
	grep -q "1 stale transcript" "$TMP/stale.out"; then
	pass "docs: a README transcript edited to a wrong number (0.03969) fails the check at README.md:$line"
else
	flunk "docs: a README transcript edited to a wrong number fails the check" "exit $rc" "$(head -5 "$TMP/stale.out")"
fi
sed -i 's/](docs\/physics.md)/](docs\/fysics.md)/' "$C/README.md"
if ! grep -q "](docs/fysics.md)" "$C/README.md"; then
	flunk "docs: a broken link fails the link check" "README.md links no docs/physics.md"
elif python3 scripts/check-links.py "$C" >"$TMP/bl.out" 2>&1; then
	flunk "docs: a broken link fails the link check" "$(cat "$TMP/bl.out")"
elif grep -q "docs/fysics.md: no such file" "$TMP/bl.out"; then
	pass "docs: a broken link (docs/fysics.md) fails the link check naming it"
else
	flunk "docs: a broken link fails the link check naming it" "$(cat "$TMP/bl.out")"
fi
finish
