# floqtrack — time history of one time-domain run.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/td'; table='history_100.csv'; term='png'; outfile='out/td/history_100.png'" plots/history.gp
#
# The table (variable table, default history.csv) is t_s,x_m,contact_n,w_rail_m,w_wheel_m.
# Top: contact force; bottom: rail deflection under the wheel and wheel displacement, the
# legend below the plots.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("table") || strlen(table) == 0) table = "history.csv"
if (!exists("title")) title = ""
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/" . table[1:strlen(table) - 4] . "." . term
data = dir . "/" . table

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
unset xlabel
set ylabel "contact force (kN)"
set key outside top right horizontal
plot data using "x_m":(column("contact_n") / 1e3) with lines lw 1.5 lc rgb "#d02020" title "wheel-rail contact force"
set xlabel "wheel position x (m)"
set ylabel "displacement (mm)"
plot data using "x_m":(1e3 * column("w_rail_m")) with lines lw 1.5 lc rgb "#0060b0" title "rail under the wheel", \
     data using "x_m":(1e3 * column("w_wheel_m")) with lines lw 1.5 dt 2 lc rgb "#404040" title "wheel"
unset multiplot
