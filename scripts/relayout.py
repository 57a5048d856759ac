#!/usr/bin/env python3
"""relayout.py - puts the core's flat src/ files into their layers' folders.

usage: scripts/relayout.py [ROOT]

Idempotent: run it on a tree in the flat layout, a tree already laid out,
or a merge of both, and it leaves the tree in the layered layout:

  (a) `git mv src/STEM.{c,h} src/FOLDER/` for every row of MOVES (a file
      already moved is skipped); a .c or .h left in src/ itself that is not
      in MOVES stops it, naming the file (add its row and run it again);
  (b) rewrites every `#include "x.h"` of a core or front-end header in
      src/, ui/, tests/ and bench/ (sources, headers and the C written by
      shell scripts) to the folder-qualified name, "model/config.h" (the
      core's include root is src/, the front ends' ui/), and every path
      src/STEM.c, src/STEM.h, src/STEM.[ch] in the tracked text files
      (docs, tests, scripts, meson files) to src/FOLDER/STEM...;
  (c) writes src/meson.build (one subdir per layer, lowest first) when it
      still holds the flat list, writes src/FOLDER/meson.build from its
      row of LAYERS when it is missing, and regenerates the source list
      of every src/FOLDER/meson.build from the .c files present; in
      ui/*/meson.build, the front ends' include root (fs_ui_inc).

Exit 0 when the tree is laid out, 2 on a file it cannot place.
"""
import os
import re
import subprocess
import sys

# (folder, what it holds, the layers directly below, external dependencies)
LAYERS = [
    ('base', 'the base utilities: status codes and errors, units, line '
     'reading, whole files, the one safe write, SHA-256, NLopt opened on '
     'first use',
     [], ['gsl_dep', 'nlopt_headers', 'dl_lib', 'threads_dep', 'm_dep']),
    ('files', 'files and formats: the file-format table, the one '
     'thrust-curve parser, its lint, a YAML node\'s position, the tour',
     ['base'], ['fyaml_dep']),
    ('model', 'the model and its inputs: masses and links, thrust curves, '
     'the stabilizer, one scenario (config), the preset vocabulary (field), '
     'the run metrics\' names, the preset in YAML',
     ['files'], ['gsl_dep', 'fyaml_dep', 'threads_dep', 'm_dep']),
    ('sim', 'the simulation and its steppers: the sensors\' noise, the '
     'equations, CVODE and its kernels, the exact hold and discrete '
     'stepper, the live computer, one firing',
     ['model'], ['cvode_dep', 'gsl_dep', 'm_dep']),
    ('analysis', 'stability and spectra: modes, Routh, loops and margins, '
     'root loci, the stand loop, the sampled loop, TSTI, Fourier, PSD',
     ['sim'], ['gsl_dep', 'm_dep']),
    ('engines', 'the engines that run many firings: sweeps, tuning, Monte '
     'Carlo and its sampler, stand against flight',
     ['analysis'], ['gsl_dep', 'nlopt_headers', 'threads_dep', 'm_dep']),
    ('live', 'live mode: the real-time loop, the rig backends, the log, '
     'the monitor, the protocol, identification',
     ['analysis'], ['nlopt_headers', 'zlib_dep', 'threads_dep', 'm_dep']),
]

# flat src/STEM.c and src/STEM.h -> src/FOLDER/
MOVES = {
    'status': 'base', 'units': 'base', 'lines': 'base', 'textfile': 'base',
    'safefile': 'base', 'sha256': 'base', 'nloptdl': 'base',
    'format': 'files', 'curvefile': 'files', 'lint': 'files',
    'yamlpos': 'files', 'tour': 'files',
    'model': 'model', 'thrust': 'model', 'stabilizer': 'model',
    'config': 'model', 'field': 'model', 'metric': 'model', 'preset': 'model',
    'noise': 'sim', 'system': 'sim', 'fastops': 'sim', 'integrate': 'sim',
    'expm': 'sim', 'computer': 'sim', 'discrete': 'sim', 'run': 'sim',
    'sweep': 'engines', 'tune': 'engines', 'mc': 'engines',
    'uncertainty': 'engines', 'fidelity': 'engines',
}

FOLDERS = [l[0] for l in LAYERS]
INCLUDE = re.compile(r'^(\s*#\s*include\s+")([^"/]+)(")', re.M)
PATH = re.compile(r'(?<![\w.-])src/(' + '|'.join(sorted(MOVES, key=len, reverse=True)) +
                  r')(\.\[ch\]|\.c|\.h)(?![\w])')
TEXT_EXT = ('.c', '.h', '.sh', '.md', '.py', '.build', '.txt', '.supp')


