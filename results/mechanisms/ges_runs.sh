#!/usr/bin/env bash
# Spectra of the default form (quasi_static / seed) and the rigid support
# for T1 and T7, two simulations at a time; then spec.py's tables.
#   n = 16:32:2 on the GES at 1000 N          -> spectra_n.csv
#   400 N: rigid, GES n = 16 and n = 20        -> spectra_400N.csv
#   rigid 800 N and 1000 N, GES n = 24 at 800 N -> spectra_ref.csv
# The runs go to ${TMPDIR:-/tmp}/mech_spec; a few spectra (0-12 kHz) are
# kept in spectra/.
set -euo pipefail
cd "$(dirname "$0")/../.."
G=${GESOPT:-./build/gesopt}; CFG=configs/default.yaml; R=results/mechanisms
T=${TMPDIR:-/tmp}/mech_spec; mkdir -p $T $R/spectra
run() { local name=$1 sup=$2; shift 2; rm -rf $T/$name
  $G simulate $CFG --support $sup --quiet --out $T/$name "$@" > $T/$name.txt; }
export -f run; export G CFG T
{ for n in 16 18 20 22 24 26 28 30 32; do echo "n$n ges --set ges.arc_count=$n"; done
  echo "rigid400 rigid --fr 400"
  echo "ges400_n16 ges --fr 400 --set ges.arc_count=16"
  echo "ges400_n20 ges --fr 400 --set ges.arc_count=20"
  echo "rigid800 rigid --fr 800"
  echo "rigid1000 rigid --fr 1000"
  echo "ges800_n24 ges --fr 800"
} | xargs -P 2 -L 1 bash -c 'run $0 "$@"'
a=(); for n in 16 18 20 22 24 26 28 30 32; do a+=(n$n=$T/n$n/ges); done
python3 $R/spec.py $R/spectra_n.csv "${a[@]}" > /dev/null
python3 $R/spec.py $R/spectra_400N.csv rigid400=$T/rigid400/rigid \
  ges400_n16=$T/ges400_n16/ges ges400_n20=$T/ges400_n20/ges > /dev/null
python3 $R/spec.py $R/spectra_ref.csv rigid800=$T/rigid800/rigid rigid1000=$T/rigid1000/rigid \
  ges1000_n24=$T/n24/ges ges800_n24=$T/ges800_n24/ges > /dev/null
for k in rigid400/rigid ges400_n16/ges ges400_n20/ges rigid800/rigid n24/ges n28/ges; do
  awk -F, 'NR == 1 || $1 <= 12000' $T/$k/spectrum.csv > $R/spectra/$(echo $k | tr / _).csv
done
# the mean roller loads by azimuth of the GES n = 16, 24, 32 and rigid 800 N runs
for k in n16/ges n24/ges n32/ges rigid800/rigid; do
  cp $T/$k/rollers.csv $R/spectra/$(echo $k | tr / _)_rollers.csv
done
