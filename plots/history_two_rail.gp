# floqtrack — time history of one run of a wheelset on the two-rail track.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/td'; table='history_160.csv'; term='png'; outfile='out/td/history_160.png'" plots/history_two_rail.gp
#
# The table (variable table, default history.csv) is t_s,x_m,contact0_n,contact1_n,w_rail0_m,
# w_rail1_m,axle_z_m,axle_roll_rad, then the observed sleepers' columns (not drawn here).
# Top: both wheels' contact forces; bottom: the rail deflection under each wheel and the axle's
# bounce, the legend beside the plots.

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
plot data using "x_m":(column("contact0_n") / 1e3) with lines lw 1.5 lc rgb "#d02020" title "wheel on rail 0", \
     data using "x_m":(column("contact1_n") / 1e3) with lines lw 1.5 dt 2 lc rgb "#0060b0" title "wheel on rail 1"
set xlabel "wheelset position x (m)"
set ylabel "displacement (mm)"
plot data using "x_m":(1e3 * column("w_rail0_m")) with lines lw 1.5 lc rgb "#d02020" title "rail 0 under its wheel", \
     data using "x_m":(1e3 * column("w_rail1_m")) with lines lw 1.5 dt 2 lc rgb "#0060b0" title "rail 1 under its wheel", \
     data using "x_m":(1e3 * column("axle_z_m")) with lines lw 1.5 dt 3 lc rgb "#404040" title "axle (bounce)"
unset multiplot
