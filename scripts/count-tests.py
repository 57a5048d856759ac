#!/usr/bin/env python3
"""Counts test cases over meson test logs: cmocka cases ("[       OK ]",
"[  FAILED  ]" per case), shell cases ("ok - " / "not ok - "), and a test
program that failed without reporting cases as one failure.  Prints the
closing line "N passed, N failed"; exits 1 if anything failed."""
import json
import re
import sys

passed = failed = 0
for path in sys.argv[1:]:
    with open(path) as f:
        for line in f:
            t = json.loads(line)
            out = t.get("stdout", "") or ""
            ok = len(re.findall(r"^\[       OK \] ", out, re.M))
            bad = len(re.findall(r"^\[  FAILED  \] (?!\d+ test)\S", out, re.M))
            ok += len(re.findall(r"^ok - ", out, re.M))
            bad += len(re.findall(r"^not ok - ", out, re.M))
            if t.get("result") != "OK" and bad == 0:
                bad = 1
            passed += ok
            failed += bad
print(f"{passed} passed, {failed} failed")
sys.exit(1 if failed or passed == 0 else 0)
