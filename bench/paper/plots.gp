# Figures of the paper's experiment from the files paper_experiment writes.
#   gnuplot -e "dir='DIR'; robots='EC240B F200i ...'; variant='flange'" bench/paper/plots.gp
# For each robot: SR and IC against sigma for the five methods (Figs. 4 and 5 are IA20 and
# K443L); and IC/SR at the best sigma per robot and method, ours beside the paper's (Fig. 6).
set terminal pngcairo size 1100,420 font ",10"
set datafile missing "NaN"
set key outside right
set grid
methods = "JT JP N-CCD F-CCD P-CCD"
do for [robot in robots] {
  file = sprintf("%s/curves_%s.dat", dir, system(sprintf("echo '%s' | tr '-' '_'", robot)))
  set output sprintf("%s/sr_ic_%s.png", dir, system(sprintf("echo '%s' | tr '-' '_'", robot)))
  set multiplot layout 1,2 title sprintf("%s (end effector at the %s): success rate and iterations against sigma", robot, variant)
  set xlabel "sigma"
  set ylabel "SR (%)"
  set yrange [0:100]
  plot for [m=1:5] file using 1:(column(2*m)) with linespoints pt 7 ps 0.5 title word(methods, m)
  set ylabel "IC (mean iterations of the successes)"
  set yrange [0:*]
  plot for [m=1:5] file using 1:(column(2*m+1)) with linespoints pt 7 ps 0.5 title word(methods, m)
  unset multiplot
}
set output sprintf("%s/ic_over_sr.png", dir)
set terminal pngcairo size 1200,480 font ",10"
set title sprintf("IC/SR at the best sigma per robot and method (solid: ours, end effector at the %s; hatched: the paper, Table III)", variant)
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set ylabel "IC/SR (iterations per solution)"
set yrange [0:*]
set xtics rotate by -30
unset xlabel
r = sprintf("%s/ratios.dat", dir)
plot r using 2:xtic(1) lc 1 fs solid 0.8 title "JT ours", \
     r using 7 lc 1 fs pattern 4 title "JT paper", \
     r using 3 lc 2 fs solid 0.8 title "JP ours", \
     r using 8 lc 2 fs pattern 4 title "JP paper", \
     r using 4 lc 3 fs solid 0.8 title "N-CCD ours", \
     r using 9 lc 3 fs pattern 4 title "N-CCD paper", \
     r using 5 lc 4 fs solid 0.8 title "F-CCD ours", \
     r using 10 lc 4 fs pattern 4 title "F-CCD paper", \
     r using 6 lc 5 fs solid 0.8 title "P-CCD ours", \
     r using 11 lc 5 fs pattern 4 title "P-CCD paper"
