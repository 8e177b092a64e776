# floqtrack — EN 15461 decay rates of the variants of a two-rail compare study, overlaid.
# Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/compare'; term='png'; outfile='out/compare/comparison_decay.png'" plots/comparison_decay_two_rail.gp
#
# comparison_decay.csv: variant,f_hz,rail0_db_per_m,in_phase_db_per_m,out_of_phase_db_per_m
# (one-third octave bands, along rail 0). One colour per variant: the in-phase wheelset solid,
# a load on rail 0 dashed, the out-of-phase wheelset dotted.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/comparison_decay." . term
if (!exists("title")) title = ""
data = dir . "/comparison_decay.csv"

if (term eq "png") {
    set terminal pngcairo size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders
set table $V
plot data using (strcol("variant")) with table
unset table
variants = ""
do for [i=1:|$V|] {
    v = word($V[i], 1)
    if (strstrt(" " . variants . " ", " " . v . " ") == 0) { variants = variants . " " . v }
}
nv = words(variants)
array C[8] = ["#0060ad", "#dd181f", "#009e73", "#e69f00", "#56b4e9", "#cc79a7", "#000000", "#999999"]
array COL[3] = ["in_phase_db_per_m", "rail0_db_per_m", "out_of_phase_db_per_m"]
array NAME[3] = ["in-phase wheelset", "a load on rail 0", "out-of-phase wheelset"]
array DT[3] = [1, 2, 3]
set title title noenhanced
set logscale xy
set format x "10^{%T}"
set grid xtics mxtics ytics mytics lc rgb "#dddddd"
set xlabel "frequency f (Hz), one-third octave bands"
set ylabel "decay rate (dB/m)"
set key bottom left noenhanced font ",12" opaque
stats data using "f_hz" name "F" nooutput
set xrange [F_min / 1.12:F_max * 1.12]
# the variants by colour, the loads by dash pattern (a legend entry each)
plot for [i=1:nv] data using "f_hz":(strcol("variant") eq word(variants, i) ? \
         column(COL[1]) : NaN) with linespoints lw 2 pt 7 ps 0.8 dt DT[1] \
         lc rgb C[(i - 1) % 8 + 1] title sprintf("%s: %s", word(variants, i), NAME[1]), \
     for [k=2:3] for [i=1:nv] data using "f_hz":(strcol("variant") eq word(variants, i) ? \
         column(COL[k]) : NaN) with linespoints lw 2 pt 7 ps 0.8 dt DT[k] \
         lc rgb C[(i - 1) % 8 + 1] notitle, \
     for [k=2:3] keyentry with lines lw 2 dt DT[k] lc rgb "#404040" title NAME[k]
