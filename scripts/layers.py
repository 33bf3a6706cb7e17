#!/usr/bin/env python3
"""scripts/layers.py [BUILD]: the layering checks of issue 38.

1. Includes: every #include "dir/file.h" of src/, optim/, studies/, report/
   against the layer order (lowest first) base; physics, fe, signal; io;
   solve; optim; studies, report, bench; cli.  An include of a higher layer
   is listed.
2. Calls: the undefined symbols of every object under BUILD (default build,
   the release objects, not build/testing or build/tests) matched to the
   object that defines them (nm), and the loops of files that call each
   other (strongly connected components of that graph, and the calls that
   go up a layer) listed.
Exit status 0 when nothing is listed but the loops named in KEPT."""
import glob, os, re, subprocess, sys
LAYER = {'base': 0, 'physics': 1, 'fe': 1, 'signal': 1, 'io': 2, 'solve': 3, 'optim': 4,
         'studies': 5, 'report': 5, 'bench': 5, 'cli': 6}
KEPT = [{'src/io/config_yaml.c', 'src/io/config_scenario.c'}]
def layer(path):
    p = path.split('/')
    return p[1] if p[0] == 'src' else p[0]
bad = 0
for f in sorted(glob.glob('src/*/*.[ch]') + glob.glob('optim/*.[ch]') + glob.glob('studies/*.[ch]') +
                glob.glob('report/*.[ch]')):
    for m in re.finditer(r'#include "([^"]+)"', open(f).read()):
        d = m.group(1).split('/')[0]
        if d in LAYER and LAYER[d] > LAYER[layer(f)]:
            print('include up a layer:', f, '->', m.group(1)); bad += 1
build = sys.argv[1] if len(sys.argv) > 1 else 'build'
# objects whose source is gone (a file moved since the last build) are stale
objs = [o for o in glob.glob(build + '/**/*.o', recursive=True)
        if '/testing/' not in o and '/tests/' not in o and '/bench/' not in o
        and os.path.exists(os.path.relpath(o, build)[:-2] + '.c')]
defs, undef = {}, {}
for o in objs:
    src = os.path.relpath(o, build)[:-2] + '.c'
    out = subprocess.run(['nm', o], capture_output=True, text=True).stdout
    undef[src] = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in 'TDBR':
            defs[parts[2]] = src
        elif len(parts) == 2 and parts[0] == 'U':
            undef[src].add(parts[1])
edges = {s: {defs[u] for u in us if u in defs and defs[u] != s} for s, us in undef.items()}
for s, ts in sorted(edges.items()):
    for t in sorted(ts):
        if LAYER.get(layer(t), 0) > LAYER.get(layer(s), 0):
            print('call up a layer:', s, '->', t); bad += 1
# Tarjan's strongly connected components
index, low, stack, on, sccs, n = {}, {}, [], set(), [], [0]
sys.setrecursionlimit(10000)
def visit(v):
    index[v] = low[v] = n[0]; n[0] += 1; stack.append(v); on.add(v)
    for w in edges.get(v, ()):
        if w not in index: visit(w); low[v] = min(low[v], low[w])
        elif w in on: low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        c = set()
        while True:
            w = stack.pop(); on.discard(w); c.add(w)
            if w == v: break
        if len(c) > 1: sccs.append(c)
for v in sorted(edges):
    if v not in index: visit(v)
for c in sccs:
    kept = c in KEPT
    print('loop of files%s:' % (' (kept, docs/model.md)' if kept else ''), ' <-> '.join(sorted(c)))
    bad += not kept
print(f'{len(objs)} objects, {bad} finding(s)')
sys.exit(1 if bad else 0)
