#!/usr/bin/env bash
# What-if (not a design): the default GES with its beam modulus divided by
# 10 and 100 (k_radial 1.24e8 and 1.24e7 N/m; the outer ring is unchanged),
# to test whether BES falls below BRS once the support is softer than the
# roller contacts (docs/validation.md section 2).  Writes soft_ges.csv.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=${CFG:-configs/default.yaml}; R=results/extra
# every command refuses a GES modulus outside its plausible range (50..450
# GPa): then this what-if cannot run, and soft_ges.csv stays as it is (the
# old-law run docs/validation.md quotes)
if ! $G stiffness $CFG --json --set ges.elastic_modulus_GPa=2.06 > /dev/null 2>&1; then
  echo "soft.sh: not run: ges.elastic_modulus_GPa 20.6 and 2.06 are outside the plausible range; $R/soft_ges.csv left unchanged" >&2
  exit 0
fi
echo "E_ges_GPa,speed_rpm,k_radial_N_per_m,level_dB,cage_slip,f_vc_Hz,loaded_rollers" > $R/soft_ges.csv.tmp
for sp in 10000 14000; do
  for E in 206 20.6 2.06; do
    k=$($G stiffness $CFG --json --set ges.elastic_modulus_GPa=$E | python3 -c "import json,sys; print('%.4g'%json.load(sys.stdin)['k_radial_N_per_m'])")
    $G simulate $CFG --support ges --json --set ges.elastic_modulus_GPa=$E --set operating.speed_rpm=$sp | python3 -c "
import json,sys; d=json.load(sys.stdin)
print('$E,$sp,$k,%.3f,%.6f,%.2f,%.3f'%(d['acceleration_level_dB'],d['cage_slip'],d['f_vc_Hz'],d['loaded_rollers_mean']))" >> $R/soft_ges.csv.tmp
  done
done
mv $R/soft_ges.csv.tmp $R/soft_ges.csv
