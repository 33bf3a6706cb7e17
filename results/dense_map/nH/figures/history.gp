# history: written by gesopt report; run `gnuplot history.gp` in this folder
set terminal svg size 760,400 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'history.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'evaluation'
set ylabel 'objective (dB)'
set datafile missing 'nan'
plot 'history.dat' using 1:2 with points pt 7 ps 0.6 lc rgb '#9aa7b5' title 'screening / search (lower fidelity)', '' using 1:3 with points pt 5 ps 0.9 lc rgb '#2a6fb0' title 'confirmed', '' using 1:4 with steps lw 2 lc rgb '#2a6fb0' title 'best confirmed so far'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'history.png'
  replot
  set output
}
