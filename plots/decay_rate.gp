# floqtrack — track decay rate.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/receptance'; term='png'; outfile='out/receptance/decay_rate.png'" plots/decay_rate.gp
#
# decay_rate.csv: f_hz,decay_db_per_m,wave_decay_db_per_m (EN 15461 estimator, least attenuated
# Bloch wave); tdr_third_octave.csv: f_hz,decay_db_per_m (one-third octave bands).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/decay_rate." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set title title noenhanced
stats dir . "/decay_rate.csv" using "f_hz" name "F" nooutput
set xrange [F_min:F_max]
set logscale xy
set format x "10^{%T}"
set grid xtics mxtics ytics mytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "decay rate (dB/m)"
set key top right
plot dir . "/decay_rate.csv" using "f_hz":"decay_db_per_m" with lines lw 2 lc rgb "#0060b0" \
         title "EN 15461 estimator", \
     dir . "/decay_rate.csv" using "f_hz":"wave_decay_db_per_m" with lines lw 1.5 dt 2 \
         lc rgb "#d02020" title "least attenuated Bloch wave", \
     dir . "/tdr_third_octave.csv" using "f_hz":"decay_db_per_m" with linespoints pt 7 ps 1.2 \
         lc rgb "#202020" title "EN 15461, one-third octave bands"
