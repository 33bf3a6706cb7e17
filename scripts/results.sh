#!/usr/bin/env bash
# Regenerate results/: the convergence study of the inner loop and the seed
# paper's studies with the default bearing (docs/validation.md compares them
# with the paper's trends), optionally the default optimisation.
# Usage: scripts/results.sh [JOBS]   (make results)
#   CONVERGENCE=0  skip the convergence study (about 15 min on one core)
#   OPTIMISE=1     also run the default optimisation at the config's stage
#                  budgets (48 + 24 + 3 designs x 9 envelope points, about
#                  half an hour on 2 idle cores)
#   DENSE=1        the dense map around results/optimise's chosen design
#                  (scripts/dense_map.sh, about an hour on 2 cores)
#   FULL=1         the denser grids (about 3x the points)
#   EXTRA=0        skip results/extra (perturbations, spectra, softer GES)
#   GESOPT=path    another gesopt binary
#   RESUME=1       keep the sweep folders (continue an interrupted run with
#                  the same model settings; nothing stored is re-simulated)
# The grids below are the ones docs/validation.md reports.
set -euo pipefail
cd "$(dirname "$0")/.."
G=${GESOPT:-./build/gesopt}
CFG=configs/default.yaml
J=${1:-2}
R=results
mkdir -p "$R"
start=$(date +%s)
run() { echo "+ $*" >&2; "$@"; }
# a sweep's store belongs to the model settings it was made with (the store
# refuses another model): start each study afresh unless RESUME=1
fresh() { if [ "${RESUME:-0}" != 1 ]; then rm -rf "$@"; fi; }
fresh $R/sweep_n $R/sweep_H $R/sweep_Hp $R/sweep_alpha $R/sweep_Fr $R/sweep_speed
# results/extra/run.sh makes (and removes) its own folders: EXTRA=0 keeps them
if [ "${FULL:-0}" = 1 ]; then
  N=16:32:2; NS=16,20,24,28,32; H=0.2:0.8:0.1; HP=0.4:1.6:0.2; AL=1:5:0.5
  FR=200:2000:200; SP=2000:14000:2000; NSP=16,20,24,28,32
else
  N=16:32:2; NS=20,24,28; H=0.2,0.3,0.4,0.5,0.6,0.8; HP=0.4:1.6:0.4; AL=1:5:1
  FR=200,400,600,800,1000,1400,2000; SP=4000:14000:2000; NSP=24
fi
# convergence of the level in the slices, tolerance, output rate, window
if [ "${CONVERGENCE:-1}" = 1 ]; then
  # at the earlier defaults (slices 10, 4 measured revolutions)
  run python3 $R/convergence/study.py $R/convergence/coarse model.slices=10 steady.measure_revolutions=4
  # scatter separated: 24 measured revolutions, 4-revolution blocks
  run python3 $R/convergence/study_long.py $R/convergence/long 24
  run python3 $R/convergence/study_long.py $R/convergence/long 16 both fine
  run python3 $R/convergence/slice_stiffness.py $R/convergence/slice_stiffness.csv
  # the built-in check at the chosen defaults
  run $G simulate $CFG --support both --json --convergence > $R/convergence/defaults_convergence.json
fi
# level and spectrum against n, both supports (the rigid support once)
run $G sweep $CFG --vary ges.arc_count=$N --support both --out $R/sweep_n --jobs "$J"
# against H for several n
run $G sweep $CFG --vary ges.arc_count=$NS --vary ges.beam_thickness_mm=$H \
    --support ges --out $R/sweep_H --jobs "$J"
# against H' and alpha at n = 24
run $G sweep $CFG --vary ges.groove_gap_mm=$HP --support ges --out $R/sweep_Hp --jobs "$J"
run $G sweep $CFG --vary ges.transition_angle_deg=$AL --support ges --out $R/sweep_alpha --jobs "$J"
# against F_r and speed on both supports
run $G sweep $CFG --vary ges.arc_count=16,20,24 --vary operating.radial_load_N=$FR \
    --support both --out $R/sweep_Fr --jobs "$J"
run $G sweep $CFG --vary ges.arc_count=$NSP --vary operating.speed_rpm=$SP \
    --support both --out $R/sweep_speed --jobs "$J"
# what docs/validation.md uses to explain the trends (EXTRA=0 skips)
if [ "${EXTRA:-1}" = 1 ]; then
  run results/stiffness.sh
  # the n sweep again with the other linear solver: the scatter across designs
  fresh $R/extra/sweep_n_solver_swap
  run $G sweep $CFG --vary ges.arc_count=$N --support both --out $R/extra/sweep_n_solver_swap \
      --set solver.linear_solver=klu --set solver.jacobian=structured --jobs "$J"
  run env J="$J" results/extra/run.sh
  run results/extra/soft.sh
  run results/extra/modes.sh
  run results/convergence/figure.sh
fi
# the stores are caches: keep results/ small
find $R -name 'store*.sqlite*' -size +5M -print -delete
if [ "${OPTIMISE:-0}" = 1 ]; then
  run $G optimise $CFG --out $R/optimise --jobs "$J"
fi
# the dense map of the envelope objective around the chosen design
# (scripts/dense_map.sh; about an hour on 2 cores)
if [ "${DENSE:-0}" = 1 ]; then
  run env GESOPT=$G JOBS="$J" scripts/dense_map.sh $R/optimise/best.json $R/dense_map
fi
echo "results/ regenerated in $(( $(date +%s) - start )) s" >&2
