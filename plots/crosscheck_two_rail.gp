# floqtrack — the two-rail crosscheck: the finite two-rail track of the time domain against the
# infinite two-rail track of the frequency domain, per family (in-phase pair: symmetric,
# out-of-phase pair: antisymmetric).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/x'; term='png'; outfile='out/x/crosscheck.png'" plots/crosscheck_two_rail.gp
#
# crosscheck.csv: check,family,position,f_hz,speed_kmh,frequency_domain,time_domain,rel_diff.
# (a) |alpha| on rail 0 at a seat and mid-span against the time-domain steady state; its
# relative difference; (c) the impulse pair transmitted through N cells against exp(-N Re mu) of
# the family's least attenuated wave and the transfer receptances; (d) the pinned-pinned peak
# and band edge of each family, the static deflections as labels.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/crosscheck." . term
if (!exists("title")) title = ""
data = dir . "/crosscheck.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1600
height = 1250
load plotdir . "/style.gp"
set multiplot layout 2,2 title title noenhanced
sel(c, f, p) = strcol("check") eq c && strcol("family") eq f && strcol("position") eq p
self(c, f) = strcol("check") eq c && strcol("family") eq f
set table $ASS
plot data using "f_hz":"frequency_domain":"time_domain":"rel_diff" with table if (sel("a", "symmetric", "support"))
set table $ASM
plot data using "f_hz":"frequency_domain":"time_domain":"rel_diff" with table if (sel("a", "symmetric", "midspan"))
set table $AAS
plot data using "f_hz":"frequency_domain":"time_domain":"rel_diff" with table if (sel("a", "antisymmetric", "support"))
set table $AAM
plot data using "f_hz":"frequency_domain":"time_domain":"rel_diff" with table if (sel("a", "antisymmetric", "midspan"))
set table $CS
plot data using "f_hz":"frequency_domain":"time_domain" with table if (self("c-rec", "symmetric"))
set table $CA
plot data using "f_hz":"frequency_domain":"time_domain" with table if (self("c-rec", "antisymmetric"))
set table $BS
plot data using "f_hz":"frequency_domain" with table if (sel("c", "symmetric", "transmission"))
set table $BA
plot data using "f_hz":"frequency_domain" with table if (sel("c", "antisymmetric", "transmission"))
set table $D
plot data using (strcol("family") . "," . strcol("position")):"frequency_domain":"time_domain" with table if (strcol("check") eq "d")
set table $S
plot data using (strcol("family") . "," . strcol("position")):"frequency_domain":"time_domain":"rel_diff" with table if (strcol("check") eq "static")
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set key outside bottom center horizontal maxrows 2 samplen 2 font "Sans,11"

set title "(a) stationary harmonic pair: receptance on rail 0"
stats $ASS using 1 name "FA" nooutput
set logscale xy
set xrange [FA_min / 1.2:FA_max * 1.2]
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|receptance| (m/N)"
plot $ASS using 1:2 with lines lw 2 lc rgb "#0060b0" title "FD, symmetric, support", \
     $ASS using 1:3 with points pt 7 ps 1.3 lc rgb "#0060b0" title "TD, symmetric, support", \
     $ASM using 1:2 with lines lw 2 lc rgb "#d02020" title "FD, symmetric, mid-span", \
     $ASM using 1:3 with points pt 5 ps 1.3 lc rgb "#d02020" title "TD, symmetric, mid-span", \
     $AAS using 1:2 with lines lw 2 dt 2 lc rgb "#008040" title "FD, antisymmetric, support", \
     $AAS using 1:3 with points pt 6 ps 1.3 lc rgb "#008040" title "TD, antisymmetric, support", \
     $AAM using 1:2 with lines lw 2 dt 2 lc rgb "#7030a0" title "FD, antisymmetric, mid-span", \
     $AAM using 1:3 with points pt 4 ps 1.3 lc rgb "#7030a0" title "TD, antisymmetric, mid-span"

set title "(a) relative difference |TD / FD - 1| (the issue's 2 %)"
set logscale x
unset logscale y
set format y "%g"
set ylabel "relative difference (%)"
set yrange [0:*]
plot $ASS using 1:(100 * $4) with linespoints pt 7 lc rgb "#0060b0" title "symmetric, support", \
     $ASM using 1:(100 * $4) with linespoints pt 5 lc rgb "#d02020" title "symmetric, mid-span", \
     $AAS using 1:(100 * $4) with linespoints pt 6 lc rgb "#008040" title "antisymmetric, support", \
     $AAM using 1:(100 * $4) with linespoints pt 4 lc rgb "#7030a0" title "antisymmetric, mid-span", \
     2 with lines dt 3 lc rgb "#000000" title "2 %"

set title "(c) impulse pair transmitted through N cells"
unset logscale
set xrange [0:*]
set yrange [-100:5]
set format x "%g"
set xlabel "frequency f (Hz)"
set ylabel "|W(x + N P)| / |W(x)| (dB)"
db(v) = v > 0 ? 20 * log10(v) : NaN
plot $BS using 1:(db($2)) with lines lw 2 lc rgb "#0060b0" title "exp(-N Re mu), symmetric", \
     $BA using 1:(db($2)) with lines lw 2 dt 2 lc rgb "#008040" title "exp(-N Re mu), antisymmetric", \
     $CS using 1:(db($2)) with lines lw 1 lc rgb "#000000" title "transfer receptances, symmetric", \
     $CA using 1:(db($2)) with lines lw 1 dt 3 lc rgb "#000000" title "transfer receptances, antisymmetric", \
     $CS using 1:(db($3)) with points pt 7 ps 0.5 lc rgb "#d02020" title "time domain, symmetric", \
     $CA using 1:(db($3)) with points pt 6 ps 0.5 lc rgb "#7030a0" title "time domain, antisymmetric"

set title "(d) pinned-pinned peak (time domain) against the exact frequencies"
set yrange [*:*]
set xrange [0.5:|$D| + 0.5]
set xtics ("" 1) rotate by 15 right font "Sans,9"
do for [i=1:|$D|] { set xtics add (word($D[i], 1) i) }
set xlabel "family, check"
set ylabel "frequency (Hz)"
set format y "%.5g"
set offsets 0, 0, graph 0.15, graph 0.15
do for [i=1:|$S|] {
    set label i sprintf("static %s: %.6g m/N (FD), %.6g m/N (TD), rel. diff %.2g", \
        word($S[i], 1), real(word($S[i], 2)), real(word($S[i], 3)), real(word($S[i], 4))) \
        at graph 0.02, graph 0.96 - 0.05 * (i - 1) left font "Sans,9"
}
plot $D using ($0 + 1):2 with points pt 6 ps 2.5 lc rgb "#0060b0" title "frequency domain (exact)", \
     $D using ($0 + 1):3 with points pt 7 ps 1.5 lc rgb "#d02020" title "time domain"
unset multiplot
