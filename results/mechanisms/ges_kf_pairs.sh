#!/usr/bin/env bash
# Matched foundation stiffness k_f = (n/2) K_rr: n = 24 with H = 0.465 mm
# (k_f 2.373e7 N/m, as n = 28 at H = 0.4 mm: 2.374e7) and n = 28 with
# H = 0.343 mm (k_f 1.80e7 N/m, as n = 24 at H = 0.4 mm: 1.81e7); default
# form, 1000 N, 10,000 r/min.  Writes kf_pairs.txt (simulate's JSON level).
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
: > $R/kf_pairs.txt
for p in "24 0.465" "28 0.343"; do set -- $p
  $G simulate $CFG --support ges --quiet --json --set ges.arc_count=$1 --set ges.beam_thickness_mm=$2 \
    | python3 -c "import json,sys; d=json.load(sys.stdin); print('n=$1 H=$2 level_dB=%.3f peaks=%s' % (d['acceleration_level_dB'], [round(x, 2) for x in d['spectrum_peaks']]))" >> $R/kf_pairs.txt &
done
wait
