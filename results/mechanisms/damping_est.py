#!/usr/bin/env python3
"""Rough damping ratio of the inner ring's across-load mode, from the static
roller loads (a roller on the load line).

Per loaded roller j (inner load Q_j at azimuth psi_j): Palmgren's line
contact stiffness k_j = dQ/d delta = Q / (0.9 delta), delta = 3.84e-5
Q^0.9 / l^0.8 (mm, N; MODEL.md section 4), and the model's contact damping
c_j = 2 zeta_c sqrt(k_j m_b) (zeta_c = lube.film_damping_ratio = 0.08,
m_b = 3.0e-3 kg the roller mass).  Across the load: C = sum_j c_j sin^2
psi_j (inner contacts only; the outer contacts and the roller masses are
left out).  zeta = C / (2 m_i omega), omega = sqrt(K_secant / m_i) with
K_secant = F_r / delta_r.  An estimate of the order, not of the value.
Writes damping_est.csv.
"""
import csv, json, math, os, subprocess

R = os.path.dirname(os.path.abspath(__file__))
l_mm, zeta_c = 7.6, 0.08
m_b = 7850 * math.pi * 0.008 ** 2 / 4 * 0.0076
m_i = 7850 * math.pi * (0.028495 ** 2 - 0.025 ** 2) * 0.016
CASES = [("rigid", 400, []), ("rigid", 800, []), ("rigid", 1000, []),
         ("ges", 400, ["ges.arc_count=16"]), ("ges", 400, ["ges.arc_count=20"]),
         ("ges", 1000, ["ges.arc_count=24"]), ("ges", 1000, ["ges.arc_count=28"])]
rows = []
for sup, fr, sets in CASES:
    cmd = ["./build/gesopt", "static", "configs/default.yaml", "--support", sup,
           "--fr", str(fr), "--json"]
    for s in sets:
        cmd += ["--set", s]
    js = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    C = Cy = 0.0
    nl = 0
    for r in js["rollers"]:
        Q = r["q_inner_N"]
        if Q <= 0.0:
            continue
        nl += 1
        d = 3.84e-5 * Q ** 0.9 / l_mm ** 0.8 * 1e-3
        k = Q / (0.9 * d)
        c = 2 * zeta_c * math.sqrt(k * m_b)
        s = math.sin(math.radians(r["azimuth_deg"]))
        C += c * s * s
        Cy += c * (1 - s * s)
    Ks = fr / (1e-6 * js["inner_ring_displacement_um"])
    w = math.sqrt(Ks / m_i)
    rows.append({"support": sup, "F_r_N": fr, "sets": " ".join(sets), "loaded_rollers": nl,
                 "C_across_N_s_per_m": "%.1f" % C, "C_along_N_s_per_m": "%.1f" % Cy,
                 "f_secant_Hz": "%.0f" % (w / 2 / math.pi),
                 "zeta_across_pct": "%.1f" % (100 * C / (2 * m_i * w))})
with open(os.path.join(R, "damping_est.csv"), "w", newline="") as f:
    wr = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    wr.writeheader()
    wr.writerows(rows)
for r in rows:
    print(",".join(str(v) for v in r.values()))
