#!/usr/bin/env python3
"""Checks every relative link in README.md and docs/*.md: the file it
names exists, and a #fragment names a heading of that file (GitHub's
anchors: lower case, punctuation dropped, spaces to hyphens).  Prints one
line per broken link (FILE:LINE: the link and why) and exits 1 if any.

usage: check-links.py [ROOT]"""
import glob
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "."
LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")

def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")

def anchors(path):
    out, fence = set(), False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            fence = not fence
        elif not fence and line.startswith("#"):
            base = slug(line.lstrip("#"))
            k, a = 0, base
            while a in out:
                k += 1
                a = "%s-%d" % (base, k)
            out.add(a)
    return out

bad = 0
files = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))
for path in files:
    fence = False
    for n, line in enumerate(open(path, encoding="utf-8"), 1):
        if line.startswith("```"):
            fence = not fence
            continue
        if fence:
            continue
        for target in LINK.findall(re.sub(r"`[^`]*`", "", line)):
            if re.match(r"^[a-z]+:", target):
                continue  # http:, https:, mailto:
            file, _, frag = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file)) if file else path
            why = None
            if not os.path.exists(dest):
                why = "no such file"
            elif frag and dest.endswith(".md") and frag not in anchors(dest):
                why = "no heading #%s in %s" % (frag, os.path.relpath(dest, ROOT))
            if why:
                bad += 1
                print("%s:%d: %s: %s" % (os.path.relpath(path, ROOT), n, target, why))
print("%d broken link%s in %d files" % (bad, "" if bad == 1 else "s", len(files)))
sys.exit(1 if bad else 0)
