#!/usr/bin/env bash
# Extra runs behind docs/validation.md: (1) the level's scatter from
# round-off-size perturbations of the load (chaotic stationary state);
# (2) spectra by band of a few designs, the static bearing stiffness; (3) the rigid support against F_r on
# a fine grid (resonance crossings).  One run at a time.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=${CFG:-configs/default.yaml}; R=results/extra
# (1) perturbation ensemble at the reference point, default settings
echo "support,radial_load_N,level_dB,cage_slip,f_vc_Hz,wall_s,steps" > $R/perturbation.csv
for s in rigid ges; do
  for F in 1000 1000.000001 1000.000002 1000.000003 1000.000004 1000.000005; do
    $G simulate $CFG --support $s --json --set operating.radial_load_N=$F | python3 -c "
import json,sys; d=json.load(sys.stdin)
print('$s,$F,%.4f,%.6f,%.3f,%.2f,%d'%(d['acceleration_level_dB'],d['cage_slip'],d['f_vc_Hz'],d['wall_s'],d['cvode']['steps']))" >> $R/perturbation.csv
  done
done
# (2) spectra: energy share by 1 kHz band of the inner ring acceleration
spec() { # name support sets...
  local name=$1 sup=$2; shift 2
  local args=(); for a in "$@"; do args+=(--set "$a"); done
  rm -rf $R/spec_$name
  $G simulate $CFG --support $sup --json --out $R/spec_$name "${args[@]}" > $R/spec_$name.json
  # keep the spectrum, the summary, the config and the provenance (DIR/SUPPORT/)
  rm -rf $R/spec_$name/report.html $R/spec_$name/figures
  rm -f $R/spec_$name/$sup/timeseries.csv $R/spec_$name/$sup/rollers.csv $R/spec_$name/$sup/cage_orbit.csv
}
spec rigid rigid
spec ges_n24 ges
spec ges_n26 ges ges.arc_count=26
spec ges_n32 ges ges.arc_count=32
spec ges_n20_H0.2 ges ges.arc_count=20 ges.beam_thickness_mm=0.2
spec rigid_800N rigid operating.radial_load_N=800
python3 - <<'P'
import csv, glob, json, os
R = "results/extra"
out = open(os.path.join(R, "spectrum_bands.csv"), "w")
out.write("run,level_dB,f_vc_Hz," + ",".join("band_%d_%d_kHz_pct" % (b, b + 1) for b in range(16)) + ",top_lines_Hz\n")
for d in sorted(glob.glob(os.path.join(R, "spec_*/*/spectrum.csv"))):
    name = d.split("/")[-3][5:]
    js = json.load(open(os.path.join(R, "spec_%s.json" % name)))
    rows = [(float(a), float(b)) for a, b in list(csv.reader(open(d)))[1:]]
    bands = [0.0] * 16
    for f, a in rows:
        if f < 16000: bands[int(f // 1000)] += a * a
    tot = sum(a * a for f, a in rows)
    top = sorted(rows, key=lambda r: -r[1])[:5]
    out.write("%s,%.3f,%.2f,%s,%s\n" % (name, js["acceleration_level_dB"], js["f_vc_Hz"],
              ",".join("%.1f" % (100 * b / tot) for b in bands), " ".join("%.0f" % f for f, a in top)))
P
# (2b) the bearing's static radial stiffness at 1000 N: (F2 - F1)/(u2 - u1)
for F in 950 1050; do
  $G static $CFG --support rigid --fr $F --json > $R/static_rigid_${F}N.json
done
# (3) rigid support against F_r, fine (afresh: a stored run would be served)
rm -rf $R/sweep_Fr_rigid_fine
$G sweep $CFG --vary operating.radial_load_N=600:1500:50 --support rigid --out $R/sweep_Fr_rigid_fine --jobs ${J:-1}
