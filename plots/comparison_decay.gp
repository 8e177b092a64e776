# floqtrack — EN 15461 track decay rates of the variants of a compare study.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/compare'; term='png'; outfile='out/compare/comparison_decay.png'" plots/comparison_decay.gp
#
# comparison_decay.csv: variant,f_hz,decay_db_per_m (one-third octave bands).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/comparison_decay." . term
if (!exists("title")) title = ""
data = dir . "/comparison_decay.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set table $V
plot data using (strcol("variant")) with table
unset table
variants = ""
do for [i=1:|$V|] {
    lab = word($V[i], 1)
    if (strstrt(" " . variants . " ", " " . lab . " ") == 0) { variants = variants . " " . lab }
}
nv = words(variants)
set title title noenhanced
stats data using "f_hz" name "F" nooutput
set xrange [F_min:F_max]
set logscale xy
set format x "10^{%T}"
set grid xtics mxtics ytics mytics lc rgb "#dddddd"
set xlabel "one-third octave band centre frequency (Hz)"
set ylabel "decay rate, EN 15461 (dB/m)"
set key outside right top vertical noenhanced font "Sans,11"
plot for [i=1:nv] data using "f_hz":(strcol("variant") eq word(variants,i) ? \
         column("decay_db_per_m") : NaN) with linespoints lw 2 pt 7 lc rgb col(i) title word(variants, i)