def die(msg):
    sys.exit('relayout.py: ' + msg)


def git(root, *args):
    return subprocess.run(['git', '-C', root] + list(args), check=True,
                          capture_output=True, text=True).stdout


def read(p):
    with open(p, encoding='utf-8') as f:
        return f.read()


class Tree:
    def __init__(self, root):
        self.root, self.changed = root, []

    def p(self, rel):
        return os.path.join(self.root, rel)

    def write(self, rel, text):
        if os.path.exists(self.p(rel)) and read(self.p(rel)) == text:
            return
        self.changed.append(rel)
        os.makedirs(os.path.dirname(self.p(rel)), exist_ok=True)
        with open(self.p(rel), 'w', encoding='utf-8') as f:
            f.write(text)


def move(t):
    """(a): git mv per MOVES; a stray file in src/ stops it."""
    stray, moves = [], []
    for name in sorted(os.listdir(t.p('src'))):
        stem, ext = os.path.splitext(name)
        if ext not in ('.c', '.h') or not os.path.isfile(t.p('src/' + name)):
            continue
        if stem not in MOVES:
            stray.append('src/' + name)
            continue
        dst = 'src/%s/%s' % (MOVES[stem], name)
        if os.path.exists(t.p(dst)):
            die('%s and %s both exist: merge them by hand' % ('src/' + name, dst))
        moves.append(('src/' + name, dst))
    if stray:
        die('%s: not in the MOVES table of scripts/relayout.py; give it its '
            'layer (a row STEM: FOLDER) and run it again' % ', '.join(stray))
    for src, dst in moves:
        print('move %s -> %s' % (src, dst))
        os.makedirs(os.path.dirname(t.p(dst)), exist_ok=True)
        git(t.root, 'mv', src, dst)
    return len(moves)


def headers(t):
    """basename -> qualified name, for the core (src/) and the front ends (ui/)."""
    out = {}
    for top in ('src', 'ui'):
        for folder in sorted(os.listdir(t.p(top))):
            d = t.p(top + '/' + folder)
            if not os.path.isdir(d):
                continue
            for name in sorted(os.listdir(d)):
                if name.endswith('.h'):
                    if name in out:
                        die('%s/%s/%s and %s: two headers of one name' %
                            (top, folder, name, out[name][1]))
                    out[name] = (folder + '/' + name, '%s/%s/%s' % (top, folder, name))
    return out


def tracked(t):
    files = git(t.root, 'ls-files', '-z').split('\0')
    return [f for f in files if f and os.path.isfile(t.p(f))]


def rewrite(t, hdrs):
    """(b): includes and paths."""
    me = os.path.relpath(os.path.abspath(__file__), t.root)
    n = 0
    for rel in tracked(t):
        if rel == me or not rel.endswith(TEXT_EXT):
            continue
        try:
            s = read(t.p(rel))
        except UnicodeDecodeError:
            continue
        new = s
        top = rel.split('/')[0]
        if top in ('src', 'ui', 'tests', 'bench') and rel.endswith(('.c', '.h', '.sh')):
            here = os.path.dirname(t.p(rel))

            def qualify(m):
                name = m.group(2)
                if name not in hdrs:
                    return m.group(0)
                # a test's own header beside it (test-util.h) stays
                if top in ('tests', 'bench') and os.path.exists(os.path.join(here, name)):
                    return m.group(0)
                return m.group(1) + hdrs[name][0] + m.group(3)
            new = INCLUDE.sub(qualify, new)
        new = PATH.sub(lambda m: 'src/%s/%s%s' % (MOVES[m.group(1)], m.group(1), m.group(2)), new)
        if new != s:
            n += 1
            t.write(rel, new)
    return n


SRC_MESON = '''\
# libflightstand, the core: never prints, never includes curses.  One
# static library per layer, lowest first, each linking only the layers
# below it (docs/hacking.md, Layout); a header is included by its
# folder's name ("model/config.h") from this one include root.
fs_src_inc = include_directories('.')
fs_layers = {}
%s
# The whole core, for the front ends, the tests and the benchmarks.
flightstand_dep = declare_dependency(dependencies : [%s])
'''

FOLDER_MESON = '''\
%(head)s
fs_%(folder)s_sources = files(
)
fs_%(folder)s_deps = [%(deps)s]
fs_%(folder)s_lib = static_library('fs_%(folder)s', fs_%(folder)s_sources,
  include_directories : fs_src_inc, implicit_include_directories : false,
  dependencies : fs_%(folder)s_deps)
fs_%(folder)s_dep = declare_dependency(link_with : fs_%(folder)s_lib,
  include_directories : fs_src_inc, dependencies : fs_%(folder)s_deps)
fs_layers += {'%(folder)s' : [fs_%(folder)s_lib, fs_%(folder)s_deps]}
'''


