# history: written by gesopt report; run `gnuplot history.gp` in this folder
set terminal svg size 1060,420 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'history.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'evaluation'
set ylabel 'objective (dB)'
set datafile missing 'nan'
set key outside below center horizontal
set autoscale xfix
set offsets graph 0.01, graph 0.02, 0, 0
plot 'history.dat' using 1:2 with points pt 6 ps 0.8 lc rgb '#7f8c8d' title 'screening (lower fidelity)', '' using 1:3 with points pt 8 ps 0.9 lc rgb '#d35400' title 'search (lower fidelity)', '' using 1:4 with points pt 5 ps 1.0 lc rgb '#2a6fb0' title 'confirmed', '' using 1:5 with points pt 13 ps 1.3 lc rgb '#111111' title "seed's design (reference)", '' using 1:6 with steps lw 2 lc rgb '#2a6fb0' title 'best confirmed so far'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'history.png'
  replot
  set output
}
