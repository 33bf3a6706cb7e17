#!/usr/bin/env bash
# Rigid support, F_r = 200:2000:100 N at 10,000 r/min, diametral clearance
# 10 and 30 um (default 20 um).  Keeps sweep.csv and sweep.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
one() { local name=$1; shift; local a=(); for s in "$@"; do a+=(--set "$s"); done
  rm -rf $R/rigid_Fr_$name
  $G sweep $CFG --support rigid --vary operating.radial_load_N=200:2000:100 --jobs 2 \
     --quiet --out $R/rigid_Fr_$name "${a[@]}" > /dev/null
  (cd $R/rigid_Fr_$name && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock); }
one Pd10 bearing.diametral_clearance_um=10
one Pd30 bearing.diametral_clearance_um=30
