# floqtrack — time domain against frequency domain: the receptance of the infinite track and
# the steady-state amplitude of the finite time-domain track.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/x'; term='png'; outfile='out/x/crosscheck.png'" plots/crosscheck.gp
#
# crosscheck.csv: check,position,f_hz,frequency_domain,time_domain,rel_diff (check a: |alpha|).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/crosscheck." . term
if (!exists("title")) title = ""
data = dir . "/crosscheck.csv"

if (term eq "png") {
    set terminal pngcairo size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders
set title title noenhanced
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|receptance| (m/N)"
set key top right
sel(p) = strcol("check") eq "a" && strcol("position") eq p
plot data using "f_hz":(sel("support") ? column("frequency_domain") : NaN) with lines lw 2 lc rgb "#0060b0" title "frequency domain, support", \
     data using "f_hz":(sel("support") ? column("time_domain") : NaN) with points pt 7 ps 1.3 lc rgb "#0060b0" title "time domain, support", \
     data using "f_hz":(sel("midspan") ? column("frequency_domain") : NaN) with lines lw 2 lc rgb "#d02020" title "frequency domain, mid-span", \
     data using "f_hz":(sel("midspan") ? column("time_domain") : NaN) with points pt 5 ps 1.3 lc rgb "#d02020" title "time domain, mid-span"
