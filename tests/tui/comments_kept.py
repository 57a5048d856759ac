#!/usr/bin/env python3
"""Whether a saved preset kept the comments of the files it came from.

usage: comments_kept.py SAVED PRESET [MODEL]
Every comment of PRESET (a '#' at a line's start or after a blank, outside
quotes) is in SAVED in PRESET's order; every comment of MODEL (the model
file PRESET names) is in SAVED too (its closing comments move above the
model, which a save writes inline).  Prints what is missing; exits 1 then."""
import sys,re
def comments(path):
    out=[]
    for l in open(path, encoding='utf-8'):
        l=l.rstrip('\n')
        q=None
        for i,ch in enumerate(l):
            if q:
                if ch==q: q=None
            elif ch in '"\'': q=ch
            elif ch=='#' and (i==0 or l[i-1] in ' \t'):
                out.append(l[i:]); break
    return out
got=comments(sys.argv[1])
miss=[]
j=0
for c in comments(sys.argv[2]):
    try:
        j=got.index(c,j)+1
    except ValueError:
        miss.append(sys.argv[2]+": "+c)
left=list(got)
for c in (comments(sys.argv[3]) if len(sys.argv) > 3 else []):
    if c in left:
        left.remove(c)
    else:
        miss.append(sys.argv[3]+": "+c)
for m in miss: print("missing:", m)
sys.exit(1 if miss else 0)
