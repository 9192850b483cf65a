# Cumulative distribution of the resolution time (dexplan bench)
set terminal svg size 720,460 dynamic font 'Helvetica,12' background rgb 'white'
set output 'pencil_times.svg'
set title 'pencil: fraction of the runs solved within a time' noenhanced
set xlabel 'resolution time (s, log scale)'
set ylabel 'fraction of runs solved'
set logscale x
set yrange [0:1.02]
set grid
set key bottom right noenhanced
plot 'pencil_times.dat' index 0 using 1:2 with steps lw 2 title 'dmp (200/200 solved)'
