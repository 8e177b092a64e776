# floqtrack — track decay rates of a two-rail track (docs/theory-two-rail.md).  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/two-rail'; term='png'; outfile='out/two-rail/decay_rate.png'" plots/decay_rate_two_rail.gp
#
# decay_rate.csv and tdr_third_octave.csv: f_hz,rail0_db_per_m,in_phase_db_per_m,
# out_of_phase_db_per_m (EN 15461 along rail 0 for a load on rail 0 and for the in-phase and
# out-of-phase wheelsets; per frequency, and per one-third octave band as points).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/decay_rate." . term
if (!exists("title")) title = ""

if (term eq "png") {
    set terminal pngcairo size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1200,700 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders
rate = dir . "/decay_rate.csv"
third = dir . "/tdr_third_octave.csv"
stats rate using "f_hz" name "F" nooutput
set xrange [F_min:F_max]
set title title noenhanced
set logscale xy
set format x "10^{%T}"
set grid xtics mxtics ytics mytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "decay rate (dB/m)"
set key top left font ",12" opaque
array COL[3] = ["rail0_db_per_m", "in_phase_db_per_m", "out_of_phase_db_per_m"]
array NAME[3] = ["a load on rail 0", "in-phase wheelset", "out-of-phase wheelset"]
array RGB[3] = ["#202020", "#0060ad", "#e69f00"]
plot for [k=1:3] rate using "f_hz":COL[k] with lines lw 2 lc rgb RGB[k] title NAME[k], \
     for [k=1:3] third using "f_hz":COL[k] with points pt 7 ps 1.2 lc rgb RGB[k] \
         title (k == 1 ? "one-third octave bands" : "")
