# spectrum_rigid: written by gesopt report; run `gnuplot spectrum_rigid.gp` in this folder
set terminal svg size 800,400 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'spectrum_rigid.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'frequency (Hz)'
set ylabel 'amplitude (dB re 9.81e-3 m/s^2)'
set xrange [0:9405.913907]
set yrange [20:80]
set arrow from 1447.063678, graph 0 to 1447.063678, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '1 f_vc' at 1447.063678, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 2894.127356, graph 0 to 2894.127356, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '2 f_vc' at 2894.127356, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 4341.191034, graph 0 to 4341.191034, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '3 f_vc' at 4341.191034, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 5788.254712, graph 0 to 5788.254712, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '4 f_vc' at 5788.254712, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 7235.31839, graph 0 to 7235.31839, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '5 f_vc' at 7235.31839, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 8682.382068, graph 0 to 8682.382068, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '6 f_vc' at 8682.382068, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
plot 'spectrum_rigid.dat' using 1:2 with lines lc rgb '#2a6fb0' title 'rigid'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'spectrum_rigid.png'
  replot
  set output
}
