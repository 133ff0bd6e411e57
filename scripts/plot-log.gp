# Inputs and measured levels of a rig log (anfis excite, or a real rig's CSV).
# gnuplot -e "log='data/x.csv'; png='out/x.png'" scripts/plot-log.gp
set datafile separator ","
set terminal pngcairo size 1100,800 font ",10"
set output png
set key top right box opaque
set grid
set multiplot layout 2,1 title "rig log: ".log
set ylabel "measured level [cm]"
set yrange [0:62]
plot log using "t_s":"h1_cm" with lines title "h1", \
     "" using "t_s":"h2_cm" with lines title "h2", \
     "" using "t_s":"h3_cm" with lines title "h3"
set ylabel "command [%]"
set xlabel "time [s]"
set yrange [-2:102]
plot log using "t_s":"u1_pct" with steps lw 2 title "u1", \
     "" using "t_s":"u2_pct" with steps title "u2"
unset multiplot
