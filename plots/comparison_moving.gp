# floqtrack — the moving constant load on the variants of a compare study, overlaid: the
# largest and the mean |w| under the load over a sleeper passage, and the passage modulation,
# against speed (each variant's periodic_response.csv).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/cmp'; variants='classic v-shaped'; term='png'; outfile='out/cmp/comparison_moving.png'" plots/comparison_moving.gp
#
# Variables: dir (where the output is written), casedir (the folder holding the variants'
# folders, default dir), variants (their names, space-separated), term, outfile, title.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("casedir") || strlen(casedir) == 0) casedir = dir
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/comparison_moving." . term
if (!exists("title")) title = ""
if (!exists("variants")) variants = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1300
height = 900
load plotdir . "/style.gp"
nv = words(variants)
file(i) = casedir . "/" . word(variants, i) . "/periodic_response.csv"
set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
set rmargin at screen 0.66
set key at screen 0.68, graph 1 left top Left reverse vertical noenhanced font "Sans,11"
set ylabel "|w| under the load (mm)"
unset xlabel
plot for [i=1:nv] file(i) using "speed_kmh":(1e3 * column("max_abs_w_m")) with lines lw 2 lc rgb col(i) title word(variants, i) . ": largest over a passage", \
     for [i=1:nv] file(i) using "speed_kmh":(1e3 * column("mean_abs_w_m")) with lines lw 1.5 dt 2 lc rgb col(i) title word(variants, i) . ": mean"
set ylabel "modulation (%)"
set xlabel "speed (km/h)"
set yrange [0:*]
plot for [i=1:nv] file(i) using "speed_kmh":(100 * column("modulation")) with lines lw 2 lc rgb col(i) title word(variants, i)
unset multiplot
