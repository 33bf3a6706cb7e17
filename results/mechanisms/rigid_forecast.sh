#!/usr/bin/env bash
# A forecast test, not a proposed bearing: the inner ring mass at which the
# estimate sqrt(F_r / (m delta)) / 2 pi = 3 f_vc puts the rigid support's
# 3 f_vc peak at 1400 N (m = K_secant(1400 N) / (2 pi 3 f_vc)^2 =
# 8.6507e7 / (2 pi 4344 Hz)^2 = 0.1161 kg, static_k_rigid.csv and the base
# sweep's f_vc); rigid support, F_r = 1000:1800:100 N.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
rm -rf $R/rigid_Fr_m0.1161
$G sweep $CFG --support rigid --vary operating.radial_load_N=1000:1800:100 --jobs 2 --quiet \
   --out $R/rigid_Fr_m0.1161 --set bearing.inner_ring_mass_kg=0.1161 > /dev/null
(cd $R/rigid_Fr_m0.1161 && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock)
