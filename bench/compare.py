#!/usr/bin/env python3
"""Side by side against an earlier commit (make bench's last section).

Runs `gesopt simulate` of two binaries, each on its own
configs/default.yaml (so each with its own defaults), interleaved point by
point, one process at a time (one core each): the reference point and the
9 points of the config's envelope grid, for the default form, quasi_static /
seed (the baseline's default, named: the settings both share), modal / beam
and the rigid support.  Per run it takes the child's CPU time (user + sys,
RUSAGE_CHILDREN before and after), the CVODE steps and the level; per point the best of --repeats
runs (the machine is shared: the minimum is the least disturbed).  Prints
per case: the reference point (steps, us per step, level, CPU s) of both
and their ratio, and the 9-point envelope's CPU sum of both and its ratio
with every level.  Exit status 0, or 1 when a run failed.

usage: bench/compare.py --base BIN --base-config FILE [--new BIN]
                        [--new-config FILE] [--repeats N] [--ref-repeats N]
                        [--cases default,qs_seed,modal,rigid] [--csv OUT]
"""
import argparse
import json
import subprocess
import sys

CASES = {
    "default": ("default form (GES)", ["--support", "ges"]),
    # the baseline's default form named explicitly: the settings both
    # binaries share once the default has moved (issue 39 judges the
    # bearing's levers there)
    "qs_seed": ("quasi_static / seed (GES)", ["--support", "ges", "--set",
                                              "ring.flexure=quasi_static", "--set",
                                              "ges.coupling=seed"]),
    "modal": ("modal / beam (GES)", ["--support", "ges", "--set", "ring.flexure=modal",
                                     "--set", "ges.coupling=beam"]),
    "rigid": ("rigid support", ["--support", "rigid"]),
}


def grid(config):
    """The envelope points (load N, speed rpm) of a config's envelope."""
    import yaml
    with open(config) as f:
        env = (yaml.safe_load(f) or {}).get("envelope", {})
    if "grid" in env:
        g = env["grid"]
        return [(float(l), float(s)) for l in g["radial_load_N"] for s in g["speed_rpm"]]
    return [(float(p["radial_load_N"]), float(p["speed_rpm"])) for p in env.get("points", [])]


def one(binary, config, args, load, speed):
    cmd = [binary, "simulate", config, "--json", "--quiet"] + args
    if load is not None:
        cmd += ["--fr", "%g" % load, "--speed", "%g" % speed]
    p = subprocess.run(cmd, capture_output=True)
    return p.returncode, p.stdout, p.stderr


def timed(binary, config, args, load=None, speed=None):
    import resource
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    rc, out, err = one(binary, config, args, load, speed)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    if rc != 0:
        return None, cpu, err.decode(errors="replace").strip()[-300:]
    d = json.loads(out)
    return d, cpu, ""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--base", required=True)
    ap.add_argument("--base-config", required=True)
    ap.add_argument("--new", default="./build/gesopt")
    ap.add_argument("--new-config", default="configs/default.yaml")
    ap.add_argument("--repeats", type=int, default=1, help="runs per envelope point and binary")
    ap.add_argument("--ref-repeats", type=int, default=3, help="runs of the reference point")
    ap.add_argument("--cases", default="default,qs_seed,modal,rigid")
    ap.add_argument("--csv")
    a = ap.parse_args()
    pts = grid(a.new_config)
    if grid(a.base_config) != pts:
        print("compare: the two configs' envelopes differ; using the new one's for both")
    bins = (("base", a.base, a.base_config), ("new", a.new, a.new_config))
    bad = 0
    rows = []
    print("\n4. side by side: %s (its configs/default.yaml) against %s (%s), one process at a "
          "time; CPU = user + sys of the child, best of %d (reference point) / %d (each "
          "envelope point)" % (a.new, a.base, a.base_config, a.ref_repeats, a.repeats))
    for case in a.cases.split(","):
        title, args = CASES[case]
        res = {}
        for i, pt in enumerate([None] + pts):
            nrep = a.ref_repeats if pt is None else a.repeats
            for rep in range(nrep):
                for tag, b, cfg in bins:
                    d, cpu, msg = timed(b, cfg, args, *(pt if pt else (None, None)))
                    if d is None:
                        print("   %s %s %s failed: %s" % (case, tag, pt, msg))
                        bad = 1
                        continue
                    key = (tag, i)
                    if key not in res or cpu < res[key][1]:
                        res[key] = (d, cpu)
        print("%s:" % title)
        for i in range(len(pts) + 1):
            if ("base", i) not in res or ("new", i) not in res:
                continue
            (db, cb), (dn, cn) = res[("base", i)], res[("new", i)]
            rows.append((case, "ref" if i == 0 else "%g/%g" % pts[i - 1],
                         db["acceleration_level_dB"], dn["acceleration_level_dB"],
                         db["cvode"]["steps"], dn["cvode"]["steps"], cb, cn))
        ref = [r for r in rows if r[0] == case and r[1] == "ref"]
        if ref:
            r = ref[0]
            print("   reference point: base %d steps, %.2f us/step, %.2f dB, %.2f CPU s | new %d "
                  "steps, %.2f us/step, %.2f dB, %.2f CPU s | ratio new/base %.3f" %
                  (r[4], 1e6 * r[6] / r[4], r[2], r[6], r[5], 1e6 * r[7] / r[5], r[3], r[7],
                   r[7] / r[6]))
        env = [r for r in rows if r[0] == case and r[1] != "ref"]
        if len(env) == len(pts):
            cb, cn = sum(r[6] for r in env), sum(r[7] for r in env)
            sb, sn = sum(r[4] for r in env), sum(r[5] for r in env)
            print("   %d-point envelope: base %.2f CPU s (%d steps), new %.2f CPU s (%d steps): "
                  "ratio new/base %.3f" % (len(pts), cb, sb, cn, sn, cn / cb))
            print("   levels base/new (N/rpm:dB):" + "".join(
                " %s:%.2f/%.2f" % (r[1], r[2], r[3]) for r in env))
    if a.csv:
        with open(a.csv, "w") as f:
            f.write("case,point,level_base_dB,level_new_dB,steps_base,steps_new,cpu_base_s,cpu_new_s\n")
            for r in rows:
                f.write("%s,%s,%.4f,%.4f,%d,%d,%.3f,%.3f\n" % r)
    return bad


if __name__ == "__main__":
    sys.exit(main())
