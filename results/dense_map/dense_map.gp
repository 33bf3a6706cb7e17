# dense map of the envelope objective (screening fidelity); x: chosen design
set terminal svg size 1100,460 dynamic enhanced font "sans,11"
set output "results/dense_map/dense_map.svg"
set multiplot layout 1,1
set palette rgbformulae 33,13,10
set cblabel "energy-mean level, dB"
set title "n x H (H' 0.9710 mm, alpha 2.4900 deg)"
set xlabel "arc count n"; set ylabel "H, mm"
plot "results/dense_map/dense_map_nH.dat" u 1:2:3 w p pt 5 ps 2.2 palette notitle, \
     "-" u 1:2 w p pt 2 ps 3 lw 3 lc rgb "black" title "chosen"
31 0.3960
e
unset multiplot
