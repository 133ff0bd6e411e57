# Levels, set point and valve commands of a scenario trace (anfis simulate -o).
# gnuplot -e "trace='out/x.csv'; png='out/x.png'" scripts/plot-trace.gp
set datafile separator ","
set terminal pngcairo size 1100,800 font ",10"
set output png
set key top right box opaque
set multiplot layout 2,1 title "anfis simulate: ".trace
set ylabel "level [cm]"
set yrange [0:62]
set grid
plot trace using "t_s":"h1_true_cm" with lines lw 2 title "h1", \
     "" using "t_s":"h2_true_cm" with lines lw 2 title "h2", \
     "" using "t_s":"h3_true_cm" with lines lw 2 title "h3", \
     "" using "t_s":"r_h3_cm" with lines dt 2 lc "black" title "h3 set point"
set ylabel "command / position [%]"
set xlabel "time [s]"
set yrange [-2:108]
plot trace using "t_s":"u1_cmd_pct" with steps lw 2 title "u1 command", \
     "" using "t_s":"u2_cmd_pct" with steps lw 2 title "u2 command", \
     "" using "t_s":"cv1_pos_pct" with steps lw 2 dt 2 lc "red" title "CV1 position", \
     "" using "t_s":(100*(1-column("pump1_on"))) with steps lw 1 lc "gray" title "P1 off (interlock)"
unset multiplot
