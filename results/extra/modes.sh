#!/usr/bin/env bash
# Which mode amplifies 3 f_vc on the rigid support?  Spectra by band with the
# cage mass and inertia doubled, and with the inner ring mass doubled
# (docs/validation.md section 2.3).  Writes modes_bands.csv.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=${CFG:-configs/default.yaml}; R=results/extra
one() { local name=$1; shift; local a=(); for s in "$@"; do a+=(--set "$s"); done
  rm -rf $R/mode_$name
  $G simulate $CFG --support rigid --json --out $R/mode_$name "${a[@]}" > $R/mode_$name.json
  rm -rf $R/mode_$name/report.html $R/mode_$name/figures
  rm -f $R/mode_$name/rigid/timeseries.csv $R/mode_$name/rigid/rollers.csv $R/mode_$name/rigid/cage_orbit.csv; }
one base
one cage_x2 cage.mass_kg=0.06 cage.inertia_kg_m2=6.3375e-05
one inner_x2 bearing.inner_ring_mass_kg=0.1482
python3 - <<'P'
import csv, json, os
R = "results/extra"
with open(os.path.join(R, "modes_bands.csv"), "w") as out:
    out.write("run,level_dB,f_vc_Hz,top_lines_Hz,bands_pct\n")
    for name in ("base", "cage_x2", "inner_x2"):
        js = json.load(open(os.path.join(R, "mode_%s.json" % name)))
        rows = [(float(a), float(b)) for a, b in list(csv.reader(open(os.path.join(R, "mode_%s/rigid/spectrum.csv" % name))))[1:]]
        tot = sum(a * a for f, a in rows)
        bands = [0.0] * 16
        for f, a in rows:
            if f < 16000: bands[int(f // 1000)] += a * a
        top = sorted(rows, key=lambda r: -r[1])[:6]
        out.write("%s,%.3f,%.2f,%s,%s\n" % (name, js["acceleration_level_dB"], js["f_vc_Hz"],
                  " ".join("%.0f" % f for f, a in top),
                  " ".join("%d:%.0f" % (i, 100 * b / tot) for i, b in enumerate(bands) if b / tot >= 0.02)))
P
cat $R/modes_bands.csv
