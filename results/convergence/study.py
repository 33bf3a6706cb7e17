#!/usr/bin/env python3
"""Convergence study of the inner loop at one operating point (docs/validation.md).

Runs `gesopt simulate` one variant at a time (one core) for both supports and
writes convergence.csv / convergence.json; a long measurement window with
--out gives the per-block levels (standard error of the level).
Usage: study.py OUTDIR [--set k=v ...]  (extra --set apply to every run)
"""
import csv, json, math, os, subprocess, sys

G = os.environ.get("GESOPT", "./build/gesopt")
CFG = "configs/default.yaml"
out = sys.argv[1]
extra = sys.argv[2:]
os.makedirs(out, exist_ok=True)

VARIANTS = [
    ("base", []),
    ("slices 6", ["model.slices=6"]),
    ("slices 16", ["model.slices=16"]),
    ("slices 24", ["model.slices=24"]),
    ("rtol 1e-4", ["solver.rtol=1e-4"]),
    ("rtol 1e-6", ["solver.rtol=1e-6"]),
    ("fs 102.4 kHz", ["steady.sample_rate_Hz=102400"]),
    ("measure 8", ["steady.measure_revolutions=8"]),
    ("measure 16", ["steady.measure_revolutions=16"]),
]


def level_blocks(ts, nblocks):
    rows = list(csv.DictReader(open(ts)))
    y = [float(r["inner_acc_y_m_s2"]) for r in rows]
    z = [float(r["inner_acc_z_m_s2"]) for r in rows]
    n = len(y) // nblocks
    levels = []
    for b in range(nblocks):
        yy, zz = y[b * n:(b + 1) * n], z[b * n:(b + 1) * n]
        my, mz = sum(yy) / n, sum(zz) / n
        a = math.sqrt(sum((u - my) ** 2 + (v - mz) ** 2 for u, v in zip(yy, zz)) / n)
        levels.append(20 * math.log10(a / 9.81e-3))
    return levels


def run(support, name, sets):
    args = [G, "simulate", CFG, "--support", support, "--json"]
    for s in extra + sets:
        args += ["--set", s]
    tsdir = None
    if name == "measure 16":
        tsdir = os.path.join(out, "ts_%s" % support)
        args += ["--out", tsdir]
    p = subprocess.run(args, capture_output=True, text=True)
    try:
        d = json.loads(p.stdout)
    except ValueError:
        d = {"steady": False, "status": p.stderr.strip()}
    rec = {"support": support, "variant": name, "set": " ".join(sets),
           "steady": d.get("steady"), "level_dB": d.get("acceleration_level_dB"),
           "cage_slip": d.get("cage_slip"), "f_vc_Hz": d.get("f_vc_Hz"),
           "loaded_rollers": d.get("loaded_rollers_mean"), "windows": d.get("windows"),
           "simulated_s": d.get("simulated_s"), "wall_s": d.get("wall_s"),
           "steps": d.get("cvode", {}).get("steps")}
    if tsdir:
        ts = os.path.join(tsdir, "timeseries.csv")
        for nb in (4, 8, 16):
            lv = level_blocks(ts, nb)
            m = sum(lv) / nb
            sd = math.sqrt(sum((x - m) ** 2 for x in lv) / (nb - 1))
            rec["blocks_%d" % nb] = lv
            rec["block_sd_%d_dB" % nb] = sd
        for f in os.listdir(tsdir):
            if f != "summary.json":
                os.remove(os.path.join(tsdir, f))
    print(json.dumps(rec), flush=True)
    return rec


recs = []
for support in ("rigid", "ges"):
    for name, sets in VARIANTS:
        recs.append(run(support, name, sets))
base = {r["support"]: r for r in recs if r["variant"] == "base"}
for r in recs:
    b = base[r["support"]]
    ok = r["steady"] and b["steady"]
    r["delta_level_dB"] = r["level_dB"] - b["level_dB"] if ok else None
    r["delta_cage_slip"] = r["cage_slip"] - b["cage_slip"] if ok else None
    r["delta_f_vc_Hz"] = r["f_vc_Hz"] - b["f_vc_Hz"] if ok else None
json.dump(recs, open(os.path.join(out, "convergence.json"), "w"), indent=1)
keys = ["support", "variant", "set", "steady", "level_dB", "delta_level_dB", "cage_slip",
        "delta_cage_slip", "f_vc_Hz", "delta_f_vc_Hz", "loaded_rollers", "windows",
        "simulated_s", "wall_s", "steps"]
with open(os.path.join(out, "convergence.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
    w.writeheader()
    for r in recs:
        w.writerow(r)
