# floqtrack — point and cross receptance of a two-rail track (docs/theory-two-rail.md).
# Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/two-rail'; term='png'; outfile='out/two-rail/receptance.png'" plots/receptance_two_rail.gp
#
# Variables: dir (folder with receptance.csv), term ('png' or 'svg'), outfile, title (optional).
# receptance.csv: f_hz,load,load_x_m,response_rail,response_offset_m,re_m_per_n,im_m_per_n,
#                 abs_m_per_n,phase_deg (load: rail0, rail1, in-phase or out-of-phase; load_x_m
#                 from the first rail seat of rail 0)
# Top: |alpha| (m/N) against frequency, log-log; bottom: phase (degrees). One colour per load:
# its point receptance (the loaded rail, rail 0 for a wheelset) solid and, for a load on one
# rail, the cross receptance of the other rail under the load dashed.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/receptance." . term
if (!exists("title")) title = ""
data = dir . "/receptance.csv"

if (term eq "png") {
    set terminal pngcairo size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders

# the distinct loads "kind@x", in order of appearance
set table $L
plot data using (sprintf("%s@%.15g", strcol("load"), column("load_x_m"))) with table
unset table
loads = ""
do for [i=1:|$L|] {
    lab = word($L[i], 1)
    if (strstrt(" " . loads . " ", " " . lab . " ") == 0) { loads = loads . " " . lab }
}
nloads = words(loads)
kind(i) = word(loads, i)[1:strstrt(word(loads, i), "@") - 1]
xload(i) = real(word(loads, i)[strstrt(word(loads, i), "@") + 1:])
single(i) = kind(i) eq "rail0" || kind(i) eq "rail1"
prail(i) = kind(i) eq "rail1" ? 1 : 0
name(i) = sprintf("%s at %.4g m", kind(i), xload(i))
# rows of load i, response rail r at the load itself
this(i, r) = strcol("load") eq kind(i) && abs(column("load_x_m") - xload(i)) < 1e-12 && \
             column("response_offset_m") == 0 && int(column("response_rail")) == r

colour(i) = (i - 1) % 8
array C[8] = ["#0060ad", "#dd181f", "#009e73", "#e69f00", "#56b4e9", "#cc79a7", "#000000", "#999999"]

# the frequency range as computed; magnitudes down to four decades below the largest (the
# cross receptance has deep dips)
stats data using "f_hz" name "F" nooutput
stats data using "abs_m_per_n" name "A" nooutput
set xrange [F_min:F_max]
amax = 10.0**ceil(log10(A_max))

set multiplot layout 2,1 title title noenhanced font ",15"
set logscale x
set format x "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set key bottom left font ",12" samplen 2.5 opaque
set logscale y
set format y "10^{%T}"
set ylabel "|receptance| (m/N)"
set yrange [amax * 1e-5:amax]
unset xlabel
set lmargin 12
plot for [i=1:nloads] data using "f_hz":(this(i, prail(i)) ? column("abs_m_per_n") : NaN) \
         with lines lw 2 lc rgb C[colour(i) + 1] title name(i), \
     for [i=1:nloads] data using "f_hz":(single(i) && this(i, 1 - prail(i)) \
         ? column("abs_m_per_n") : NaN) with lines lw 1.5 dt 2 lc rgb C[colour(i) + 1] \
         title (single(i) ? sprintf("%s, other rail", name(i)) : "")
unset logscale y
set format y "%g"
set ylabel "phase (degrees)"
set xlabel "frequency f (Hz)"
set yrange [-180:180]
set ytics 45
unset key
plot for [i=1:nloads] data using "f_hz":(this(i, prail(i)) ? column("phase_deg") : NaN) \
         with lines lw 2 lc rgb C[colour(i) + 1], \
     for [i=1:nloads] data using "f_hz":(single(i) && this(i, 1 - prail(i)) \
         ? column("phase_deg") : NaN) with lines lw 1.5 dt 2 lc rgb C[colour(i) + 1]
unset multiplot
