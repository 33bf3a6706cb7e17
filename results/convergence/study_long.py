#!/usr/bin/env python3
"""Convergence with the scatter separated (docs/validation.md): each variant is
run with a long measurement window (MEASURE cage revolutions); its level, and
the levels of consecutive 4-revolution blocks, give the standard error of
the level, so setting-induced shifts can be told from the run's own scatter.
Usage: study_long.py OUTDIR MEASURE [rigid|ges|both [fine]]  (one run at a time)
"""
import csv, json, math, os, subprocess, sys

G = os.environ.get("GESOPT", "./build/gesopt")
CFG = "configs/default.yaml"
out, M = sys.argv[1], int(sys.argv[2])
only = sys.argv[3] if len(sys.argv) > 3 and sys.argv[3] != "both" else None
fine = len(sys.argv) > 4 and sys.argv[4] == "fine"
os.makedirs(out, exist_ok=True)
BLOCK = 4

VARIANTS = [
    ("slices 6", ["model.slices=6"]),
    ("slices 10", ["model.slices=10"]),
    ("slices 16", ["model.slices=16"]),
    ("slices 24", ["model.slices=24"]),
    ("slices 32", ["model.slices=32"]),
    ("slices 10 rtol 1e-4", ["model.slices=10", "solver.rtol=1e-4"]),
    ("slices 10 rtol 1e-6", ["model.slices=10", "solver.rtol=1e-6"]),
    ("straight slices 6", ["bearing.crown_profile=straight", "model.slices=6"]),
    ("straight slices 24", ["bearing.crown_profile=straight", "model.slices=24"]),
]

# the slice count beyond 32 (study_long.py OUTDIR MEASURE both fine)
FINE = [("slices 48", ["model.slices=48"]), ("slices 64", ["model.slices=64"])]
if fine:
    VARIANTS = FINE


def levels(ts, nblocks):
    rows = list(csv.DictReader(open(ts)))
    y = [float(r["inner_acc_y_m_s2"]) for r in rows]
    z = [float(r["inner_acc_z_m_s2"]) for r in rows]
    n = len(y) // nblocks
    res = []
    for b in range(nblocks):
        yy, zz = y[b * n:(b + 1) * n], z[b * n:(b + 1) * n]
        my, mz = sum(yy) / n, sum(zz) / n
        a = math.sqrt(sum((u - my) ** 2 + (v - mz) ** 2 for u, v in zip(yy, zz)) / n)
        res.append(20 * math.log10(a / 9.81e-3))
    return res


recs = []
for support in ("rigid", "ges"):
    if only and support != only:
        continue
    for name, sets in VARIANTS:
        d_out = os.path.join(out, "run")
        args = [G, "simulate", CFG, "--support", support, "--json", "--out", d_out,
                "--set", "steady.measure_revolutions=%d" % M]
        for s in sets:
            args += ["--set", s]
        p = subprocess.run(args, capture_output=True, text=True)
        try:
            d = json.loads(p.stdout)
        except ValueError:
            d = {"steady": False}
        rec = {"support": support, "variant": name, "set": " ".join(sets),
               "measure_rev": M, "steady": d.get("steady"),
               "level_dB": d.get("acceleration_level_dB"), "cage_slip": d.get("cage_slip"),
               "f_vc_Hz": d.get("f_vc_Hz"), "wall_s": d.get("wall_s"),
               "steps": d.get("cvode", {}).get("steps")}
        if d.get("steady"):
            lv = levels(os.path.join(d_out, "timeseries.csv"), M // BLOCK)
            nb = len(lv)
            m = sum(lv) / nb
            sd = math.sqrt(sum((x - m) ** 2 for x in lv) / (nb - 1))
            rec.update({"block_levels_dB": [round(x, 3) for x in lv], "block_sd_dB": sd,
                        "se_level_dB": sd / math.sqrt(nb)})
        print(json.dumps(rec), flush=True)
        recs.append(rec)
tag = (only or "both") + ("_fine" if fine else "")
json.dump(recs, open(os.path.join(out, "convergence_long_%s.json" % tag), "w"), indent=1)
keys = ["support", "variant", "set", "measure_rev", "steady", "level_dB", "se_level_dB",
        "block_sd_dB", "cage_slip", "f_vc_Hz", "wall_s", "steps"]
with open(os.path.join(out, "convergence_long_%s.csv" % tag), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
    w.writeheader()
    for r in recs:
        w.writerow(r)
import shutil
shutil.rmtree(os.path.join(out, "run"), ignore_errors=True)
