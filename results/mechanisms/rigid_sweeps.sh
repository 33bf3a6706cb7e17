#!/usr/bin/env bash
# Rigid support, F_r = 200:2000:50 N at 10,000 r/min: the default bearing,
# the inner ring mass x0.8 and x1.25 (default 0.07378 kg, from geometry),
# the bearing's elastic modulus (contact stiffness) x0.8 and x1.25.
# Keeps sweep.csv and sweep.json of each (docs/validation.md section 2.6).
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
one() { local name=$1; shift; local a=(); for s in "$@"; do a+=(--set "$s"); done
  rm -rf $R/rigid_Fr_$name
  $G sweep $CFG --support rigid --vary operating.radial_load_N=200:2000:50 --jobs 2 \
     --quiet --out $R/rigid_Fr_$name "${a[@]}" > /dev/null
  (cd $R/rigid_Fr_$name && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock); }
one base
one m0.8 bearing.inner_ring_mass_kg=0.05902
one m1.25 bearing.inner_ring_mass_kg=0.09222
one E0.8 bearing.elastic_modulus_GPa=164.8
one E1.25 bearing.elastic_modulus_GPa=257.5
