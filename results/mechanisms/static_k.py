#!/usr/bin/env python3
"""Linearised stiffness of the inner ring on its roller contacts, from the
static model (gesopt static), and the inner ring's translation frequencies.

The static model puts the rollers at load_angle + 360 j / Z (a roller on
the load line), so only that cage position is available.  K along the load:
central difference of the inner ring displacement over F_r +- 1 %.  K
across the load (tangent): a transverse force on the inner ring by gravity
(200 m/s^2 at +-90 deg: F_z = +-m_i g = +-14.8 N; gravity also acts on the
rollers, 0.6 N each, an error of about 2 % on K).  K secant = F_r / delta
(delta the inner ring displacement): what the load angle's rotation gives,
since turning the load turns the rollers with it; it equals the across-load
tangent stiffness of a bearing with rotational symmetry.

usage: static_k.py OUT.csv SUPPORT MASS_kg F1,F2,.. [KEY=VALUE ...]
MASS_kg: the inner ring mass for the frequencies (0: 0.07378 kg, geometry).
"""
import csv, json, math, subprocess, sys

G = "./build/gesopt"
CFG = "configs/default.yaml"


def static(support, fr, angle_deg, sets):
    cmd = [G, "static", CFG, "--support", support, "--fr", repr(fr), "--json",
           "--set", "operating.load_angle_deg=%r" % angle_deg]
    for s in sets:
        cmd += ["--set", s]
    js = json.loads(subprocess.run(cmd, check=True, capture_output=True, text=True).stdout)
    assert js["converged"], cmd
    y, z = js["inner_ring_yz_um"]
    return 1e-6 * y, 1e-6 * z, js


GRAV = 200.0


def stiffness(support, fr, m, sets):
    """Tangent stiffness along and across the load, secant stiffness."""
    dF = 0.01 * fr
    up = static(support, fr + dF, 0.0, sets)
    dn = static(support, fr - dF, 0.0, sets)
    g = ["operating.gravity_m_s2=%r" % GRAV]
    pz = static(support, fr, 0.0, sets + g + ["operating.gravity_angle_deg=90"])
    mz = static(support, fr, 0.0, sets + g + ["operating.gravity_angle_deg=-90"])
    y0, z0, js = static(support, fr, 0.0, sets)
    k_along = 2 * dF / (up[0] - dn[0])
    k_across = 2 * m * GRAV / (pz[1] - mz[1])
    k_secant = fr / y0
    return k_along, k_across, k_secant, js


def main():
    out, support, mass, loads = sys.argv[1], sys.argv[2], float(sys.argv[3]), sys.argv[4]
    sets = sys.argv[5:]
    m = mass if mass > 0 else 7850 * math.pi * (0.028495 ** 2 - 0.025 ** 2) * 0.016
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["support", "F_r_N", "K_along_N_per_m", "K_across_N_per_m",
                    "K_secant_N_per_m", "inner_mass_kg", "f_along_Hz", "f_across_Hz",
                    "f_secant_Hz", "f_vc_kinematic_Hz", "f_across_over_f_vc",
                    "f_secant_over_f_vc", "loaded_rollers", "inner_displacement_um",
                    "outer_flexure_um", "ges_deflection_um", "sets"])
        for fr in [float(x) for x in loads.split(",")]:
            ka, kx, ks, js = stiffness(support, fr, m, sets)
            f = lambda k: math.sqrt(k / m) / (2 * math.pi)
            fvc = js["f_vc_Hz"]
            row = [support, fr, "%.4e" % ka, "%.4e" % kx, "%.4e" % ks, "%.5f" % m,
                   "%.1f" % f(ka), "%.1f" % f(kx), "%.1f" % f(ks), "%.2f" % fvc,
                   "%.3f" % (f(kx) / fvc), "%.3f" % (f(ks) / fvc), js["loaded_rollers"],
                   "%.4f" % js["inner_ring_displacement_um"],
                   "%.4f" % js["outer_ring_flexure_um"], "%.4f" % js["ges_deflection_um"],
                   " ".join(sets)]
            w.writerow(row)
            print(",".join(str(x) for x in row), flush=True)


main()
