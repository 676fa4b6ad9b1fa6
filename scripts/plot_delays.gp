# Adaption delay per friction step and estimator (median over seeds, the error bar from the
# smallest to the largest delay of the converged seeds; missing bar = no seed converged) --
# the paper's Fig. 2, top right -- with the information delay (median over seeds,
# docs/information.md) as a black marker per step (none: no marker). Variables: datafile,
# outfile, nest. Estimator k has the columns 3k-1 (median), 3k (min), 3k+1 (max) and colour
# k+1 in every motomu figure; column 3 nest+2 is the information delay, column 3 nest+3 the
# information delay with the tyre unknown (an open marker). info, info_tyre: 1 when that column has a value (default 1); an empty one is not
# drawn.
if (!exists("info")) info = 1
if (!exists("info_tyre")) info_tyre = 1
if (!exists("scriptdir")) scriptdir = "scripts"
width = 1000; height = 550
load scriptdir."/figure_terminal.gp"  # format: png | svg | pdf
set output outfile
set datafile missing "?"
set title "Adaption delay per friction step (median over seeds; bars: min to max)"
set ylabel "adaption delay [s]"
set xlabel "step (t: λ_{μx} before -> after)"
set style data histograms
set style histogram errorbars gap 1 lw 1
set style fill solid 0.8 border -1
set boxwidth 0.9
set grid ytics
set yrange [0:*]
set xtics rotate by -30
set key outside right top autotitle columnhead
# The plot command is assembled: gnuplot 5.4 still reads the file of an empty `for [k=1:0]`
# clause and warns.
cmd = "plot for [k=1:nest] datafile using 3*k-1:3*k:3*k+1:xtic(1) lc k+1 title columnhead(3*k-1)"
if (info) cmd = cmd . ", datafile using ($0):(column(3*nest+2)) with points pt 9 ps 2 " . \
                      "lc rgb 'black' title 'information delay'"
if (info_tyre) cmd = cmd . ", datafile using ($0):(column(3*nest+3)) with points pt 8 ps 2 " . \
                           "lc rgb 'black' title 'information delay, tyre unknown'"
eval cmd
