# mu-kappa curves of both tyres at each road scaling lambda_mux (the paper's Fig. 1).
# Variables (gnuplot -e): datafile, outfile, ncurves. Written by `motomu run`.
if (!exists("scriptdir")) scriptdir = "scripts"
width = 900; height = 600
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set title "Tyre characteristics: μ = F_x / F_z"
set xlabel "longitudinal slip κ [-]"
set ylabel "μ = F_x / F_z [-]"
set grid
set key outside right top
set key autotitle columnhead
set xzeroaxis
# Columns alternate front/rear per lambda_mux: colour by lambda, dash by tyre.
plot for [i=2:ncurves+1] datafile using 1:i with lines lw 2 \
     lc (i-2)/2+1 dt 1+(i-2)%2
