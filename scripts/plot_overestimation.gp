# Over-estimation time after each downward friction step and estimator (median over seeds):
# the time with mu_hat > (1 + band) mu_max, when a rider or a controller could ask for grip that
# is not there. Variables: datafile, outfile, nest, band. Estimator k (column k+1) has colour
# k+1 in every motomu figure.
if (!exists("scriptdir")) scriptdir = "scripts"
width = 1000; height = 550
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set datafile missing "?"
set title sprintf("Over-estimation time after downward steps (μ^ > %.0f %% of μ_{max}; median over seeds)", 100.0 * (1.0 + band))
set ylabel "over-estimation time [s]"
set xlabel "step (t: λ_{μx} before -> after)"
set style data histograms
set style histogram clustered gap 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set grid ytics
set yrange [0:*]
set xtics rotate by -30
set key outside right top autotitle columnhead
plot for [i=2:nest+1] datafile using i:xtic(1) lc i
