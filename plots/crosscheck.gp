# floqtrack — time domain against frequency domain: the receptance of the infinite track and
# the steady-state amplitude of the finite time-domain track.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/x'; term='png'; outfile='out/x/crosscheck.png'" plots/crosscheck.gp
#
# crosscheck.csv: check,position,f_hz,speed_kmh,frequency_domain,time_domain,rel_diff.
# Left: check (a), |alpha| of the infinite track against the time-domain steady state. Right:
# check (c), the impulse transmitted through N cells against exp(-N Re mu), the stopping bands
# of the band solver shaded (c-band rows: f_hz = the time domain's largest loss, then the edges).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/crosscheck." . term
if (!exists("title")) title = ""
data = dir . "/crosscheck.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1600
height = 700
load plotdir . "/style.gp"
set multiplot layout 1,2 title title noenhanced
set title "(a) stationary harmonic force: receptance"
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|receptance| (m/N)"
set key top right
sel(p) = strcol("check") eq "a" && strcol("position") eq p
selc(p) = strcol("check") eq "c" && strcol("position") eq p
# the rows of each check into tables of their own (lines must not break at the other rows)
set table $ASUP
plot data using "f_hz":"frequency_domain":"time_domain" with table if (sel("support"))
set table $AMID
plot data using "f_hz":"frequency_domain":"time_domain" with table if (sel("midspan"))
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
unset table
set datafile separator whitespace
set datafile nocolumnheaders
plot $ASUP using 1:2 with lines lw 2 lc rgb "#0060b0" title "frequency domain, support", \
     $ASUP using 1:3 with points pt 7 ps 1.3 lc rgb "#0060b0" title "time domain, support", \
     $AMID using 1:2 with lines lw 2 lc rgb "#d02020" title "frequency domain, mid-span", \
     $AMID using 1:3 with points pt 5 ps 1.3 lc rgb "#d02020" title "time domain, mid-span"

# (c) transmission through N cells, dB
unset logscale
set format x "%g"
set format y "%g"
set title "(c) impulse transmitted through N cells"
set xlabel "frequency f (Hz)"
set ylabel "|W(x + N P)| / |W(x)| (dB)"
set yrange [-100:5]
set xrange [0:*]
set key at graph 0.98, graph 0.62 right top width 3 samplen 2
db(v) = v > 0 ? 20 * log10(v) : NaN
plot $CB using (0.5 * ($2 + $3)):(-47.5):2:3:(-100):(5) with boxxyerror fs solid 0.25 noborder lc rgb "#a0a0a0" title "stopping bands (band solver)", \
     $CT using 1:(db($2)) with lines lw 2 lc rgb "#0060b0" title "exp(-N Re mu), least attenuated wave", \
     $CR using 1:(db($2)) with lines lw 1.5 dt 2 lc rgb "#000000" title "transfer receptances (both waves)", \
     $C1 using 1:(db($2)) with points pt 7 ps 0.5 lc rgb "#d02020" title "time domain", \
     $C2 using 1:(db($2)) with points pt 6 ps 0.5 lc rgb "#d08080" title "time domain (two waves of like decay)", \
     $CB using 1:(-95) with points pt 9 ps 1.5 lc rgb "#000000" title "time domain: largest loss in a band"
unset multiplot
