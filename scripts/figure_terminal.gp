# The terminal of the figures of `motomu run`, `merge` and `compare`: `format` png (default),
# svg or pdf (vector, for papers), at width x height pixels (svg: the same size; pdf: 100 px
# to the inch, the fonts scaled alike). Used by the plot scripts as
#   width = W; height = H; load scriptdir."/figure_terminal.gp"
if (!exists("format")) format = "png"
set encoding utf8  # the scripts write μ, σ, λ, κ as UTF-8 (no Symbol font in SVG viewers)
if (format eq "svg") {
  set terminal svg size width,height enhanced font "Sans,11" background rgb "white"
} else {
  if (format eq "pdf") {
    set terminal pdfcairo size (width/100.0),(height/100.0) enhanced font "Sans,11" \
      linewidth 2
  } else {
    set terminal pngcairo size width,height enhanced font ",11"
  }
}
