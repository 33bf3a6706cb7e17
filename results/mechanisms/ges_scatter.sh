#!/usr/bin/env bash
# The default form's own scatter (docs/validation.md section 1.2's method):
# six 1e-9 perturbations of the load, F_r = 1000 (1 + k 1e-9) N, k = 1..6,
# on the GES at n = 24, 26 and 28.  Keeps sweep.csv and sweep.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
L=1000.000001,1000.000002,1000.000003,1000.000004,1000.000005,1000.000006
for n in 24 26 28; do
  rm -rf $R/ges_scatter_n$n
  $G sweep $CFG --support ges --vary operating.radial_load_N=$L --set ges.arc_count=$n \
     --jobs 2 --quiet --out $R/ges_scatter_n$n > /dev/null
  (cd $R/ges_scatter_n$n && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock)
done
