#!/usr/bin/env python3
"""What a simulate run's inner-ring level is made of.

usage: spec.py OUT.csv NAME=RUNDIR [NAME=RUNDIR ...]
RUNDIR is a simulate --out folder's support folder (.../ges or .../rigid)
holding summary.json, spectrum.csv and timeseries.csv.

Per run: the level, f_vc, the amplitude of the lines k f_vc (k = 1..8,
the largest bin within +-1 bin of k f_vc, from spectrum.csv: the amplitude
of the radial acceleration vector, sqrt(|Y_y|^2 + |Y_z|^2)), the share of
the mean-square acceleration in the harmonic lines (+-2 bins of k f_vc,
k = 1..30) and by 1 kHz band, the three strongest bins away from the
harmonics (more than 3 bins from every k f_vc: the response of the modes
between the lines), and from timeseries.csv the rms of the acceleration
along the load (y) and across it (z), and the 3 f_vc line's amplitude along
and across (Hann-windowed DFT at the spectrum's 3 f_vc bin).
"""
import csv, json, math, os, sys


def read_csv(path):
    with open(path) as f:
        r = csv.reader(f)
        head = next(r)
        return head, [[float(x) for x in row] for row in r]


def dft_amp(x, fs, f):
    """Amplitude-corrected Hann-windowed DFT magnitude of x at frequency f."""
    n = len(x)
    mean = sum(x) / n
    re = im = wsum = 0.0
    for i, v in enumerate(x):
        w = 0.5 * (1.0 - math.cos(2.0 * math.pi * i / n))
        a = 2.0 * math.pi * f * i / fs
        re += w * (v - mean) * math.cos(a)
        im -= w * (v - mean) * math.sin(a)
        wsum += w
    return 2.0 * math.hypot(re, im) / wsum


def analyse(d):
    js = json.load(open(os.path.join(d, "summary.json")))
    _, sp = read_csv(os.path.join(d, "spectrum.csv"))
    df = sp[1][0] - sp[0][0]
    fvc = js["f_vc_Hz"]
    amp = [a for f, a in sp]
    tot = sum(a * a for a in amp)
    lines = []
    for k in range(1, 9):
        i = int(round(k * fvc / df))
        lines.append(max(amp[max(i - 1, 0):i + 2]))
    harm = set()
    near = set()
    for k in range(1, 31):
        i = int(round(k * fvc / df))
        harm.update(range(i - 2, i + 3))
        near.update(range(i - 3, i + 4))
    harm_share = sum(amp[i] ** 2 for i in harm if 0 <= i < len(amp)) / tot
    bands = {}
    for f, a in sp:
        bands[int(f // 1000)] = bands.get(int(f // 1000), 0.0) + a * a
    off = sorted(((a, f) for i, (f, a) in enumerate(sp) if i not in near and f > 200.0),
                 reverse=True)[:3]
    head, ts = read_csv(os.path.join(d, "timeseries.csv"))
    iy, iz = head.index("inner_acc_y_m_s2"), head.index("inner_acc_z_m_s2")
    y = [r[iy] for r in ts]
    z = [r[iz] for r in ts]
    fs = 1.0 / (ts[1][0] - ts[0][0])
    rms = lambda x: math.sqrt(sum((v - sum(x) / len(x)) ** 2 for v in x) / len(x))
    i3 = int(round(3 * fvc / df))
    i3 = max(range(i3 - 1, i3 + 2), key=lambda i: amp[i])
    f3 = sp[i3][0]
    return {
        "level_dB": "%.2f" % js["acceleration_level_dB"],
        "a_rms_m_s2": "%.1f" % js["a_rms_m_s2"],
        "f_vc_Hz": "%.1f" % fvc,
        "loaded_rollers": "%.2f" % js["loaded_rollers_mean"],
        "cage_slip_pct": "%.3f" % (100 * js["cage_slip"]),
        **{"line%d_m_s2" % (k + 1): "%.2f" % lines[k] for k in range(8)},
        "harmonic_share_pct": "%.1f" % (100 * harm_share),
        "bands_pct": " ".join("%d:%.0f" % (b, 100 * e / tot)
                              for b, e in sorted(bands.items()) if e / tot >= 0.03),
        "off_harmonic_Hz": " ".join("%.0f" % f for a, f in off),
        "off_harmonic_m_s2": " ".join("%.2f" % a for a, f in off),
        "rms_along_m_s2": "%.1f" % rms(y),
        "rms_across_m_s2": "%.1f" % rms(z),
        "line3_along_m_s2": "%.2f" % dft_amp(y, fs, f3),
        "line3_across_m_s2": "%.2f" % dft_amp(z, fs, f3),
    }


def main():
    out = sys.argv[1]
    rows = []
    for arg in sys.argv[2:]:
        name, d = arg.split("=", 1)
        rows.append({"run": name, **analyse(d)})
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(",".join(str(v) for v in r.values()))


main()
