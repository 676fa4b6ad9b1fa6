# Estimated vs true friction potential of every estimator in the reference run, with the
# traction coefficients |mu_1|, |mu_2| and the excitation (the paper's Fig. 2, bottom); below,
# the slip stiffness panel: the estimated scales k_1, k_2 of the estimators that estimate them
# (trace columns 11, 12) against the plant tyres' LKX (column 15).
# Variables: tracedir, outfile, names (space separated), excitation, band, kpanel (1: draw
# the stiffness panel, 0: no estimator estimates k, the mu panel alone; default 1). Written
# by `motomu run`.
if (!exists("kpanel")) kpanel = 1
if (!exists("scriptdir")) scriptdir = "scripts"
width = 1200; height = (kpanel ? 850 : 600)
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set multiplot
set lmargin at screen 0.07
set rmargin at screen 0.80
set origin 0,(kpanel ? 0.32 : 0.0)
set size 1,(kpanel ? 0.68 : 1.0)
if (!kpanel) set xlabel "t [s]"
set datafile separator ","
set title sprintf("Friction potential estimates, reference run (excitation %.2f)", excitation)
set ylabel "μ [-]"
set grid
set key outside right top
set yrange [0:*]
first = tracedir."/".word(names, 1).".csv"
plot first using 1:($2*(1-band)):($2*(1+band)) with filledcurves fc rgb "#e4e4e4" \
       title sprintf("±%.0f %% band", 100*band), \
     first using 1:(abs($5)) with lines lc rgb "#b0b0b0" dt 2 title "|μ_1|", \
     first using 1:(abs($6)) with lines lc rgb "#707070" dt 2 title "|μ_2|", \
     first using 1:($10*$2) with lines lc rgb "#404040" dt 4 title "excitation x μ_{max}", \
     first using 1:2 with lines lc rgb "black" lw 2 title "true μ_{max}", \
     for [i=1:words(names)] tracedir."/".word(names, i).".csv" using 1:3 with lines lw 2 \
       lc i+1 title word(names, i)
if (!kpanel) { unset multiplot; exit }
set origin 0,0
set size 1,0.32
unset title
set xlabel "t [s]"
set ylabel "k, LKX [-]"
set xrange [GPVAL_X_MIN:GPVAL_X_MAX]
set yrange [0.4:1.7]
plot first using 1:15 with lines lc rgb "black" lw 2 title "plant LKX", \
     for [i=1:words(names)] tracedir."/".word(names, i).".csv" using 1:11 with lines lw 2 \
       lc i+1 title word(names, i)." k_1", \
     for [i=1:words(names)] tracedir."/".word(names, i).".csv" using 1:12 with lines lw 1 \
       dt 2 lc i+1 notitle
unset multiplot
