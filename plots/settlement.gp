# floqtrack — ballast settlement along the track after the settling run (Hettler's law, seed
# 001): the settlement and the gap left under each sleeper, and the largest ballast force that
# drove it.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/s'; term='png'; outfile='out/s/settlement.png'" plots/settlement.gp
#
# settlement.csv: x_m,max_ballast_force_n,settlement_m,gap_m (one row per sleeper).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/settlement." . term
if (!exists("title")) title = ""
data = dir . "/settlement.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 800
load plotdir . "/style.gp"
set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
set key top right
set ylabel "under each sleeper (mm)"
unset xlabel
plot data using "x_m":(1e3 * column("settlement_m")) with linespoints lw 2 pt 7 ps 0.6 lc rgb col(1) title "settlement", \
     data using "x_m":(1e3 * column("gap_m")) with linespoints lw 2 pt 6 ps 0.6 lc rgb col(2) title "gap between sleeper and ballast"
set ylabel "ballast force (kN)"
set xlabel "position along the track x (m)"
plot data using "x_m":(column("max_ballast_force_n") / 1e3) with linespoints lw 2 pt 7 ps 0.6 lc rgb col(3) title "largest ballast force in the settling run"
unset multiplot
