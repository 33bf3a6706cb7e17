#!/usr/bin/env bash
# The default form (quasi_static / seed) on the GES:
#   ges_Fr_n16, ges_Fr_n20: F_r = 200:1000:50 N, n = 16 and 20 (T7: does the
#     GES have its own k f_vc resonance peaks over the load, and how high?)
#   ges_n_K16: n = 16:32:2 with ring.modes = 16, so K = 16 modes at every n
#     (the default K = max(12, ceil(n/2)) grows from 12 to 16 above n = 24)
# Keeps sweep.csv and sweep.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
one() { local name=$1; shift
  rm -rf $R/$name
  $G sweep $CFG --support ges --jobs 2 --quiet --out $R/$name "$@" > /dev/null
  (cd $R/$name && rm -rf store.sqlite* report.html figures provenance.json config.json gesopt.lock); }
one ges_Fr_n16 --vary operating.radial_load_N=200:1000:50 --set ges.arc_count=16
one ges_Fr_n20 --vary operating.radial_load_N=200:1000:50 --set ges.arc_count=20
one ges_n_K16 --vary ges.arc_count=16:32:2 --set ring.modes=16
