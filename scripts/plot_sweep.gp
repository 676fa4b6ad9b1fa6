# Converged fraction of all friction steps (all seeds) against the excitation intensity, with
# the fraction of the steps that have an information delay (docs/information.md) and the
# information threshold (vertical line; info_threshold < 0: none), and the same with the tyre
# unknown (column nest+3, info_threshold_tyre). Variables: datafile, outfile, nest, required,
# info_threshold, info_threshold_tyre. Estimator k (column k+1) has line colour k+1 in every
# motomu figure; column nest+2 is the information fraction.
if (!exists("scriptdir")) scriptdir = "scripts"
width = 900; height = 550
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set datafile missing "?"
set title "Convergence against excitation intensity"
set xlabel "excitation intensity e (sweep value: target |μ_i| / μ_{max} at the end of each ramp) [-]"
set ylabel "converged fraction of steps [-]"
set grid
set yrange [0:1.05]
set key outside below center autotitle columnhead
if (info_threshold >= 0) {
  set arrow from info_threshold, graph 0 to info_threshold, graph 1 nohead lc rgb "black" dt 3 lw 2
  set label sprintf("information threshold %.2f", info_threshold) at info_threshold, graph 0.05 offset 0.5, 0
}
if (!exists("info_threshold_tyre")) info_threshold_tyre = -1
if (info_threshold_tyre >= 0) {
  set arrow from info_threshold_tyre, graph 0 to info_threshold_tyre, graph 1 nohead lc rgb "gray40" dt 4 lw 2
  set label sprintf("tyre unknown %.2f", info_threshold_tyre) at info_threshold_tyre, graph 0.12 offset 0.5, 0 tc rgb "gray40"
}
plot for [i=2:nest+1] datafile using 1:i with linespoints lw 2 lc i pt i+4 dt i-1, \
     datafile using 1:(column(nest+2)) with linespoints lw 2 lc rgb "black" pt 9 dt 3 \
     title "information (steps with an information delay)", \
     datafile using 1:(column(nest+3)) with linespoints lw 2 lc rgb "gray40" pt 8 dt 4 \
     title "information, tyre unknown", \
     required with lines lc rgb "black" dt 2 title sprintf("%.0f %% (threshold rule)", 100*required)
