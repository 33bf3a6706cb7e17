#!/bin/sh
# Quick-config acceptance of the staged optimiser (issue 16): on
# configs/quick.yaml with design.fix_Hp, design.fix_alpha and the energy-mean
# objective,
#   1. the staged run (Sobol screening at quick's fidelity, GP search,
#      confirmation of its best candidates at the default fidelity:
#      16 slices, 8 measured revolutions, cap 40);
#   2. the brute force: the full (n, H) grid n = 16:32:4, H = 0.2:0.8:0.1 at
#      quick's fidelity (design.screen_sample: grid, no search), whose
#      LEADERS best designs are re-simulated the same way (confirmation at
#      the default fidelity);
# and the check: the staged run's confirmed level is within TOL_DB (0.5 dB)
# of the brute force's best confirmed level.  Both runs go through the same
# evaluation path (constraints, envelope, store).
#
# usage: scripts/accept_quick.sh [OUT] (default runs/accept_quick); env
# GESOPT (binary, default ./build/gesopt), JOBS (2), SCREEN (51: 3 per n),
# SEARCH (15), CONFIRM (4), LEADERS (5), TOL_DB (0.5).  Prints both runs'
# summaries and a last line "accept_quick: PASS|FAIL ..."; exit 0 on pass.
# With /usr/bin/time, OUT/staged.time and OUT/brute.time hold each run's
# wall and CPU time (user + sys: on the shared machine CPU / JOBS is the
# idle-machine wall time).  An OUT from an earlier run is resumed (its stores
# serve every stored point), so the brute force is simulated once.
set -eu
OUT=${1:-runs/accept_quick}
GESOPT=${GESOPT:-./build/gesopt}
JOBS=${JOBS:-2}
SCREEN=${SCREEN:-51}
SEARCH=${SEARCH:-15}
CONFIRM=${CONFIRM:-4}
LEADERS=${LEADERS:-5}
TOL_DB=${TOL_DB:-0.5}
COMMON="--set design.fix_Hp=true --set design.fix_alpha=true --set design.objective=energy_mean \
 --set design.strategy=staged --set design.confirm_slices=16 \
 --set design.confirm_measure_revolutions=8 --set design.confirm_max_revolutions=40"
mkdir -p "$OUT"
resume() { [ -f "$1/store.sqlite" ] && echo --resume || true; }
timed() { # FILE CMD...: run CMD, its /usr/bin/time -v report into FILE
  f=$1; shift
  if [ -x /usr/bin/time ]; then /usr/bin/time -v -o "$f" "$@"; else "$@"; fi
}
cpu() { [ -f "$1" ] && awk -F': ' '/User time|System time/ {s += $2} /Elapsed/ {w = $2}
  END {printf "%.1f CPU s (user + sys), wall %s", s, w}' "$1" || echo "CPU time not measured"; }

t0=$(date +%s)
# shellcheck disable=SC2086
timed "$OUT/staged.time" "$GESOPT" optimise configs/quick.yaml --out "$OUT/staged" --jobs "$JOBS" $(resume "$OUT/staged") \
  $COMMON --set design.screen_designs="$SCREEN" --set design.search_designs="$SEARCH" \
  --set design.confirm_count="$CONFIRM" >"$OUT/staged.txt" 2>"$OUT/staged.err"
t1=$(date +%s)
# shellcheck disable=SC2086
timed "$OUT/brute.time" "$GESOPT" optimise configs/quick.yaml --out "$OUT/brute" --jobs "$JOBS" $(resume "$OUT/brute") \
  $COMMON --set design.screen_sample=grid --set design.grid_levels_n=5 \
  --set design.grid_levels=7 --set design.search_designs=0 \
  --set design.confirm_count="$LEADERS" >"$OUT/brute.txt" 2>"$OUT/brute.err"
t2=$(date +%s)
echo "== staged ($((t1 - t0)) s wall, $JOBS jobs; $(cpu "$OUT/staged.time"))"; cat "$OUT/staged.txt"
echo "== brute force ($((t2 - t1)) s wall, $JOBS jobs; $(cpu "$OUT/brute.time"))"; cat "$OUT/brute.txt"
python3 - "$OUT" "$TOL_DB" "$((t1 - t0))" "$((t2 - t1))" <<'PY'
import json, sys
out, tol, ts, tb = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4]
s = json.load(open(out + "/staged/best.json"))
b = json.load(open(out + "/brute/best.json"))
ds, db = s["design"], b["design"]
fs, fb = s["objective_dB"], b["objective_dB"]
ok = fs - fb <= tol
print("accept_quick: %s: staged n %d H %.4f mm: %.3f dB (%s s); brute force best n %d H %.4f mm: "
      "%.3f dB (%s s); difference %+.3f dB (tolerance %.2f dB); both at %s"
      % ("PASS" if ok else "FAIL", ds["arc_count"], ds["beam_thickness_mm"], fs, ts,
         db["arc_count"], db["beam_thickness_mm"], fb, tb, fs - fb, tol, s.get("fidelity")))
sys.exit(0 if ok else 1)
PY
