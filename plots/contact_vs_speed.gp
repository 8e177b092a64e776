# floqtrack — wheel-rail contact force against speed (time-domain runs).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/td'; term='png'; outfile='out/td/contact_vs_speed.png'" plots/contact_vs_speed.gp
#
# contact_vs_speed.csv: speed_kmh,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/contact_vs_speed." . term
if (!exists("title")) title = ""
data = dir . "/contact_vs_speed.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set title title noenhanced
set grid lc rgb "#dddddd"
set xlabel "speed (km/h)"
set ylabel "contact force (kN)"
set key outside bottom center horizontal
plot data using "speed_kmh":(column("f_max_n") / 1e3) with linespoints lw 2 pt 7 lc rgb "#d02020" title "maximum", \
     data using "speed_kmh":(column("f_mean_n") / 1e3) with lines lw 1.5 dt 2 lc rgb "#404040" title "mean", \
     data using "speed_kmh":(column("f_static_n") / 1e3) with lines lw 1.5 lc rgb "#000000" title "static load", \
     data using "speed_kmh":(column("f_min_n") / 1e3) with linespoints lw 2 pt 7 lc rgb "#0060b0" title "minimum", \
     data using "speed_kmh":(column("contact_lost") > 0.5 ? 0 : NaN) with points pt 9 ps 2 lc rgb "#ff8000" title "loss of contact"
