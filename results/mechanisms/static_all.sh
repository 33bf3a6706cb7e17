#!/usr/bin/env bash
# Linearised inner ring stiffness and translation frequencies from the
# static model (static_k.py), F_r = 200:2000:100 N at 10,000 r/min.
set -euo pipefail
cd "$(dirname "$0")/../.."
R=results/mechanisms; L=$(seq -s, 200 100 2000); K="python3 $R/static_k.py"
$K $R/static_k_rigid.csv rigid 0 $L > /dev/null
$K $R/static_k_rigid_E0.8.csv rigid 0 $L bearing.elastic_modulus_GPa=164.8 > /dev/null
$K $R/static_k_rigid_E1.25.csv rigid 0 $L bearing.elastic_modulus_GPa=257.5 > /dev/null
$K $R/static_k_rigid_Pd10.csv rigid 0 $L bearing.diametral_clearance_um=10 > /dev/null
$K $R/static_k_rigid_Pd30.csv rigid 0 $L bearing.diametral_clearance_um=30 > /dev/null
# the default form (quasi_static / seed) on the GES: n = 16:32:2 at 1000 and
# 400 N, and n = 24 over the loads
$K $R/static_k_ges_n24.csv ges 0 $L > /dev/null
T=${TMPDIR:-/tmp}; : > $R/static_k_ges_n.csv
for n in 16 18 20 22 24 26 28 30 32; do
  $K $T/static_k_ges_$n.csv ges 0 400,1000 ges.arc_count=$n > /dev/null
  if [ ! -s $R/static_k_ges_n.csv ]; then cat $T/static_k_ges_$n.csv > $R/static_k_ges_n.csv
  else tail -n +2 $T/static_k_ges_$n.csv >> $R/static_k_ges_n.csv; fi
done
python3 $R/beam_phase.py 1000 > /dev/null
# n = 16 and 20 over 200:1000:100 N (T7)
for n in 16 20; do
  $K $R/static_k_ges_n${n}_Fr.csv ges 0 $(seq -s, 200 100 1000) ges.arc_count=$n > /dev/null
done
python3 $R/damping_est.py > /dev/null
python3 $R/qs_excitation.py > /dev/null
