#!/usr/bin/env python3
"""Contact stiffness k(delta) = dQ/ddelta of one crowned roller (logarithmic
crown, 5 um drop, l = 7.6 mm; src/contact.h) with N slices, relative to the
continuous slice law (N = 4000), over the approach range of the reference
point (0..1.1 um).  Shows the engagement steps that make the level depend on
N (docs/validation.md).  Writes slice_stiffness.csv."""
import math, sys
ce = 5e-6


def crown(u):
    return ce * math.log(1.0 / (1.0 - (1.0 - 1.0 / math.e) * u * u))


def k_of(delta, N):
    s = 0.0
    for k in range(N):
        u = abs(-1.0 + (2 * k + 1) / N)
        d = delta - crown(u)
        if d > 0:
            s += (10.0 / 9.0) * d ** (1.0 / 9.0) / N
    return s


out = sys.argv[1] if len(sys.argv) > 1 else "slice_stiffness.csv"
Ns = [6, 10, 16, 24, 32, 64]
deltas = [i * 1e-9 for i in range(50, 1101, 2)]
ref = [k_of(d, 4000) for d in deltas]
with open(out, "w") as f:
    f.write("delta_um," + ",".join("k_rel_N%d" % n for n in Ns) + "\n")
    for d, r in zip(deltas, ref):
        f.write("%.3f," % (d * 1e6) + ",".join("%.5f" % (k_of(d, n) / r) for n in Ns) + "\n")
for n in Ns:
    rel = [k_of(d, n) / r for d, r in zip(deltas, ref)]
    # rms deviation and largest jump between neighbouring approaches (2 nm)
    dev = math.sqrt(sum((x - 1) ** 2 for x in rel) / len(rel))
    jump = max(abs(b - a) for a, b in zip(rel, rel[1:]))
    print("N=%2d  rms dev of k from continuous %.3f   largest step over 2 nm %.3f" % (n, dev, jump))
