# Converged fraction of all friction steps (all seeds) against the excitation intensity.
# Variables: datafile, outfile, nest, required. Estimator k (column k+1) has line colour k+1
# in every motomu figure.
set terminal pngcairo size 900,550 enhanced font ",11"
set output outfile
set datafile missing "?"
set title "Convergence against excitation intensity"
set xlabel "excitation intensity e (sweep value: target |{/Symbol m}_i| / {/Symbol m}_{max} at the end of each ramp) [-]"
set ylabel "converged fraction of steps [-]"
set grid
set yrange [0:1.05]
set key outside right top autotitle columnhead
plot for [i=2:nest+1] datafile using 1:i with linespoints lw 2 lc i pt i+4 dt i-1, \
     required with lines lc rgb "black" dt 2 title sprintf("%.0f %% (threshold rule)", 100*required)
