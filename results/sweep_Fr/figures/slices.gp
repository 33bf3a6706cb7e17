# slices: written by gesopt report; run `gnuplot slices.gp` in this folder
set terminal svg size 760,400 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'slices.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'axial position x (mm)'
set ylabel 'slice load q_k (N)'
set xrange [-3.8:3.8]
set yrange [0:*]
plot 'slices.dat' using 1:3 with linespoints pt 7 ps 0.7 lw 2 lc rgb '#2a6fb0' title 'GES', 11.50508129 with lines dt 2 lc rgb '#2a6fb0' title 'GES mean', 'slices.dat' using 1:4 with linespoints pt 7 ps 0.7 lw 2 lc rgb '#555555' title 'rigid', 21.56870301 with lines dt 2 lc rgb '#555555' title 'rigid mean'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'slices.png'
  replot
  set output
}
