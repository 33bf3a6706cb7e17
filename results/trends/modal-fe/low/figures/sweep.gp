# sweep: written by gesopt report; run `gnuplot sweep.gp` in this folder
set terminal svg size 800,440 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'sweep.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'number n of arc beams (design variable) [ges.arc_count]'
set ylabel 'inner ring acceleration level (dB)'
plot 'sweep.dat' index 0 using 1:2 with linespoints pt 7 ps 0.7 dt 1 title 'ges'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'sweep.png'
  replot
  set output
}
