# floqtrack — point receptances of the variants of a two-rail compare study, overlaid.
# Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/compare'; term='png'; outfile='out/compare/comparison_receptance.png'" plots/comparison_receptance_two_rail.gp
#
# comparison_receptance.csv: variant,f_hz,load,load_x_m,response_rail,abs_m_per_n (each load's
# point receptance on the loaded rail, on both rails for a wheelset; load_x_m from the first
# rail seat of rail 0). One colour per variant, one dash pattern per load and rail.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/comparison_receptance." . term
if (!exists("title")) title = ""
data = dir . "/comparison_receptance.csv"

if (term eq "png") {
    set terminal pngcairo size 1400,800 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1400,800 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders

# the variants and the loads ("kind@x"), in order of appearance
set table $V
plot data using (strcol("variant")):(sprintf("%s@%.15g@%d", strcol("load"), \
    column("load_x_m"), int(column("response_rail")))) with table
unset table
variants = ""
loads = ""
do for [i=1:|$V|] {
    v = word($V[i], 1)
    l = word($V[i], 2)
    if (strstrt(" " . variants . " ", " " . v . " ") == 0) { variants = variants . " " . v }
    if (strstrt(" " . loads . " ", " " . l . " ") == 0) { loads = loads . " " . l }
}
nv = words(variants)
nl = words(loads)
# "kind@x@rail": its parts
at1(j) = strstrt(word(loads, j), "@")
rest(j) = word(loads, j)[at1(j) + 1:]
kind(j) = word(loads, j)[1:at1(j) - 1]
xload(j) = real(rest(j)[1:strstrt(rest(j), "@") - 1])
rail(j) = int(rest(j)[strstrt(rest(j), "@") + 1:])
this(i, j) = strcol("variant") eq word(variants, i) && strcol("load") eq kind(j) && \
             abs(column("load_x_m") - xload(j)) < 1e-12 && int(column("response_rail")) == rail(j)
array C[8] = ["#0060ad", "#dd181f", "#009e73", "#e69f00", "#56b4e9", "#cc79a7", "#000000", "#999999"]

stats data using "f_hz" name "F" nooutput
set xrange [F_min:F_max]
set title title noenhanced
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|point receptance| (m/N)"
# a few curves: the legend inside; many (loads along a period): outside, thinner lines
if (nv * nl <= 8) {
    set key bottom left noenhanced font ",12" opaque
    lw = 2
} else {
    set key outside right top noenhanced font ",10" samplen 3 spacing 0.9
    lw = 1.3
}
plot for [j=1:nl] for [i=1:nv] data using "f_hz":(this(i, j) ? column("abs_m_per_n") : NaN) \
         with lines lw lw dt j lc rgb C[(i - 1) % 8 + 1] \
         title sprintf("%s: %s at %.4g m, rail %d", word(variants, i), kind(j), xload(j), rail(j))
