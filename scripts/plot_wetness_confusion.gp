# Confusion matrix of the wetness classifier on the held-out suite, row-normalised (share of
# each true class), counts printed. Variables: datafile (rows "pred true share count", made by
# scripts/wetness.sh from the confusion.csv of `motomu wetness evaluate`), outfile, title_text.
set terminal pngcairo size 700,560 enhanced font ",11"
set output outfile
set title title_text noenhanced
set xlabel "predicted"
set ylabel "true"
set xrange [-0.5:4.5]
set yrange [3.5:-0.5]
set xtics ("dry" 0, "damp" 1, "wet" 2, "ponding" 3, "unknown" 4)
set ytics ("dry" 0, "damp" 1, "wet" 2, "ponding" 3)
set cbrange [0:1]
set cblabel "share of the true class"
set palette defined (0 "white", 1 "#6baed6", 2 "#08306b")
unset key
plot datafile using 1:2:3 with image, \
     datafile using 1:2:(sprintf("%d", $4)):($3 > 0.6 ? 0xffffff : 0) with labels tc rgb variable
