#!/bin/sh
# Dense map of the default envelope objective at the screening fidelity,
# with the chosen design marked (issue 16: "show that search").  Two
# full-factorial grids through the optimiser's own evaluation path
# (constraints, the 9-point envelope, energy mean, the store) with
# design.screen_sample: grid and no search:
#   nH      every n (16..32) x NH_LEVELS values of H, H' and alpha held at
#           the chosen design's;
#   Halpha  NA_LEVELS values of H and of alpha (design.grid_levels is one
#           count for every continuous variable), n and H' held at the
#           chosen design's.
# `gesopt sweep` would give the level at one operating point only; the map
# has to be of the objective that the optimiser minimises.
# Each grid's store is kept, so a killed map resumes (run it again).
#
# usage: scripts/dense_map.sh [BEST_JSON] [OUT]
#   BEST_JSON  the chosen design (default results/optimise/best.json)
#   OUT        output folder (default results/dense_map)
# env: GESOPT (./build/gesopt), CONFIG (configs/default.yaml), JOBS (2),
#      NH_LEVELS (13: H every 0.05 mm), NA_LEVELS (11: H every 0.06 mm,
#      alpha every 0.4 deg; 0: no H x alpha map).
# Cost: (17 x 13 + 11 x 11) designs x 9 points at the screening fidelity,
# about an hour on 2 idle cores (docs/optimiser.md).
# Output: OUT/nH/, OUT/Halpha/ (run folders: history.csv, best.json, ...),
# OUT/dense_map_nH.dat, OUT/dense_map_Halpha.dat (x y objective_dB, feasible
# designs only), OUT/dense_map.gp and, with gnuplot, OUT/dense_map.svg.
set -eu
BEST=${1:-results/optimise/best.json}
OUT=${2:-results/dense_map}
GESOPT=${GESOPT:-./build/gesopt}
CONFIG=${CONFIG:-configs/default.yaml}
JOBS=${JOBS:-2}
NH_LEVELS=${NH_LEVELS:-13}
NA_LEVELS=${NA_LEVELS:-11}
mkdir -p "$OUT"
eval "$(python3 - "$BEST" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))["design"]
print("N=%d H=%.4f HP=%.4f A=%.4f" % (d["arc_count"], d["beam_thickness_mm"],
                                      d["groove_gap_mm"], d["transition_angle_deg"]))
PY
)"
echo "dense_map: chosen design n $N, H $H mm, H' $HP mm, alpha $A deg (from $BEST)"
GRID="--set design.strategy=staged --set design.screen_sample=grid --set design.search_designs=0 --set design.form_spread=false \
 --set design.confirm_count=1"
run() { # DIR SETS...
  dir=$1; shift
  r=""; [ -f "$dir/store.sqlite" ] && r=--resume
  # shellcheck disable=SC2086
  "$GESOPT" optimise "$CONFIG" --out "$dir" --jobs "$JOBS" $r $GRID "$@" >"$dir.txt"
}
mkdir -p "$OUT/nH"
run "$OUT/nH" --set ges.groove_gap_mm="$HP" --set ges.transition_angle_deg="$A" \
  --set design.fix_Hp=true --set design.fix_alpha=true --set design.grid_levels_n=0 \
  --set design.grid_levels="$NH_LEVELS"
if [ "$NA_LEVELS" -gt 0 ]; then
  mkdir -p "$OUT/Halpha"
  run "$OUT/Halpha" --set ges.arc_count="$N" --set ges.groove_gap_mm="$HP" \
    --set design.fix_n=true --set design.fix_Hp=true --set design.grid_levels="$NA_LEVELS"
fi
python3 - "$OUT" <<'PY'
import csv, os, sys
out = sys.argv[1]
for name, x, y in (("nH", "n", "H_mm"), ("Halpha", "H_mm", "alpha_deg")):
    if not os.path.exists("%s/%s/history.csv" % (out, name)):
        continue
    rows = list(csv.DictReader(open("%s/%s/history.csv" % (out, name))))
    with open("%s/dense_map_%s.dat" % (out, name), "w") as f:
        f.write("# %s %s objective_dB (screening fidelity, feasible designs)\n" % (x, y))
        for r in rows:
            if r["stage"] == "screen" and r["feasible"] == "1" and float(r["objective_dB"]) < 200:
                f.write("%s %s %s\n" % (r[x], r[y], r["objective_dB"]))
PY
PANELS=1; [ "$NA_LEVELS" -gt 0 ] && PANELS=2
cat >"$OUT/dense_map.gp" <<GP
# dense map of the envelope objective (screening fidelity); x: chosen design
set terminal svg size 1100,460 dynamic enhanced font "sans,11"
set output "$OUT/dense_map.svg"
set multiplot layout 1,$PANELS
set palette rgbformulae 33,13,10
set cblabel "energy-mean level, dB"
set title "n x H (H' $HP mm, alpha $A deg)"
set xlabel "arc count n"; set ylabel "H, mm"
plot "$OUT/dense_map_nH.dat" u 1:2:3 w p pt 5 ps 2.2 palette notitle, \\
     "-" u 1:2 w p pt 2 ps 3 lw 3 lc rgb "black" title "chosen"
$N $H
e
GP
if [ "$NA_LEVELS" -gt 0 ]; then cat >>"$OUT/dense_map.gp" <<GP
set title "H x alpha (n $N, H' $HP mm)"
set xlabel "H, mm"; set ylabel "alpha, deg"
plot "$OUT/dense_map_Halpha.dat" u 1:2:3 w p pt 5 ps 2.2 palette notitle, \\
     "-" u 1:2 w p pt 2 ps 3 lw 3 lc rgb "black" title "chosen"
$H $A
e
GP
fi
echo "unset multiplot" >>"$OUT/dense_map.gp"
if command -v gnuplot >/dev/null 2>&1; then gnuplot "$OUT/dense_map.gp" && echo "dense_map: $OUT/dense_map.svg"; fi
