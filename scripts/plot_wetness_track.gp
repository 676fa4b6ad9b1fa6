# Band power and class of the wetness classifier over a track with wet segments, with the true
# water height. Variables: wetfile (WET.csv), truthfile (TRUTH.csv), outfile, title_text.
# Written by scripts/wetness.sh.
set terminal pngcairo size 1200,600 enhanced font ",11"
set output outfile
set datafile separator ","
set title title_text noenhanced
set xlabel "t [s]"
set ylabel "band power [dB re 1 V^2]"
set y2label "water height [mm]"
set y2range [0:*]
set y2tics
set ytics nomirror
set grid
set key outside right top
cls(s) = (s eq "dry") ? 0 : (s eq "damp") ? 1 : (s eq "wet") ? 2 : (s eq "ponding") ? 3 : -1
plot truthfile skip 1 using 1:2 axes x1y2 with steps lw 2 lc rgb "#1f77b4" title "true water height", \
     wetfile skip 1 using 1:4 axes x1y2 with lines lw 1 lc rgb "#ff7f0e" title "estimated water height", \
     wetfile skip 1 using 1:2 with lines lw 1 lc rgb "black" title "band power"
