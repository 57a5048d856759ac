#!/usr/bin/env python3
"""Re-runs the example commands in README.md and docs/*.md and writes their
real output back.  A fenced block whose lines start with "$ " is a transcript: each
command is run from the repository root (flightstand = build/ui/cli/flightstand)
and its output replaces the lines up to the next command.  Blocks with an
elided line ("    ..." or "  ...") are left alone, as are benchmarks
(their numbers are measured, not reproduced)."""
import re
import subprocess
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else "."
FS = "build/ui/cli/flightstand"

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

def update_file(path):
    text = open(path).read()
    parts = text.split("```")
    for i in range(1, len(parts), 2):
        body = parts[i]
        nl = body.find("\n")
        head, rest = body[:nl + 1], body[nl + 1:]
        if rest.startswith("$ "):
            parts[i] = head + update(rest.rstrip("\n")) + "\n"
    open(path, "w").write("```".join(parts))

import glob
for path in [f"{ROOT}/README.md"] + sorted(glob.glob(f"{ROOT}/docs/*.md")):
    update_file(path)
