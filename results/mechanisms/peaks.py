#!/usr/bin/env python3
"""Where the rigid support's resonance peaks sit over the load, measured
against predicted.

For each rigid F_r sweep (rigid_Fr_*/sweep.csv) and k = 2, 3, 4: the load
at which the k f_vc line (peak<k>_m_s2) is largest, its amplitude, and the
level maximum over the loads.  Predicted: the load at which the inner
ring's translation frequency across the load, sqrt(K / m) / 2 pi with K
from the static model (static_k_rigid*.csv: K_secant = F_r / delta and the
tangent K_across at a roller on the load line), equals k f_vc (f_vc the
sweep's own, interpolated at that load); linear interpolation of K over the
100 N grid.  A k whose predicted load lies outside the sweep's loads is
left out.  Writes peaks.csv.
"""
import csv, math, os

R = os.path.dirname(os.path.abspath(__file__))
M0 = 7850 * math.pi * (0.028495 ** 2 - 0.025 ** 2) * 0.016
VARIANTS = [  # name, inner ring mass, static file
    ("base", M0, "static_k_rigid.csv"),
    ("m0.8", 0.05902, "static_k_rigid.csv"),
    ("m1.25", 0.09222, "static_k_rigid.csv"),
    ("E0.8", M0, "static_k_rigid_E0.8.csv"),
    ("E1.25", M0, "static_k_rigid_E1.25.csv"),
    ("Pd10", M0, "static_k_rigid_Pd10.csv"),
    ("Pd30", M0, "static_k_rigid_Pd30.csv"),
    ("m0.1161", 0.1161, "static_k_rigid.csv"),
]


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def crossing(F, f, target):
    """First load at which f(F) - target(F) changes sign upwards."""
    for i in range(len(F) - 1):
        a, b = f[i] - target(F[i]), f[i + 1] - target(F[i + 1])
        if a <= 0.0 < b:
            return F[i] + (F[i + 1] - F[i]) * (-a) / (b - a)
    return float("nan")


out = []
for name, m, sfile in VARIANTS:
    sw = os.path.join(R, "rigid_Fr_%s" % name, "sweep.csv")
    if not os.path.exists(sw):
        continue
    d = rows(sw)
    Fd = [float(r["operating.radial_load_N"]) for r in d]
    fvc = [float(r["f_vc_Hz"]) for r in d]
    fvc_at = lambda F: fvc[min(range(len(Fd)), key=lambda i: abs(Fd[i] - F))]
    st = rows(os.path.join(R, sfile))
    Fs = [float(r["F_r_N"]) for r in st]
    fsec = [math.sqrt(float(r["K_secant_N_per_m"]) / m) / (2 * math.pi) for r in st]
    ftan = [math.sqrt(float(r["K_across_N_per_m"]) / m) / (2 * math.pi) for r in st]
    imax = max(range(len(d)), key=lambda i: float(d[i]["level_dB"]))
    for k in (2, 3, 4):
        pred = crossing(Fs, fsec, lambda F: k * fvc_at(F))
        if not (Fd[0] <= pred <= Fd[-1]):
            continue  # no crossing predicted inside this sweep's loads
        amp = [float(r["peak%d_m_s2" % k]) for r in d]
        i = max(range(len(d)), key=lambda j: amp[j])
        out.append({
            "variant": name, "inner_mass_kg": "%.5f" % m, "k": k,
            "measured_peak_load_N": "%.0f" % Fd[i],
            "peak_amplitude_m_s2": "%.1f" % amp[i],
            "level_at_peak_dB": "%.2f" % float(d[i]["level_dB"]),
            "predicted_load_secant_N": "%.0f" % pred,
            "predicted_load_tangent_N": "%.0f" % crossing(Fs, ftan, lambda F: k * fvc_at(F)),
            "level_max_dB": "%.2f" % float(d[imax]["level_dB"]),
            "level_max_load_N": "%.0f" % Fd[imax],
        })
with open(os.path.join(R, "peaks.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
    w.writeheader()
    w.writerows(out)
for r in out:
    print(",".join(str(v) for v in r.values()))