def wrap(text, width=72, prefix='# '):
    out, line = [], ''
    for w in text.split():
        if line and len(prefix + line + ' ' + w) > width:
            out.append(prefix + line)
            line = w
        else:
            line = (line + ' ' + w) if line else w
    out.append(prefix + line)
    return '\n'.join(out)


def meson(t):
    """(c): src/meson.build, src/FOLDER/meson.build, the ui include root."""
    top = read(t.p('src/meson.build'))
    if "subdir('base')" not in top:
        above = set(FOLDERS) - {b for l in LAYERS for b in l[2]}
        t.write('src/meson.build', SRC_MESON % (
            '\n'.join("subdir('%s')" % f for f in FOLDERS),
            ', '.join('fs_%s_dep' % f for f in FOLDERS if f in above)))
    for folder, what, below, deps in LAYERS:
        rel = 'src/%s/meson.build' % folder
        if os.path.exists(t.p(rel)):
            s = read(t.p(rel))
        else:
            links = ('the layer%s below it (%s) and outside libraries' % (
                's' if len(below) > 1 else '', ', '.join(below)) if below
                else 'outside libraries')
            s = FOLDER_MESON % {
                'head': wrap('%s: %s.  Links only %s.' % (folder, what, links)),
                'folder': folder,
                'deps': ', '.join(['fs_%s_dep' % b for b in below] + deps)}
        d = t.p('src/' + folder)
        present = set(sorted(n for n in os.listdir(d) if n.endswith('.c'))) if os.path.isdir(d) else set()
        lst = re.compile(r'(fs_%s_sources = files\()[^)]*(\))' % folder)
        if not lst.search(s):
            die('%s: no "fs_%s_sources = files(...)" list to regenerate' % (rel, folder))
        body = ''.join("\n  '%s'," % n for n in sorted(present)) + '\n'
        s = lst.sub(lambda m: m.group(1) + body + m.group(2), s, count=1)
        t.write(rel, s)
    # the front ends: one include root, ui/
    ui = read(t.p('ui/meson.build'))
    if 'fs_ui_inc' not in ui:
        ui = ('# The front ends\' include root: a header by its folder\'s name '
              '("tui/tui.h").\nfs_ui_inc = include_directories(\'.\')\n' + ui)
        t.write('ui/meson.build', ui)
    for folder in sorted(os.listdir(t.p('ui'))):
        rel = 'ui/%s/meson.build' % folder
        if not os.path.exists(t.p(rel)):
            continue
        s = read(t.p(rel)).replace("include_directories('.')", 'fs_ui_inc')
        s = ui_static_libs(s)
        t.write(rel, s)


def ui_static_libs(s):
    """Every static_library( call of a front end compiles with fs_ui_inc."""
    out, i = [], 0
    for m in re.finditer(r'static_library\(', s):
        if m.start() < i:
            continue
        depth, j = 0, m.end() - 1
        while j < len(s):
            c = s[j]
            if c == "'":
                j = s.index("'", j + 1)
            elif c == '#':
                j = s.index('\n', j)
            elif c == '(':
                depth += 1
            elif c == ')':
                depth -= 1
                if depth == 0:
                    break
            j += 1
        call = s[m.start():j + 1]
        if 'include_directories' not in call:
            k = (re.search(r'\n(\s+)dependencies\s*:', call) or
                 re.search(r'\n(\s+)c_args\s*:', call))
            if k:
                call = (call[:k.start()] + '\n' + k.group(1) + 'include_directories : fs_ui_inc,' +
                        call[k.start():])
            else:
                call = call[:-1] + ',\n  include_directories : fs_ui_inc)'
        out.append(s[i:m.start()] + call)
        i = j + 1
    out.append(s[i:])
    return ''.join(out)


def main():
    args = sys.argv[1:]
    root = os.path.abspath(args[0] if args else
                           os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
    if not os.path.isfile(os.path.join(root, 'src', 'meson.build')):
        die('%s: not a flightstand tree (no src/meson.build)' % root)
    t = Tree(root)
    moved = move(t)
    hdrs = headers(t)
    n = rewrite(t, hdrs)
    meson(t)
    for rel in t.changed:
        print('wrote ' + rel)
    print('relayout.py: %d files moved, %d files rewritten, %d written in all' %
          (moved, n, len(set(t.changed))))


if __name__ == '__main__':
    main()
