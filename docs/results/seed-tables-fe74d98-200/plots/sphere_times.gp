# Cumulative distribution of the resolution time (dexplan bench)
set terminal svg size 720,460 dynamic font 'Helvetica,12' background rgb 'white'
set output 'sphere_times.svg'
set title 'sphere: fraction of the runs solved within a time' noenhanced
set xlabel 'resolution time (s, log scale)'
set ylabel 'fraction of runs solved'
set logscale x
set yrange [0:1.02]
set grid
set key bottom right noenhanced
plot 'sphere_times.dat' index 0 using 1:2 with steps lw 2 title 'classic (200/200 solved)', \
     'sphere_times.dat' index 1 using 1:2 with steps lw 2 title 'dmp (200/200 solved)'
