#!/usr/bin/env bash
# GES stiffness and supported ring modes of the swept designs (gesopt stiffness),
# used by docs/validation.md to explain the trends.  Writes results/stiffness.csv.
set -euo pipefail
cd "$(dirname "$0")/.."
G=${GESOPT:-./build/gesopt}
out=results/stiffness.csv
echo "key,value,k_chord_N_per_m,k_bisector_N_per_m,k_radial_N_per_m,deflection_rigid_ring_um,beam_stress_rigid_ring_MPa,mode1_Hz,mode2_Hz,mode3_Hz,mode4_Hz,beam_radius_mm,span_deg" > $out.tmp
one() {
  $G stiffness configs/default.yaml --json --set "$1=$2" | python3 -c "
import json,sys; d=json.load(sys.stdin); b=d['beam']; m=sorted(set(round(x,1) for x in d['ring_supported_modes_Hz']))
print('$1,$2,%.5g,%.5g,%.5g,%.4g,%.4g,%.0f,%.0f,%.0f,%.0f,%.4g,%.4g'%(b['k_chord_N_per_m'],b['k_bisector_N_per_m'],d['k_radial_N_per_m'],d['deflection_rigid_ring_um'],d['beam_stress_rigid_ring_MPa'],m[0],m[1],m[2],m[3],b['radius_mm'],b['span_deg']))" >> $out.tmp
}
for n in 16 18 20 22 24 26 28 30 32; do one ges.arc_count $n; done
for H in 0.2 0.3 0.4 0.5 0.6 0.8; do one ges.beam_thickness_mm $H; done
for Hp in 0.4 0.8 1.2 1.6; do one ges.groove_gap_mm $Hp; done
for a in 1 2 3 4 5; do one ges.transition_angle_deg $a; done
mv $out.tmp $out
