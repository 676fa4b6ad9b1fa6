# `motomu compare`'s figure from DIR/estimates.csv: the friction potential estimate of every
# estimator with its ±sigma band (and the log's true mu_max when it has one), below it the
# context: the utilisation |a_x|/g, the drive and brake torques T1, T2 and, when the log has
# road-condition columns, the wetness class.
# Variables: datafile, outfile, names (the estimators' column names, space separated),
# truth (1: the CSV has mu_max), wet (1: it has wet_class), stride (plot every stride-th row;
# default 1). Written by `motomu compare`.
if (!exists("stride")) stride = 1
if (!exists("truth")) truth = 0
if (!exists("wet")) wet = 0
if (!exists("scriptdir")) scriptdir = "scripts"
width = 1200; height = (wet ? 1000 : 900)
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set datafile separator ","
set grid
set key outside right top noenhanced
set lmargin at screen 0.08
set rmargin at screen 0.80
hat(i) = "mu_hat_".word(names, i)
sig(i) = "mu_sigma_".word(names, i)
# Panel heights (fractions of the page, top to bottom).
h_mu = wet ? 0.46 : 0.52
h_util = wet ? 0.16 : 0.20
h_torque = wet ? 0.20 : 0.28
h_wet = wet ? 0.18 : 0.0
set multiplot
set origin 0, 1 - h_mu
set size 1, h_mu
set title "Friction potential estimates (±σ bands)" enhanced
set ylabel "μ_{max} [-]" enhanced
set format x ""
set yrange [0:*]
set autoscale xfix
set style fill transparent solid 0.18 noborder
if (truth) {
  plot for [i=1:words(names)] datafile every stride using "t":(column(hat(i)) - column(sig(i))):(column(hat(i)) + column(sig(i))) \
         with filledcurves lc i+1 notitle, \
       for [i=1:words(names)] datafile every stride using "t":hat(i) with lines lw 2 lc i+1 \
         title word(names, i), \
       datafile every stride using "t":"mu_max" with lines lw 2 lc rgb "black" dt 2 \
         title "true mu_max"
} else {
  plot for [i=1:words(names)] datafile every stride using "t":(column(hat(i)) - column(sig(i))):(column(hat(i)) + column(sig(i))) \
         with filledcurves lc i+1 notitle, \
       for [i=1:words(names)] datafile every stride using "t":hat(i) with lines lw 2 lc i+1 \
         title word(names, i)
}
set xrange [GPVAL_X_MIN:GPVAL_X_MAX]
unset title
set origin 0, 1 - h_mu - h_util
set size 1, h_util
set ylabel "|a_x|/g [-]" enhanced
set yrange [0:*]
set ytics 0.25
plot datafile every stride using "t":"utilisation" with lines lc rgb "#606060" \
       title "utilisation |a_x|/g"
set origin 0, 1 - h_mu - h_util - h_torque
set size 1, h_torque
set ylabel "torque [N m]"
set yrange [*:*]
set ytics autofreq
if (!wet) { set format x "%g"; set xlabel "t [s]" }
plot datafile every stride using "t":"T1" with lines lc rgb "#a03020" title "T1 (front)", \
     datafile every stride using "t":"T2" with lines lc rgb "#2060a0" title "T2 (rear)"
if (wet) {
  set origin 0, 0
  set size 1, h_wet
  set ylabel "wetness class"
  set yrange [-1.5:3.5]
  set ytics ("none" -1, "dry" 0, "damp" 1, "wet" 2, "ponding" 3)
  set format x "%g"
  set xlabel "t [s]"
  plot datafile every stride using "t":"wet_class" with steps lw 2 lc rgb "#2080c0" \
         title "road class (log)"
}
unset multiplot
