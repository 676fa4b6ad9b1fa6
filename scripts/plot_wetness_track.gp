# Band power and class of the wetness classifier over a track with wet segments, with the true
# water height and the true class. Variables: wetfile (WET.csv of `motomu wetness classify`),
# truthfile (TRUTH.csv: t, water height in mm, ...), outfile, title_text. Written by
# scripts/wetness.sh. Top: band power, true and estimated water height; bottom: the class of
# every window (dry 0, damp 1, wet 2, ponding 3; windows without a class are not drawn) and the
# true class of the water height (boundaries 0.01, 0.2, 1.0 mm, docs/wetness.md).
set terminal pngcairo size 1200,760 enhanced font ",11"
set output outfile
set datafile separator ","
cls(s) = (s eq "dry") ? 0 : (s eq "damp") ? 1 : (s eq "wet") ? 2 : (s eq "ponding") ? 3 : NaN
truecls(h) = (h < 0.01) ? 0 : (h < 0.2) ? 1 : (h < 1.0) ? 2 : 3
set multiplot layout 2,1 title title_text noenhanced
set lmargin 12
set rmargin 30
set grid
set key outside right top
set ylabel "band power [dB re 1 V^2]"
set y2label "water height [mm]"
set y2range [0:*]
set y2tics
set ytics nomirror
set format x ""
plot truthfile skip 1 using 1:2 axes x1y2 with steps lw 2 lc rgb "#1f77b4" title "true water height", \
     wetfile skip 1 using 1:4 axes x1y2 with lines lw 1 lc rgb "#ff7f0e" title "estimated water height", \
     wetfile skip 1 using 1:2 with lines lw 1 lc rgb "black" title "band power"
unset y2label
unset y2tics
set ytics mirror
set format x "%g"
set xlabel "t [s]"
set ylabel "class"
set yrange [-0.5:3.5]
set ytics ("dry" 0, "damp" 1, "wet" 2, "ponding" 3)
plot truthfile skip 1 using 1:(truecls($2)) with steps lw 3 lc rgb "#1f77b4" title "true class", \
     wetfile skip 1 using 1:(cls(strcol(3))) with points pt 7 ps 0.3 lc rgb "#d62728" title "estimated class"
unset multiplot
