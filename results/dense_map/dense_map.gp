# dense map of the envelope objective (screening fidelity); x: chosen design
set terminal svg size 1100,460 dynamic enhanced font "sans,11"
set output "/tmp/regen7/dense/dense_map.svg"
set multiplot layout 1,1
set palette rgbformulae 33,13,10
set cblabel "energy-mean level, dB"
set title "n x H (H' 0.9340 mm, alpha 2.4800 deg)"
set xlabel "arc count n"; set ylabel "H, mm"
plot "/tmp/regen7/dense/dense_map_nH.dat" u 1:2:3 w p pt 5 ps 2.2 palette notitle, \
     "-" u 1:2 w p pt 2 ps 3 lw 3 lc rgb "black" title "chosen"
29 0.4360
e
unset multiplot
