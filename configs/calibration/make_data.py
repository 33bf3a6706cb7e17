#!/usr/bin/env python3
"""Make the example rig data set of configs/calibration/ with the tool itself.

The seed paper's own rig measurements were lost (the paper gives its trends
and the 5-8 % agreement, not the levels), so the example is synthetic: each
row is `gesopt simulate` of configs/default.yaml under the ring-dynamics
form modal / beam at the true values

    ges.damping_ratio = 0.06      (ring.damping_ratio stays 0.02)

plus Gaussian measurement noise of sd 0.3 dB (Python's random.gauss, seeded
by --seed; seed 1 gave rig.csv).  Rows: the GES at 600, 1000, 1400 N x
6000, 10000 r/min and the rigid support at 1000 N x 6000, 10000 r/min.

  python3 configs/calibration/make_data.py ./build/gesopt --seed 1 > rig.csv

--quantity sensor writes the accelerometer's level on the housing instead
(simulate's sensor_level_dB; the config needs a sensor: section):

  python3 configs/calibration/make_data.py ./build/gesopt --config configs/sensor.yaml \
      --quantity sensor --seed 1 > rig_sensor.csv
"""
import argparse
import json
import random
import subprocess

TRUE = {"ges.damping_ratio": 0.06}
FORM = {"ring.flexure": "modal", "ges.coupling": "beam"}
NOISE_SD_DB = 0.3
ROWS = [("ges", f, s) for f in (600, 1000, 1400) for s in (6000, 10000)] + \
       [("rigid", 1000, s) for s in (6000, 10000)]


KEYS = {"inner_ring": "acceleration_level_dB", "sensor": "sensor_level_dB"}


def level(gesopt, config, support, load, speed, extra, quantity):
    cmd = [gesopt, "simulate", config, "--support", support, "--fr", str(load),
           "--speed", str(speed), "--json", "--quiet"]
    for k, v in {**FORM, **TRUE}.items():
        cmd += ["--set", f"{k}={v}"]
    for kv in extra:
        cmd += ["--set", kv]
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)[KEYS[quantity]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("gesopt")
    ap.add_argument("--config", default="configs/default.yaml")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--set", action="append", default=[])
    ap.add_argument("--quantity", choices=sorted(KEYS), default="inner_ring")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    print(f"# synthetic rig data: gesopt simulate {a.config} under modal / beam at "
          f"ges.damping_ratio = 0.06, plus N(0, {NOISE_SD_DB} dB) noise (seed {a.seed}); "
          f"configs/calibration/README.md")
    q = a.quantity != "inner_ring"
    print("support,radial_load_N,speed_rpm,level_dB,sd_dB" + (",quantity" if q else ""))
    for sup, f, s in ROWS:
        L = level(a.gesopt, a.config, sup, f, s, a.set, a.quantity) + rng.gauss(0.0, NOISE_SD_DB)
        print(f"{sup},{f},{s},{L:.3f},{NOISE_SD_DB}" + (f",{a.quantity}" if q else ""))


if __name__ == "__main__":
    main()
