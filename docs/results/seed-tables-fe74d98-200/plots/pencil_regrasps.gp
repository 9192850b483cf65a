# Regrasps of every solved run's plan (dexplan bench)
set terminal svg size 720,460 dynamic font 'Helvetica,12' background rgb 'white'
set output 'pencil_regrasps.svg'
set title 'pencil: regrasps per run' noenhanced
set xlabel 'run'
set ylabel 'regrasps of the plan'
set yrange [0:*]
set grid
set key top right noenhanced
plot 'pencil_regrasps.dat' index 0 using 1:2 with points pt 7 ps 0.6 title 'dmp'
