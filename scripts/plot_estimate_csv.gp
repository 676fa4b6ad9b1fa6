# The friction potential estimate of `motomu estimate --out EST.csv` over time: mu_max with its
# +-2 sigma band, and the samples whose status is not `ok` (hold, gated, missing, timeout,
# failed) marked below the curve. No truth is needed (a recorded ride has none).
#   gnuplot -e "estimates='EST.csv'; out='EST.png'" scripts/plot_estimate_csv.gp
# Optional: title='...'.
if (!exists("estimates")) estimates = "est.csv"
if (!exists("out")) out = "est.png"
if (!exists("title")) title = estimates
set terminal pngcairo size 1200,500 enhanced font ",11"
set output out
set datafile separator ","
set datafile missing "nan"
set title title noenhanced
set xlabel "t [s]"
set ylabel "{/Symbol m}_{max} [-]"
set grid
set key outside right top
set yrange [0:*]
# Column 7 is the status word; a sample that is not `ok` is drawn as a mark at mu_max = 0.02.
notok(col) = (strcol(col) eq "ok") ? NaN : 0.02
plot estimates using 1:($2 - 2*$3):($2 + 2*$3) skip 1 with filledcurves fc rgb "#d8d8f0" \
       title "±2{/Symbol s}", \
     estimates using 1:2 skip 1 with lines lw 2 lc rgb "#2040a0" title "estimate", \
     estimates using 1:(notok(7)) skip 1 with points pt 7 ps 0.3 lc rgb "#a0a0a0" \
       title "status not ok"
