#!/usr/bin/env python3
"""check_layers.py - the core's layers point one way (docs/hacking.md, Layout).

usage: tests/layers/check_layers.py SOURCE_ROOT BUILD_SRC_DIR NM

The layers and what each one sits on are read from the meson files that
build them: src/meson.build's subdir() order and each src/LAYER/meson.build's
fs_LAYER_deps (its fs_OTHER_dep entries).  A layer may use its own folder
and every layer below it, directly or through another; a layer above it,
or a sibling room (neither below the other), it may not.

  includes: every #include "..." in src/ names its header by folder
            ("model/config.h"), the header is the core's (src/FOLDER/),
            and FOLDER is the file's own layer or one below it;
  builds:   every .c of a layer's folder is in its meson list;
  ui:       every #include "..." in ui/ names its header by folder too;
  symbols:  every symbol a layer's archive (BUILD_SRC_DIR/LAYER/libfs_LAYER.a)
            takes from another layer's archive is defined in a layer below.

Then the checker is shown to fail: on a copy of src/ with a bad include of
each kind written into it, and on the symbol tables with a call upward and
a call into a sibling added.  Prints "ok - NAME" / "not ok - NAME"; exits 1
when any is not ok.
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
FAILS = [0]


def say(ok, name, detail=()):
    print(('ok - ' if ok else 'not ok - ') + 'layers: ' + name)
    for d in list(detail)[:12]:
        print('#   ' + d)
    if not ok:
        FAILS[0] += 1


def read(p):
    with open(p, encoding='utf-8') as f:
        return f.read()


def layers(src):
    """[(layer, set of layers directly below)] in subdir order, from meson."""
    order = re.findall(r"^subdir\('([\w-]+)'\)", read(os.path.join(src, 'meson.build')), re.M)
    out = []
    for name in order:
        m = re.search(r'fs_%s_deps\s*=\s*\[([^\]]*)\]' % re.escape(name),
                      read(os.path.join(src, name, 'meson.build')))
        if not m:
            sys.exit('check_layers.py: src/%s/meson.build has no fs_%s_deps list' % (name, name))
        below = set(re.findall(r'fs_(\w+)_dep\b', m.group(1))) & set(order)
        out.append((name, below))
    return out


def closure(table):
    """layer -> every layer below it (direct or through another)."""
    direct = dict(table)
    seen = {}

    def down(l, path=()):
        if l in path:
            sys.exit('check_layers.py: the layers form a cycle: ' + ' -> '.join(path + (l,)))
        if l not in seen:
            seen[l] = set()
            for b in direct[l]:
                seen[l] |= {b} | down(b, path + (l,))
        return seen[l]
    for l in direct:
        down(l)
    return seen


def relation(f, g, below):
    """Why layer f may not use layer g, or None when it may."""
    if g == f or g in below[f]:
        return None
    if f in below[g]:
        return '%s is above %s' % (g, f)
    return '%s and %s are sibling rooms (neither is below the other)' % (g, f)


def check_includes(src):
    """Errors of src/: includes, stray files, unbuilt sources; and the count."""
    table = layers(src)
    below = closure(table)
    names = [l for l, _ in table]
    errs, n = [], 0
    for entry in sorted(os.listdir(src)):
        p = os.path.join(src, entry)
        if os.path.isfile(p) and entry.endswith(('.c', '.h')):
            errs.append('src/%s: outside every layer\'s folder' % entry)
        elif os.path.isdir(p) and entry not in names:
            errs.append('src/%s/: not a layer (no subdir(\'%s\') in src/meson.build)' % (entry, entry))
    for f in names:
        d = os.path.join(src, f)
        build = read(os.path.join(d, 'meson.build'))
        for entry in sorted(os.listdir(d)):
            if not entry.endswith(('.c', '.h')):
                continue
            rel = 'src/%s/%s' % (f, entry)
            if entry.endswith('.c') and "'%s'" % entry not in build:
                errs.append('%s: not in src/%s/meson.build\'s list, so never built or checked' % (rel, f))
            for no, line in enumerate(read(os.path.join(d, entry)).splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                n += 1
                inc = m.group(1)
                where = '%s:%d: #include "%s"' % (rel, no, inc)
                if '/' not in inc:
                    hint = ('; write "%s/%s"' % (f, inc)
                            if os.path.exists(os.path.join(d, inc)) else '')
                    errs.append('%s: a header is named by its folder%s' % (where, hint))
                    continue
                g = inc.split('/')[0]
                if g not in names or not os.path.isfile(os.path.join(src, inc)):
                    errs.append('%s: not a header of the core (src/LAYER/NAME.h); the core '
                                'never includes a front end\'s' % where)
                    continue
                why = relation(f, g, below)
                if why:
                    lower = [l for l in names if l in below[f]]
                    errs.append('%s: %s; %s' % (where, why, (
                        '%s may include %s and its own' % (f, ', '.join(lower)) if lower
                        else '%s includes only its own' % f)))
    return errs, n


def check_ui(root):
    """Every #include "..." of ui/ names its header by folder, the core's
    (src/) or a front end's (ui/)."""
    errs, n = [], 0
    ui = os.path.join(root, 'ui')
    for folder in sorted(os.listdir(ui)):
        d = os.path.join(ui, folder)
        if not os.path.isdir(d):
            continue
        for entry in sorted(os.listdir(d)):
            if not entry.endswith(('.c', '.h')):
                continue
            for no, line in enumerate(read(os.path.join(d, entry)).splitlines(), 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                n += 1
                inc = m.group(1)
                if '/' not in inc or not any(os.path.isfile(os.path.join(root, top, inc))
                                             for top in ('src', 'ui')):
                    errs.append('ui/%s/%s:%d: #include "%s": a header is named by its folder, '
                                'from src/ or ui/ ("model/config.h", "tui/tui.h")' %
                                (folder, entry, no, inc))
    return errs, n


def symbols(build, nm, names):
    """layer -> (defined {sym: member}, undefined [(member, sym)])."""
    out = {}
    for l in names:
        a = os.path.join(build, l, 'libfs_%s.a' % l)
        if not os.path.exists(a):
            sys.exit('check_layers.py: %s: no archive (is the tree built?)' % a)
        text = subprocess.run([nm, '-A', a], check=True, capture_output=True, text=True).stdout
        defined, undefined = {}, []
        for line in text.splitlines():
            head, _, rest = line.rpartition(': ')
            if not head:
                head, _, rest = line.partition(':')
            member = os.path.basename(head.split(':')[-1])
            parts = rest.split()
            if len(parts) == 2 and parts[0] == 'U':
                undefined.append((member, parts[1]))
            elif len(parts) == 3 and parts[1] in 'TDBRVWGS':
                defined[parts[2]] = member
        out[l] = (defined, undefined)
    return out


def check_symbols(tabs, below, names):
    errs, n = [], 0
    owner = {}
    for l in names:
        for s, member in tabs[l][0].items():
            owner.setdefault(s, (l, member))
    for f in names:
        for member, s in tabs[f][1]:
            if s not in owner or owner[s][0] == f:
                continue
            n += 1
            g, where = owner[s]
            why = relation(f, g, below)
            if why:
                errs.append('src/%s/%s calls %s, defined in src/%s/%s: %s' % (
                    f, member.replace('.c.o', '.c'), s, g, where.replace('.c.o', '.c'), why))
    return errs, n


def first_c(src, layer):
    return sorted(e for e in os.listdir(os.path.join(src, layer)) if e.endswith('.c'))[0]


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__.split('\n\n')[1])
    root, build, nm = sys.argv[1:]
    src = os.path.join(root, 'src')
    table = layers(src)
    names = [l for l, _ in table]
    below = closure(table)

    errs, n = check_includes(src)
    say(not errs, 'every #include of src/ names its folder and a layer at or below '
        'its own (%d includes, layers %s)' % (n, ' < '.join(names)), errs)

    errs, n = check_ui(root)
    say(not errs and n > 0, 'every #include of ui/ names its folder (%d includes)' % n, errs)

    tabs = symbols(build, nm, names)
    errs, n = check_symbols(tabs, below, names)
    say(not errs and n > 0, 'every symbol a layer takes from another is defined below it '
        '(%d references between layers)' % n, errs)

    # The include check, shown to fail: one bad include of each kind in a copy.
    top, mid, low = names[-1], names[len(names) // 2], names[0]
    sib = [l for l in names if l != top and relation(top, l, below) and relation(l, top, below)]
    tmp = tempfile.mkdtemp(prefix='fs-layers-')
    try:
        copy = os.path.join(tmp, 'src')
        shutil.copytree(src, copy, ignore=lambda d, es: [e for e in es if e.startswith('build')])
        bad = {}

        def inject(layer, inc, expect):
            name = first_c(copy, layer)
            p = os.path.join(copy, layer, name)
            lines = read(p).splitlines(True)
            lines.append('#include "%s"\n' % inc)
            with open(p, 'w', encoding='utf-8') as fp:
                fp.writelines(lines)
            bad['src/%s/%s:%d: #include "%s"' % (layer, name, len(lines), inc)] = expect
        up = [h for h in sorted(os.listdir(os.path.join(copy, mid))) if h.endswith('.h')][0]
        inject(low, '%s/%s' % (mid, up), '%s is above %s' % (mid, low))
        if sib:
            sh = [h for h in sorted(os.listdir(os.path.join(copy, top))) if h.endswith('.h')][0]
            inject(sib[0], '%s/%s' % (top, sh), 'sibling rooms')
        own = [h for h in sorted(os.listdir(os.path.join(copy, mid))) if h.endswith('.h')][0]
        inject(mid, own, 'named by its folder; write "%s/%s"' % (mid, own))
        inject(mid, 'tui/tui.h', 'not a header of the core')
        with open(os.path.join(copy, low, 'stray.c'), 'w') as fp:
            fp.write('int fs_stray;\n')
        bad['src/%s/stray.c: not in' % low] = 'never built'
        errs, _ = check_includes(copy)
        missed = [k for k, v in bad.items()
                  if not any(e.startswith(k) and v in e for e in errs)]
        say(not missed and len(errs) == len(bad),
            'the include check fails on each bad include written into a copy of src/ '
            '(%d of %d caught: upward, sibling, unqualified, a front end\'s header, an '
            'unbuilt file)' % (len(bad) - len(missed), len(bad)),
            ['missed: ' + k for k in missed] + ['said: ' + e for e in errs])
    finally:
        shutil.rmtree(tmp)

    # The symbol check, shown to fail: a call upward and one into a sibling.
    some = {l: next(iter(sorted(tabs[l][0]))) for l in names if tabs[l][0]}
    tabs[low][1].append((first_c(src, low) + '.o', some[top]))
    want = ['%s is above %s' % (top, low)]
    if sib:
        tabs[sib[0]][1].append((first_c(src, sib[0]) + '.o', some[top]))
        want.append('sibling rooms')
    errs, _ = check_symbols(tabs, below, names)
    missed = [w for w in want if not any(w in e for e in errs)]
    say(not missed and len(errs) == len(want),
        'the symbol check fails on a call from %s into %s%s added to the tables' % (
            low, top, ' and one from %s into %s' % (sib[0], top) if sib else ''),
        ['missed: ' + w for w in missed] + ['said: ' + e for e in errs])
    sys.exit(1 if FAILS[0] else 0)


if __name__ == '__main__':
    main()
