#!/usr/bin/env bash
# The default form on the GES, n = 16:32:2 at 1000 N with the inner ring
# mass x1.25 and x0.8: does the n-minimum move with the mass (a resonance)
# or stay (a property of the static load distribution)?  Keeps sweep.csv
# and sweep.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
one() { local name=$1; shift
  rm -rf $R/$name
  $G sweep $CFG --support ges --jobs 2 --quiet --out $R/$name "$@" > /dev/null
  (cd $R/$name && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock); }
one ges_n_m1.25 --vary ges.arc_count=16:32:2 --set bearing.inner_ring_mass_kg=0.09222
one ges_n_m0.8 --vary ges.arc_count=16:32:2 --set bearing.inner_ring_mass_kg=0.05902
