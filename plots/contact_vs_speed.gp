# floqtrack — wheel-rail contact force against speed (time-domain runs).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/td'; term='png'; outfile='out/td/contact_vs_speed.png'" plots/contact_vs_speed.gp
#
# contact_vs_speed.csv: speed_kmh,f_min_n,f_max_n,f_mean_n,f_static_n,contact_lost; with
# settled = "1" also contact_vs_speed_settled.csv (the same columns, the settled track), dotted.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/contact_vs_speed." . term
if (!exists("title")) title = ""
data = dir . "/contact_vs_speed.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
if (!exists("settled") || strlen(settled) == 0) settled = "0"
# the title centred on the canvas (the legend takes the right of it)
set multiplot title title noenhanced
set tmargin at screen (0.93 - 0.04 * title_lines)
set bmargin at screen 0.11
set lmargin at screen 0.08
set grid lc rgb "#dddddd"
set xlabel "speed (km/h)"
set ylabel "contact force (kN)"
# the legend outside, right of the plot, clear of the axis labels
set rmargin at screen 0.70
set key at screen 0.72, graph 1 left top Left reverse vertical samplen 3 noenhanced
after = dir . "/contact_vs_speed_settled.csv"
stats data using "speed_kmh" name "V" nooutput
if (V_max > V_min) { set xrange [V_min:V_max] } else { set xrange [V_min - 1:V_max + 1] }
# the static load first, dashed, so that the mean (solid, on top) stays visible where they meet
plot data using "speed_kmh":(column("f_static_n") / 1e3) with lines lw 1.5 dt 2 lc rgb "#808080" title "static load", \
     data using "speed_kmh":(column("f_max_n") / 1e3) with linespoints lw 2 pt 7 lc rgb "#d02020" title (settled eq "1" ? "maximum, before settlement" : "maximum"), \
     data using "speed_kmh":(column("f_mean_n") / 1e3) with lines lw 2 lc rgb "#208040" title (settled eq "1" ? "mean, before settlement" : "mean"), \
     data using "speed_kmh":(column("f_min_n") / 1e3) with linespoints lw 2 pt 7 lc rgb "#0060b0" title (settled eq "1" ? "minimum, before settlement" : "minimum"), \
     data using "speed_kmh":(column("contact_lost") > 0.5 ? 0 : NaN) with points pt 9 ps 2 lc rgb "#7030a0" title "loss of contact", \
     (settled eq "1" ? after : data) using "speed_kmh":(settled eq "1" ? column("f_max_n") / 1e3 : NaN) with linespoints lw 2 dt 3 pt 6 lc rgb "#d02020" title (settled eq "1" ? "maximum, settled track" : ""), \
     (settled eq "1" ? after : data) using "speed_kmh":(settled eq "1" ? column("f_mean_n") / 1e3 : NaN) with lines lw 2 dt 3 lc rgb "#208040" title (settled eq "1" ? "mean, settled track" : ""), \
     (settled eq "1" ? after : data) using "speed_kmh":(settled eq "1" ? column("f_min_n") / 1e3 : NaN) with linespoints lw 2 dt 3 pt 6 lc rgb "#0060b0" title (settled eq "1" ? "minimum, settled track" : ""), \
     (settled eq "1" ? after : data) using "speed_kmh":(settled eq "1" && column("contact_lost") > 0.5 ? 0 : NaN) with points pt 8 ps 2 lc rgb "#7030a0" title (settled eq "1" ? "loss of contact, settled" : "")
unset multiplot
