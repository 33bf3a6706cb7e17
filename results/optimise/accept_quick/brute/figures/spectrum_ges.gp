# spectrum_ges: written by gesopt report; run `gnuplot spectrum_ges.gp` in this folder
set terminal svg size 800,400 noenhanced font 'Helvetica,12' background rgb 'white'
set output 'spectrum_ges.svg'
set datafile missing NaN
set grid lc rgb '#dddddd'
set key outside right top
set xlabel 'frequency (Hz)'
set ylabel 'amplitude (dB re 9.81e-3 m/s^2)'
set xrange [0:9458.801157]
set yrange [20:80]
set arrow from 1455.200178, graph 0 to 1455.200178, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '1 f_vc' at 1455.200178, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 2910.400356, graph 0 to 2910.400356, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '2 f_vc' at 2910.400356, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 4365.600534, graph 0 to 4365.600534, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '3 f_vc' at 4365.600534, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 5820.800712, graph 0 to 5820.800712, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '4 f_vc' at 5820.800712, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 7276.00089, graph 0 to 7276.00089, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '5 f_vc' at 7276.00089, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
set arrow from 8731.201068, graph 0 to 8731.201068, graph 1 nohead dt 2 lc rgb '#c0392b'
set label '6 f_vc' at 8731.201068, graph 0.96 left offset 0.3,0 tc rgb '#c0392b' font ',9'
plot 'spectrum_ges.dat' using 1:2 with lines lc rgb '#2a6fb0' title 'ges'
set output
if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {
  set terminal pngcairo size 960,560 noenhanced font 'Helvetica,11' background rgb 'white'
  set output 'spectrum_ges.png'
  replot
  set output
}
