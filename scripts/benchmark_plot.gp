# Scaling plot of scripts/benchmark.sh: time and peak memory per input
# triangle against the input size, per arithmetic and depth.
#   gnuplot -e "datafile='scaling.dat'; outfile='scaling.png'" scripts/benchmark_plot.gp
# scaling.dat (benchmarks/benchmark_report.py): blocks fast d2, d4, d6, then
# filtered d2, d4, d6; columns input_triangles, us_per_tri, bytes_per_tri.
if (!exists("datafile")) datafile = 'benchmarks/results/scaling.dat'
if (!exists("outfile")) outfile = 'benchmarks/results/scaling.png'
set terminal pngcairo size 1200,520 font ",10"
set output outfile
set multiplot layout 1,2 title "tetratree remesh: midpoint-subdivided mesh, one thread, coordinates off"
set logscale x
set grid
set key top left
set xlabel "input triangles"
set format x "10^{%L}"
set ylabel "µs per input triangle (in-process)"
set yrange [0:*]
plot datafile index 0 using 1:2 with linespoints lc 1 dt 2 pt 6 title "fast d2", \
     ''       index 1 using 1:2 with linespoints lc 2 dt 2 pt 6 title "fast d4", \
     ''       index 2 using 1:2 with linespoints lc 3 dt 2 pt 6 title "fast d6", \
     ''       index 3 using 1:2 with linespoints lc 1 dt 1 pt 7 title "filtered d2", \
     ''       index 4 using 1:2 with linespoints lc 2 dt 1 pt 7 title "filtered d4", \
     ''       index 5 using 1:2 with linespoints lc 3 dt 1 pt 7 title "filtered d6"
set ylabel "peak memory bytes per input triangle"
plot datafile index 0 using 1:3 with linespoints lc 1 dt 2 pt 6 title "fast d2", \
     ''       index 1 using 1:3 with linespoints lc 2 dt 2 pt 6 title "fast d4", \
     ''       index 2 using 1:3 with linespoints lc 3 dt 2 pt 6 title "fast d6", \
     ''       index 3 using 1:3 with linespoints lc 1 dt 1 pt 7 title "filtered d2", \
     ''       index 4 using 1:3 with linespoints lc 2 dt 1 pt 7 title "filtered d4", \
     ''       index 5 using 1:3 with linespoints lc 3 dt 1 pt 7 title "filtered d6"
unset multiplot
