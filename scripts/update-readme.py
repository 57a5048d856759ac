#!/usr/bin/env python3
"""Re-runs the example commands in README.md and docs/*.md and writes their
real output back.  A fenced block whose lines start with "$ " is a transcript: each
command is run from the repository root (flightstand = build/ui/cli/flightstand)
and its output replaces the lines up to the next command.  Blocks with an
elided line ("    ..." or "  ...") are left alone, as are benchmarks
(their numbers are measured, not reproduced).

usage: update-readme.py [--check] [--fs BINARY] [ROOT [FILE...]]
  --check      write nothing: re-run every transcript and fail (exit 1),
               naming the file and line, where the output differs.  A
               block whose fence says "timing" (```console timing) depends
               on the clock: there, and only there, durations (a number
               with ms, us or s), rates and the counts a timed warm-up
               sets (cycles, log blocks and bytes) are masked before
               comparing; updating such a block keeps its old text when
               only those differ.  A block whose fence says "machine"
               (two processes over a socket on the wall clock) can end
               otherwise on a loaded machine: --check does not run it.
  --fs BINARY  the flightstand binary (default build/ui/cli/flightstand)"""
import os
import re
import subprocess
import sys

args = sys.argv[1:]
CHECK = "--check" in args
if CHECK:
    args.remove("--check")
FS = "build/ui/cli/flightstand"
if "--fs" in args:
    i = args.index("--fs")
    FS = os.path.abspath(args[i + 1])
    del args[i:i + 2]
ROOT = args[0] if args else "."
ONLY = args[1:]  # the files (relative to ROOT) to read; default all
# what the clock decides: durations and rates, and the counts a timed
# warm-up or a wall-clock rig sets (cycles run, log blocks and bytes)
TIMING = re.compile(r"[0-9][0-9.,]*(e[-+]?[0-9]+)? ?(ms|us|µs|s|points/s|/s|cycles|blocks|bytes)\b"
                    r"|[0-9]+ of [0-9]+ bytes|cycles? [0-9]+|\(0\.\.[0-9]+\)"
                    r"|[0-9]+ samples sent, [0-9]+ commands|\"wall_ms\": [0-9.e+-]+"
                    r"|[0-9]+ received, [0-9]+ used|(us|ms)( (p[0-9.]+|max) [0-9.]+)+")
problems = []

def run(cmd):
    shell = re.sub(r"(^|[;&|] *)flightstand ", r"\1" + FS + " ", cmd)
    p = subprocess.run(shell, shell=True, cwd=ROOT, capture_output=True, text=True)
    out = p.stdout + p.stderr
    return out.rstrip("\n").split("\n") if out.strip() else []

def update(block):
    lines = block.split("\n")
    if any(re.match(r"^\s*\.\.\.", l) for l in lines) or any("bench" in l for l in lines if l.startswith("$ ")):
        return block
    if not lines or not lines[0].startswith("$ "):
        return block
    out = []
    i = 0
    while i < len(lines):
        l = lines[i]
        i += 1
        if not l.startswith("$ "):
            continue
        # a command continued with a trailing backslash: its next lines too
        cmd = [l]
        while cmd[-1].endswith("\\") and i < len(lines):
            cmd.append(lines[i])
            i += 1
        out.extend(cmd)
        out.extend(run("\n".join(cmd)[2:]))
    return "\n".join(out)

def masked(text):
    return TIMING.sub("<t>", text)

def compare(path, line0, timing, old, new):
    """Records the first differing line of a transcript (check mode)."""
    a, b = old.split("\n"), new.split("\n")
    if timing:
        a, b = [masked(x) for x in a], [masked(x) for x in b]
    if a == b:
        return
    k = next((j for j, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    want = a[k] if k < len(a) else "(end of the transcript)"
    got = b[k] if k < len(b) else "(no more output)"
    problems.append("%s:%d: the transcript is stale\n    shown: %s\n    now:   %s"
                    % (os.path.relpath(path, ROOT), line0 + k, want, got))

def update_file(path):
    text = open(path).read()
    parts = text.split("```")
    line = 1
    for i in range(len(parts)):
        if i % 2 == 1:
            body = parts[i]
            nl = body.find("\n")
            head, rest = body[:nl + 1], body[nl + 1:]
            if rest.startswith("$ ") and not (CHECK and "machine" in head):
                old = rest.rstrip("\n")
                new = update(old)
                if "timing" in head and masked(old) == masked(new):
                    new = old
                if CHECK:
                    compare(path, line + 1, "timing" in head, old, new)
                parts[i] = head + new + "\n"
        line += parts[i].count("\n")
    if not CHECK:
        open(path, "w").write("```".join(parts))

import glob
paths = [f"{ROOT}/{f}" for f in ONLY] or [f"{ROOT}/README.md"] + sorted(glob.glob(f"{ROOT}/docs/*.md"))
for path in paths:
    update_file(path)
if CHECK:
    for p in problems:
        print(p)
    print("%d stale transcript%s" % (len(problems), "" if len(problems) == 1 else "s"))
    sys.exit(1 if problems else 0)
