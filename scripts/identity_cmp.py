#!/usr/bin/env python3
"""scripts/identity_cmp.py A B: (the outputs of scripts/identity.sh) every output file under A and B compared after normalising
what legitimately differs run to run (paths A/B, wall times, timestamps,
provenance commit/host, pids).  JSON compared as text after dropping those
keys (key order kept); sqlite stores compared by table dumps without their
time columns; the rest as text with the same substitutions."""
import sys, os, re, json, sqlite3, collections
A, B = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
DROP = {'wall_s', 'elapsed_s', 'started', 'finished', 'time', 'timestamp', 'date', 'commit',
        'host', 'hostname', 'pid', 'wall_time_s', 'cpu_s', 'when', 'user', 'binary',
        'sim_wall_s', 't_rhs_s', 't_jac_s', 'rhs_s', 'jac_s', 'solve_s', 'wall', 'created',
        'version', 'argv', 'cwd', 'seconds', 'sec_per_eval', 'runtime_s',
        'jacobian_s', 'linear_solver_s', 'sampling_s', 'rhs_s'}
TIMEPAT = [
    (re.compile(r'wall time</th><td class="n">[^<]*'), 'wall time</th><td class="n">T'),
    (re.compile(r'^\S+ \d+\.\d+ s$', re.M), 'TIME LINE'),
    (re.compile(r'\S*/build/gesopt(_test)?'), 'BIN'),
    (re.compile(r'\(commit [^)]*\)'), '(commit COMMIT)'),
    (re.compile(r'run: commit</th><td><code>[^<]*</code>'), 'run: commit</th><td><code>COMMIT</code>'),
    (re.compile(r'.*FNV-1a 64 of store[^\n]*\.sqlite.*'), 'FNV of a store'),
    (re.compile(r'\d{4}-\d\d-\d\d[T ]\d\d:\d\d:\d\d(\.\d+)?Z?'), 'TIMESTAMP'),
    (re.compile(r'\b\d+(\.\d+)? ?(s|ms)\b(?! ?[a-z(/])'), 'T s'),
    (re.compile(r'(wall|in|took|time)[ =:]+\d+(\.\d+)?'), r'\1 T'),
    (re.compile(r'PID \d+|pid \d+'), 'PID'),
    (re.compile(r'gesopt [0-9a-f]{7}(-dirty)?'), 'gesopt COMMIT'),
    (re.compile(r'commit [0-9a-f]{7,40}(-dirty)?'), 'commit COMMIT'),
]
def norm_text(s, root):
    s = s.replace(root, 'ROOT')
    for p, r in TIMEPAT: s = p.sub(r, s)
    s = re.sub(r'\d+(\.\d+)? s each', 'T s each', s)
    s = re.sub(r' +T s', ' T s', s)
    return s
def strip(o):
    if isinstance(o, dict):
        return collections.OrderedDict((k, strip(v)) for k, v in o.items()
                                       if k not in DROP and not k.endswith('_wall_s') and not k.startswith('wall'))
    if isinstance(o, list): return [strip(v) for v in o]
    return o
def load(path, root):
    if path.endswith('.sqlite'):
        c = sqlite3.connect('file:' + path + '?mode=ro', uri=True)
        out = []
        for (t,) in c.execute("select name from sqlite_master where type='table' order by name"):
            cols = [r[1] for r in c.execute(f'pragma table_info("{t}")')]
            keep = [x for x in cols if not re.search(r'wall|time|started|date|config_json|id$|pid|host|commit', x)]
            if not keep: continue
            q = f'select {",".join(chr(34)+k+chr(34) for k in keep)} from "{t}" order by {",".join(chr(34)+k+chr(34) for k in keep)}'
            out.append(t + ' ' + ','.join(keep))
            out += [repr(r) for r in c.execute(q)]
        c.close()
        return norm_text('\n'.join(out), root)
    data = open(path, 'rb').read()
    if path.endswith('.out') and data.lstrip().startswith((b'{', b'[')):
        body, _, rc = data.rpartition(b'\nrc=')
        try:
            j = json.loads(body, object_pairs_hook=collections.OrderedDict)
            return norm_text(json.dumps(strip(j), indent=1) + '\nrc=' + rc.decode(), root)
        except Exception: pass
    if path.endswith('.json'):
        try:
            j = json.loads(data, object_pairs_hook=collections.OrderedDict)
            return norm_text(json.dumps(strip(j), indent=1), root)
        except Exception: pass
    return norm_text(data.decode('utf-8', 'replace'), root)
def files(root):
    out = set()
    for d, _, fs in os.walk(root):
        for f in fs:
            p = os.path.relpath(os.path.join(d, f), root)
            if p.startswith('cache/') or f.endswith(('.lock', '-shm', '-wal')) or '/fe-cache/' in p: continue
            out.add(p)
    return out
fa, fb = files(A), files(B)
bad = 0
for p in sorted(fa ^ fb):
    print('ONLY IN', 'A' if p in fa else 'B', p); bad += 1
same = 0
for p in sorted(fa & fb):
    if open(os.path.join(A, p), 'rb').read() == open(os.path.join(B, p), 'rb').read():
        same += 1; continue
    a, b = load(os.path.join(A, p), A), load(os.path.join(B, p), B)
    if a == b: same += 1; continue
    bad += 1
    print('DIFFER', p)
    import difflib
    for i, l in enumerate(difflib.unified_diff(a.splitlines(), b.splitlines(), 'A/' + p, 'B/' + p, n=0, lineterm='')):
        if i > 14: print('   ...'); break
        print('   ', l[:300])
print(f'{same} same, {bad} different or missing, of {len(fa | fb)} files')
