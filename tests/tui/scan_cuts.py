#!/usr/bin/env python3
"""Scans screen dumps (the golden screens) for cut text.

Two findings:
- text run into a box's right border: a letter, a digit or a unit's
  closing character directly left of a box's right edge (a vertical line
  whose column rises to a top-right corner: Unicode, or '|' up to a '+'
  with '-' on its left in --ascii mode), which is how a number cut by the
  frame looks.  Every text in a box leaves a blank before the border or
  ends in the cut mark (U+2026, or ~ in ASCII mode), so a text that just
  fits is never taken for a cut one;
- a number cut with the mark: a digit directly followed by the cut mark
  (a number that does not fit is shown in fewer digits, or the mark
  replaces it whole).

Charts' braille, box and block characters touching a border are not text.
Prints FILE:ROW:COL: what per finding and exits 1 if any, else 0.

usage: scan_cuts.py DUMP..."""
import sys

CORNERS = set("┐┤╮")
MARKS = set("…~")
TEXT_PUNCT = set(")]%'\"")


def is_text(ch):
    """A character that belongs to text (not to a chart or a frame)."""
    if ch.isalnum() or ch in TEXT_PUNCT:
        return True
    o = ord(ch)
    if o < 128:
        return False
    # box drawing, block elements, braille: drawings, not text
    return not (0x2500 <= o <= 0x259F or 0x2800 <= o <= 0x28FF or ch in MARKS)


def right_edge(rows, r, c, ascii_box):
    """Whether (r, c) is on a box's right edge."""
    line = "|" if ascii_box else "│"
    up = r - 1
    while up >= 0 and c < len(rows[up]) and rows[up][c] == line:
        up -= 1
    if up < 0 or c >= len(rows[up]):
        return False
    top = rows[up][c]
    if ascii_box:
        return top == "+" and c > 0 and rows[up][c - 1] == "-" and \
            (c + 1 >= len(rows[up]) or rows[up][c + 1] != "-")
    return top in CORNERS


def scan(path):
    found = 0
    rows = [list(l.rstrip("\n")) for l in open(path, encoding="utf-8")]
    for r, row in enumerate(rows):
        for c, ch in enumerate(row):
            if c > 0 and ch in MARKS and row[c - 1].isdigit():
                start = c - 1
                while start > 0 and row[start - 1] not in " │|":
                    start -= 1
                found += 1
                print("%s:%d:%d: '%s' is a number cut with the mark" %
                      (path, r + 1, start + 1, "".join(row[start:c + 1])))
            if ch not in "│|" or c == 0:
                continue
            if not right_edge(rows, r, c, ch == "|"):
                continue  # an axis or a left edge, not a box's right edge
            if is_text(row[c - 1]):
                start = c - 1
                while start > 0 and row[start - 1] not in " │|":
                    start -= 1
                found += 1
                print("%s:%d:%d: '%s' runs into the box's border" %
                      (path, r + 1, c + 1, "".join(row[start:c])))
    return found


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    findings = sum(scan(p) for p in argv[1:])
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
