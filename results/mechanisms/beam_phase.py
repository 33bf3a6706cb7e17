#!/usr/bin/env python3
"""How much the beams modulate the bearing's static stiffness, per n.

The static model puts a roller on the load line; ges.first_azimuth_deg
turns the beams against the rollers and the load.  For each n and eight beam
offsets over one beam pitch (360/n deg), the inner ring's static position
(y along the load, z across) at F_r: its mean and peak-to-peak over the
offsets, and the peak-to-peak of the largest roller load.  Writes
beam_phase.csv (usage: beam_phase.py F_r_N).
"""
import csv, json, os, subprocess, sys

R = os.path.dirname(os.path.abspath(__file__))
fr = float(sys.argv[1]) if len(sys.argv) > 1 else 1000.0
out = []
for n in range(16, 33, 2):
    ys, zs, qs, fl = [], [], [], []
    for i in range(8):
        off = 360.0 / n * i / 8
        js = json.loads(subprocess.run(
            ["./build/gesopt", "static", "configs/default.yaml", "--support", "ges",
             "--fr", repr(fr), "--json", "--set", "ges.arc_count=%d" % n,
             "--set", "ges.first_azimuth_deg=%r" % off],
            check=True, capture_output=True, text=True).stdout)
        y, z = js["inner_ring_yz_um"]
        ys.append(y); zs.append(z); qs.append(js["q_max_N"]); fl.append(js["outer_ring_flexure_um"])
    out.append({"n": n, "F_r_N": fr, "y_mean_um": "%.4f" % (sum(ys) / 8),
                "y_pp_um": "%.4f" % (max(ys) - min(ys)), "z_pp_um": "%.4f" % (max(zs) - min(zs)),
                "q_max_mean_N": "%.2f" % (sum(qs) / 8), "q_max_pp_N": "%.2f" % (max(qs) - min(qs)),
                "flexure_mean_um": "%.3f" % (sum(fl) / 8), "flexure_pp_um": "%.3f" % (max(fl) - min(fl))})
    print(",".join(str(v) for v in out[-1].values()), flush=True)
with open(os.path.join(R, "beam_phase_%gN.csv" % fr), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
    w.writeheader()
    w.writerows(out)
