#!/usr/bin/env python3
"""Perturbation ensemble of a solver lever (docs/performance.md, "Levers").

A single run cannot show that a lever leaves the level alone: the steady
state is chaotic, and any change of the trajectory moves the level by its
scatter (docs/validation.md 1.2).  This runs the reference point K times
with F_r = 1000 N + (0..K-1) 1e-6 N (a 1e-9 relative change with no
physical effect) for the base settings and for each variant, and reports
per variant the mean level and its standard deviation, the mean CVODE steps
and the mean CPU seconds (user + sys of the process), and the shift of the
mean level against the base with its standard error
sqrt(sd_b^2/K + sd_v^2/K).  A lever keeps the level when |shift| < 2 SE.

usage: bench/ensemble.py [--gesopt BIN] [--config FILE] [--support ges|rigid]
                         [--load N] [--speed RPM] [--runs K] [--jobs J] [--csv OUT]
                         NAME=KEY=VALUE[,KEY=VALUE...] ...
       NAME=- is the base (no --set); the first variant is the base when no
       NAME=- is given.
The binary may also differ per variant: NAME=@BIN runs BIN with no --set
(a build of another commit: same settings, other code), NAME=@BIN:CONFIG
runs it on its own CONFIG (each commit with its own defaults), and
NAME=@BIN:CONFIG,KEY=VALUE,... adds those --set to it.  --load and
--speed choose the operating point (the config's by default).
"""
import argparse
import json
import math
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor


def one_run(binary, config, support, load, sets, speed=None):
    cmd = [binary, "simulate", config, "--support", support, "--json", "--quiet",
           "--fr", "%.6f" % load]
    if speed:
        cmd += ["--speed", "%g" % speed]
    for s in sets:
        cmd += ["--set", s]
    # the CPU time of this child alone: run it under /usr/bin/time's format
    tcmd = ["/usr/bin/time", "-f", "%U %S"] + cmd
    p = subprocess.run(tcmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("ensemble: %s failed (%d): %s" % (" ".join(cmd), p.returncode,
                                                          p.stderr.strip()[-400:]))
    u, s = p.stderr.strip().splitlines()[-1].split()
    d = json.loads(p.stdout)
    return d["acceleration_level_dB"], d["cvode"]["steps"], float(u) + float(s)


def stats(xs):
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else 0.0
    return m, sd


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--gesopt", default="./build/gesopt")
    ap.add_argument("--config", default="configs/default.yaml")
    ap.add_argument("--support", default="ges")
    ap.add_argument("--runs", type=int, default=6)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--load", type=float, default=1000.0)
    ap.add_argument("--speed", type=float, default=0.0)
    ap.add_argument("--csv")
    ap.add_argument("variants", nargs="+")
    a = ap.parse_args()
    variants = []
    for v in a.variants:
        if "=" not in v:
            raise SystemExit("ensemble: variant '%s' is not NAME=KEY=VALUE,... or NAME=-" % v)
        name, rest = v.split("=", 1)
        binary, sets, config = a.gesopt, [], a.config
        if rest.startswith("@"):
            binary = rest[1:]
            if "," in binary:
                binary, more = binary.split(",", 1)
                sets = more.split(",")
            if ":" in binary:
                binary, config = binary.split(":", 1)
        elif rest != "-":
            sets = rest.split(",")
        variants.append((name, binary, sets, config))
    jobs = [(i, k) for i in range(len(variants)) for k in range(a.runs)]
    res = {}
    with ThreadPoolExecutor(max_workers=a.jobs) as ex:
        futs = {ex.submit(one_run, variants[i][1], variants[i][3], a.support,
                          a.load + 1e-6 * k, variants[i][2], a.speed): (i, k) for i, k in jobs}
        for f, key in futs.items():
            res[key] = f.result()
    rows = []
    base = None
    print("%-14s %8s %7s %9s %8s %8s %7s  %s" % ("variant", "level", "sd", "steps", "cpu_s",
                                                "shift", "SE", "settings"))
    for i, (name, binary, sets, config) in enumerate(variants):
        lv = [res[(i, k)][0] for k in range(a.runs)]
        st = [res[(i, k)][1] for k in range(a.runs)]
        cp = [res[(i, k)][2] for k in range(a.runs)]
        m, sd = stats(lv)
        if base is None:
            base = (m, sd)
        shift = m - base[0]
        se = math.sqrt(base[1] ** 2 / a.runs + sd ** 2 / a.runs)
        rows.append((name, m, sd, sum(st) / len(st), sum(cp) / len(cp), shift, se,
                     ",".join(sets) if sets else (binary if binary != a.gesopt else "-")))
        print("%-14s %8.3f %7.3f %9.0f %8.2f %+8.3f %7.3f  %s" % rows[-1])
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("variant,level_dB,sd_dB,steps,cpu_s,shift_dB,se_dB,settings\n")
            for r in rows:
                f.write("%s,%.4f,%.4f,%.0f,%.3f,%.4f,%.4f,\"%s\"\n" % r)
    return 0


if __name__ == "__main__":
    sys.exit(main())
