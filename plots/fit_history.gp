# floqtrack — convergence of a fit.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/fit'; term='png'; outfile='out/fit/fit_history.png'" plots/fit_history.gp
#
# fit_history.csv: evaluation, the parameters, ssr (sum of squared residuals).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/fit_history." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set title title noenhanced
set logscale y
set format y "10^{%T}"
set grid xtics ytics mytics lc rgb "#dddddd"
set xlabel "evaluation"
set ylabel "sum of squared residuals"
set key top right
best = 1e300
plot dir . "/fit_history.csv" using "evaluation":"ssr" with points pt 7 ps 0.6 lc rgb "#6a9fd0" \
         title "evaluation", \
     "" using "evaluation":(best = (column("ssr") < best ? column("ssr") : best)) with steps \
         lw 2.5 lc rgb "#202020" title "best so far"
