#!/usr/bin/env python3
"""The quasi-static (variable-compliance) motion of the inner ring over one
roller pitch, and the acceleration lines it implies at k f_vc.

The static model puts a roller on the load line, and turning the load turns
the rollers with it.  To turn the load against the rollers by gamma, the
load P is split: F_r = P cos(gamma) along 0 (rollers at 360 j / Z) and
P sin(gamma) across it by gravity on a heavy inner ring
(bearing.inner_ring_mass_kg = M = 100 kg, operating.gravity_m_s2 =
P sin(gamma) / M at gravity_angle_deg = 90).  Gravity then also acts on
the rollers and, on the GES, on the outer ring, but at most 3.1 m/s^2:
0.009 N per roller, 0.33 N on the outer ring at 1000 N.  (With M = 1 kg,
g up to 309 m/s^2, those loads moved the GES's a_k by up to a factor 3 at
single n; the rigid support's by 5 %.)  On the GES the beams' azimuth does not matter
(beam_phase_1000N.csv), so gamma is the rollers' phase against the load.
gamma = 0:0.5:18 deg (one pitch, Z = 20).

For each case: the inner ring's position along and across the load over
gamma (peak-to-peak), its Fourier amplitudes X_k at harmonic k of the pitch
(= k f_vc), and the acceleration a_k = (2 pi k f_vc)^2 |X_k| the inner ring
would have if it followed that static position (no dynamics: the response
well below any resonance), with f_vc = 1455 Hz (GES) or 1446 Hz (rigid), the
simulated values at 1000 and 800 N within 0.1 %.  Writes qs_excitation.csv.
"""
import cmath, csv, json, math, os, subprocess

R = os.path.dirname(os.path.abspath(__file__))
CASES = [("rigid", 400, None), ("rigid", 800, None), ("rigid", 850, None), ("rigid", 900, None),
         ("rigid", 950, None), ("rigid", 1000, None),
         ("ges", 400, 16), ("ges", 400, 20)] + [("ges", 1000, n) for n in range(16, 33, 2)]
STEPS = 36
M = 100.0  # kg: the inner ring mass that carries the transverse share as gravity
rows = []
for sup, F, n in CASES:
    along, across = [], []
    for i in range(STEPS):
        g = 18.0 * i / STEPS
        cmd = ["./build/gesopt", "static", "configs/default.yaml", "--support", sup,
               "--fr", repr(F * math.cos(math.radians(g))), "--json",
               "--set", "bearing.inner_ring_mass_kg=%r" % M,
               "--set", "operating.gravity_m_s2=%r" % (F * math.sin(math.radians(g)) / M),
               "--set", "operating.gravity_angle_deg=90"]
        if n:
            cmd += ["--set", "ges.arc_count=%d" % n]
        p = subprocess.run(cmd, capture_output=True, text=True)
        js = json.loads(p.stdout)
        assert js["converged"], cmd
        y, z = js["inner_ring_yz_um"]
        c, s = math.cos(math.radians(g)), math.sin(math.radians(g))
        along.append(1e-6 * (c * y + s * z))
        across.append(1e-6 * (-s * y + c * z))
    fvc = 1455.0 if sup == "ges" else 1446.0
    row = {"support": sup, "F_r_N": F, "n": n or "",
           "along_pp_um": "%.4f" % (1e6 * (max(along) - min(along))),
           "across_pp_um": "%.4f" % (1e6 * (max(across) - min(across)))}
    for k in range(1, 5):
        Xa = sum(v * cmath.exp(-2j * math.pi * k * i / STEPS) for i, v in enumerate(along)) * 2 / STEPS
        Xc = sum(v * cmath.exp(-2j * math.pi * k * i / STEPS) for i, v in enumerate(across)) * 2 / STEPS
        X = math.sqrt(abs(Xa) ** 2 + abs(Xc) ** 2)
        row["a%d_qs_m_s2" % k] = "%.2f" % ((2 * math.pi * k * fvc) ** 2 * X)
        row["a%d_across_share_pct" % k] = "%.0f" % (100 * abs(Xc) ** 2 / max(X * X, 1e-300))
    rows.append(row)
    print(",".join(str(v) for v in row.values()), flush=True)
with open(os.path.join(R, "qs_excitation.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
