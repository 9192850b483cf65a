# Cost of the best plan found so far against time: median and 25-75 % band over each experiment's solved runs (dexplan bench)
set terminal svg size 720,460 dynamic font 'Helvetica,12' background rgb 'white'
set output 'sphere_cost.svg'
set title 'sphere: cost of the best plan found so far' noenhanced
set xlabel 'time since the query started (s)'
set ylabel 'plan cost (regrasps x regrasp weight + path length)'
set xrange [0:*]
set yrange [0:*]
set offsets 0, 0, graph 0.05, 0
set grid
set key bottom left noenhanced
set style fill transparent solid 0.2 noborder
plot 'sphere_cost.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, \
     'sphere_cost.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'dmp (50 solved)'
