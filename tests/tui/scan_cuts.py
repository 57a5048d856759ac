#!/usr/bin/env python3
"""Scans golden screens for text run into a box's right border: a letter
or digit directly left of a box's right edge (a vertical line whose column
rises to a top-right corner), which is how a number cut by the frame looks.
A text that does not fit must end in the cut mark (U+2026, or ~ in ASCII
mode) or leave a blank before the border.  Prints FILE:ROW:COL: TEXT per
finding and exits 1 if any.

usage: scan_cuts.py GOLDEN..."""
import sys

CORNERS = set("┐┤╮")
findings = 0
for path in sys.argv[1:]:
    rows = [list(l.rstrip("\n")) for l in open(path, encoding="utf-8")]
    for r, row in enumerate(rows):
        for c, ch in enumerate(row):
            if ch != "│" or c == 0:
                continue
            up = r - 1
            while up >= 0 and c < len(rows[up]) and rows[up][c] == "│":
                up -= 1
            if up < 0 or c >= len(rows[up]) or rows[up][c] not in CORNERS:
                continue  # an axis or a left edge, not a box's right edge
            left = row[c - 1]
            if left.isalnum():
                start = c - 1
                while start > 0 and row[start - 1] not in " │":
                    start -= 1
                findings += 1
                print("%s:%d:%d: '%s' runs into the box's border" %
                      (path, r + 1, c + 1, "".join(row[start:c])))
sys.exit(1 if findings else 0)
