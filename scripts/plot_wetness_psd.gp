# Power spectra of the wetness sensor for several water heights at 80 km/h in 4th gear, with
# the classifier's band and the membrane resonance f_ref (the study's Fig. 3, bottom left).
# Variables: files (space separated PSD.csv), labels (space separated), outfile, band_lo,
# band_hi, f_ref, mount. Written by scripts/wetness.sh.
set terminal pngcairo size 1000,600 enhanced font ",11"
set output outfile
set datafile separator ","
set title sprintf("Wetness sensor (%s) power spectra, 80 km/h, 4th gear", mount) noenhanced
set xlabel "f [kHz]"
set ylabel "PSD [dB re 1 V^2/Hz]"
set grid
set key outside right top title "water height"
set xrange [0:25]
set object 1 rect from band_lo/1000., graph 0 to band_hi/1000., graph 1 fc rgb "#e8e8e8" \
    fs solid 1.0 noborder behind
set arrow 1 from f_ref/1000., graph 0 to f_ref/1000., graph 1 nohead dt 2 lc rgb "black"
set label 1 "f_{ref}" at f_ref/1000., graph 0.96 offset 0.5,0
set label 2 "band" at band_lo/1000., graph 0.04 offset 0.5,0
plot for [i=1:words(files)] word(files, i) skip 1 using ($1/1000.):(10*log10($2)) \
       with lines lw 2 lc i title word(labels, i)." mm"
