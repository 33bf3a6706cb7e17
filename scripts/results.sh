#!/usr/bin/env bash
# Regenerate results/: the seed paper's studies with the default bearing
# (docs/validation.md compares them with the paper's trends) and the default
# optimisation.  Usage: scripts/results.sh [JOBS]   (make results)
set -euo pipefail
cd "$(dirname "$0")/.."
G=./build/gesopt
CFG=configs/default.yaml
J=${1:-2}
R=results
mkdir -p "$R"
start=$(date +%s)
run() { echo "+ $*" >&2; "$@"; }
# level and spectrum against n, both supports
run $G sweep $CFG --vary ges.arc_count=16:32:2 --support both --out $R/sweep_n --jobs "$J"
# against H for n in {16, 20, 24, 28, 32}
run $G sweep $CFG --vary ges.arc_count=16,20,24,28,32 --vary ges.beam_thickness_mm=0.2:0.8:0.1 \
    --out $R/sweep_H --jobs "$J"
# against H' and alpha at n = 24
run $G sweep $CFG --vary ges.groove_gap_mm=0.4:1.6:0.2 --out $R/sweep_Hp --jobs "$J"
run $G sweep $CFG --vary ges.transition_angle_deg=1:5:0.5 --out $R/sweep_alpha --jobs "$J"
# against F_r and speed on both supports
run $G sweep $CFG --vary ges.arc_count=16,20,24,28,32 --vary operating.radial_load_N=200:2000:300 \
    --support both --out $R/sweep_Fr --jobs "$J"
run $G sweep $CFG --vary ges.arc_count=16,20,24,28,32 --vary operating.speed_rpm=2000:14000:2000 \
    --support both --out $R/sweep_speed --jobs "$J"
# the default optimisation
run $G optimise $CFG --out $R/optimise --jobs "$J"
echo "results/ regenerated in $(( $(date +%s) - start )) s" >&2
