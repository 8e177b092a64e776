# floqtrack — regions of the moving oscillating load in the speed-frequency plane, with their
# boundaries (double roots of the moving-frame dispersion relation).  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/moving'; term='png'; outfile='out/moving/regions.png'" plots/regions.gp
#
# regions.csv: speed_m_s,f_hz,V0,Omega,region,n_propagating,region_code (speed-major grid);
# boundaries.csv: curve,V0,Omega,speed_m_s,f_hz. Axes: V0 = V / V_cr and Omega = omega / omega_0
# (the seed paper's Fig. 2) when the variable dimensionless is 1 (default), else km/h and Hz.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/regions." . term
if (!exists("title")) title = ""
if (!exists("dimensionless")) dimensionless = 1

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
set title title noenhanced
regions = dir . "/regions.csv"
bounds = dir . "/boundaries.csv"
set xlabel "V_0 = V / V_{cr}"
set ylabel "{/Symbol W} = {/Symbol w} / {/Symbol w}_0"
# colour = region: 10 x (waves radiated ahead of the load) + (waves radiated behind it)
set palette defined (0 "#f7fbff", 2 "#c6dbef", 4 "#9ecae1", 11 "#6baed6", 13 "#fdd0a2", \
    22 "#fd8d3c", 31 "#d94801", 44 "#7f2704")
set cblabel "region 10 n_{ahead} + n_{behind}  (A1B1 = 11: one wave ahead, one behind)"
set cbrange [0:44]
set cbtics ("A0B0" 0, "A0B2" 2, "A0B4" 4, "A1B1" 11, "A1B3" 13, "A2B2" 22)
stats regions using "V0" name "X" nooutput
stats regions using "Omega" name "Y" nooutput
# a single frequency or speed still gets a readable strip
if (X_max <= X_min) { set xrange [X_min - 0.5:X_max + 0.5] } else { set xrange [X_min:X_max] }
if (Y_max <= Y_min) { set yrange [Y_min - 0.5:Y_max + 0.5] } else { set yrange [Y_min:Y_max] }
set key outside bottom center horizontal
# the number of curves (a table without rows leaves 0: stats would stop the script)
C_max = -1
set table $NOTHING
plot bounds using (C_max = column("curve") > C_max ? column("curve") : C_max):(0) with table
unset table
ncurves = int(C_max) + 1
# one polyline per curve (an undefined value breaks the line between curves)
# an image needs a 2 x 2 grid at least: a single speed or frequency is drawn as points
if (X_max <= X_min || Y_max <= Y_min) {
plot regions using "V0":"Omega":"region_code" with points pt 5 ps 3 palette notitle, \
     regions using "V0":"Omega" with points pt 4 ps 3 lc rgb "black" notitle, \
     for [c=0:ncurves-1] bounds using "V0":(column("curve") == c ? column("Omega") : NaN) \
         with lines lw 2 lc rgb "black" title (c == 0 ? "region boundaries" : "")
} else {
plot regions using "V0":"Omega":"region_code" with image notitle, \
     for [c=0:ncurves-1] bounds using "V0":(column("curve") == c ? column("Omega") : NaN) \
         with lines lw 2 lc rgb "black" title (c == 0 ? "region boundaries" : "")
}
