# floqtrack — time domain against frequency domain: the receptance of the infinite track and
# the steady-state amplitude of the finite time-domain track.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/x'; term='png'; outfile='out/x/crosscheck.png'" plots/crosscheck.gp
#
# crosscheck.csv: check,position,f_hz,speed_kmh,frequency_domain,time_domain,rel_diff.
# (a) |alpha| of the infinite track against the time-domain steady state; (b) the moving
# constant load against the periodic-track solution; (c) the impulse transmitted through N cells
# against exp(-N Re mu), the stopping bands of the band solver shaded (c-band rows: f_hz = the
# time domain's largest loss, then the edges); (d) the pinned-pinned peak and band edge, with
# the static deflections as labels.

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
sel(p) = strcol("check") eq "a" && strcol("position") eq p
selc(p) = strcol("check") eq "c" && strcol("position") eq p
# the rows of each check into tables of their own (lines must not break at the other rows)
set table $ASUP
plot data using "f_hz":"frequency_domain":"time_domain" with table if (sel("support"))
set table $AMID
plot data using "f_hz":"frequency_domain":"time_domain" with table if (sel("midspan"))
set table $B
plot data using "speed_kmh":"frequency_domain":"time_domain":"rel_diff" with table if (strcol("check") eq "b")
set table $CT
plot data using "f_hz":"frequency_domain":"time_domain" with table if (strcol("check") eq "c")
set table $C1
plot data using "f_hz":"time_domain" with table if (selc("transmission"))
set table $C2
plot data using "f_hz":"time_domain" with table if (selc("two-waves"))
set table $CR
plot data using "f_hz":"frequency_domain" with table if (strcol("check") eq "c-rec")
set table $CB
plot data using "f_hz":"frequency_domain":"time_domain" with table if (strcol("check") eq "c-band")
set table $D
plot data using (strcol("position")):"f_hz":"frequency_domain":"time_domain":"rel_diff" with table if (strcol("check") eq "d")
set table $S
plot data using (strcol("position")):"frequency_domain":"time_domain":"rel_diff" with table if (strcol("check") eq "static")
unset table
set datafile separator whitespace
set datafile nocolumnheaders
set key outside bottom center horizontal maxrows 2 samplen 2 font "Sans,11"

# (a) receptance at the harmonic force's frequencies
set title "(a) stationary harmonic force: receptance"
stats $ASUP using 1 name "FA" nooutput
set logscale xy
set xrange [FA_min / 1.2:FA_max * 1.2]
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|receptance| (m/N)"
plot $ASUP using 1:2 with lines lw 2 lc rgb "#0060b0" title "frequency domain, support", \
     $ASUP using 1:3 with points pt 7 ps 1.3 lc rgb "#0060b0" title "time domain, support", \
     $AMID using 1:2 with lines lw 2 lc rgb "#d02020" title "frequency domain, mid-span", \
     $AMID using 1:3 with points pt 5 ps 1.3 lc rgb "#d02020" title "time domain, mid-span"

# (b) constant moving load against the periodic-track solution
unset logscale
set xrange [*:*]
set format x "%g"
set format y "%g"
set title "(b) moving constant load: mean displacement under the load"
set xlabel "speed (km/h)"
set ylabel "|w| under the load per newton (m/N)"
set format y "%.4g"
set offsets graph 0.05, graph 0.05, graph 0.1, graph 0.1
plot $B using 1:2 with linespoints lw 2 pt 6 ps 1.5 lc rgb "#0060b0" title "periodic-track solution", \
     $B using 1:3 with points pt 7 ps 1.3 lc rgb "#d02020" title "time domain"
set offsets 0, 0, 0, 0
set format y "%g"

# (c) transmission through N cells, dB
set title "(c) impulse transmitted through N cells"
set xlabel "frequency f (Hz)"
set ylabel "|W(x + N P)| / |W(x)| (dB)"
set yrange [-100:5]
set xrange [0:*]
db(v) = v > 0 ? 20 * log10(v) : NaN
plot $CB using (0.5 * ($2 + $3)):(-47.5):2:3:(-100):(5) with boxxyerror fs solid 0.25 noborder lc rgb "#a0a0a0" title "stopping bands (band solver)", \
     $CT using 1:(db($2)) with lines lw 2 lc rgb "#0060b0" title "exp(-N Re mu), least attenuated wave", \
     $CR using 1:(db($2)) with lines lw 1.5 dt 2 lc rgb "#000000" title "transfer receptances (both waves)", \
     $C1 using 1:(db($2)) with points pt 7 ps 0.5 lc rgb "#d02020" title "time domain", \
     $C2 using 1:(db($2)) with points pt 6 ps 0.5 lc rgb "#7030a0" title "time domain (two waves of like decay)", \
     $CB using 1:(-95) with points pt 9 ps 1.5 lc rgb "#000000" title "time domain: largest loss in a band"

# (d) the pinned-pinned peak, and the static deflections as labels
set title "(d) pinned-pinned peak (time domain) against the exact frequencies"
set yrange [*:*]
set xrange [0.5:|$D| + 0.5]
set xtics ("" 1)
do for [i=1:|$D|] { set xtics add (word($D[i], 1) i) }
set xlabel "check"
set ylabel "frequency (Hz)"
set format y "%.5g"
set offsets 0, 0, graph 0.15, graph 0.15
do for [i=1:|$S|] {
    set label i sprintf("static load at the %s: %.6g m/N (frequency domain), %.6g m/N (time domain), rel. diff %.2g", \
        word($S[i], 1), real(word($S[i], 2)), real(word($S[i], 3)), real(word($S[i], 4))) \
        at graph 0.02, graph 0.96 - 0.05 * (i - 1) left font "Sans,9"
}
plot $D using ($0 + 1):3 with points pt 6 ps 2.5 lc rgb "#0060b0" title "frequency domain (exact)", \
     $D using ($0 + 1):4 with points pt 7 ps 1.5 lc rgb "#d02020" title "time domain"
unset multiplot
