#!/usr/bin/env bash
# level against the slice count (24 or 16 measured revolutions, standard
# error from 4-revolution blocks), both supports: level_vs_slices.svg
set -euo pipefail
cd "$(dirname "$0")"
python3 - <<'P'
import json
rows = json.load(open("long/convergence_long_both.json")) + json.load(open("long/convergence_long_both_fine.json"))
with open("level_vs_slices.dat", "w") as f:
    f.write("# slices level_rigid se_rigid level_ges se_ges\n")
    d = {}
    for r in rows:
        v = r["variant"]
        if v.startswith("slices ") and "rtol" not in v:
            d.setdefault(int(v.split()[1]), {})[r["support"]] = (r["level_dB"], r["se_level_dB"])
    for n in sorted(d):
        f.write("%d %.3f %.3f %.3f %.3f\n" % (n, *d[n]["rigid"], *d[n]["ges"]))
P
gnuplot <<'G'
set terminal svg size 760,440 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'level_vs_slices.svg'
set grid lc rgb '#dddddd'
set logscale x 2
set xrange [5:72]
set yrange [72:84]
set xtics (6,10,16,24,32,48,64)
set xlabel 'slices per roller contact N_s (logarithmic crown, 5 um drop)'
set ylabel 'inner ring acceleration level (dB)'
set key at graph 0.98, graph 0.78 right
plot 'level_vs_slices.dat' u 1:2:3 w yerrorlines lw 2 pt 7 lc rgb 'black' t 'rigid (BRS)', \
     '' u 1:4:5 w yerrorlines lw 2 pt 5 lc rgb '#009e73' t 'GES n = 24 (BES)', \
     78.45 w l dt 2 lc rgb 'black' t 'rigid, straight roller (N = 6 and 24 agree)', \
     82.63 w l dt 2 lc rgb '#009e73' t 'GES, straight roller (N = 6 and 24 agree)'
G
