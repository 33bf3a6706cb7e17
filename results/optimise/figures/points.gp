# points: written by gesopt report; run `gnuplot points.gp` in this folder
set terminal svg size 760,400 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'points.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set yrange [55:*]
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set xtics rotate by -30
set ylabel 'level (dB re 9.81e-3 m/s^2)'
plot 'points.dat' using 2:xtic(1) title 'rigid' lc rgb '#9aa7b5', '' using 3 title 'GES' lc rgb '#2a6fb0'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'points.png'
  replot
  set output
}
