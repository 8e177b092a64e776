# floqtrack — rail displacement under a constant load moving along the periodic track, against
# speed: its mean over a sleeper passage and its extremes.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/m'; term='png'; outfile='out/m/periodic_response.png'" plots/periodic_response.gp
#
# periodic_response.csv: speed_m_s,speed_kmh,mean_abs_w_m,max_abs_w_m,min_abs_w_m,modulation,...
# periodic_resonances.csv: kind,speed_m_s,speed_kmh,order,track_f_hz,abs_max_w_m

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/periodic_response." . term
if (!exists("title")) title = ""
data = dir . "/periodic_response.csv"
res = dir . "/periodic_resonances.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 800
load plotdir . "/style.gp"
stats data using "speed_kmh" name "V" nooutput
# a single speed still gets a readable strip
if (V_max <= V_min) { set xrange [V_min - 1:V_max + 1] } else { set xrange [V_min:V_max] }
set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
# the legends right of the panels, clear of the curves
set rmargin at screen 0.72
set ylabel "|w| under the load (mm)"
unset xlabel
set key at screen 0.74, graph 1 left top Left reverse font "Sans,11"
plot data using "speed_kmh":(1e3 * column("max_abs_w_m")) with lines lw 1.5 lc rgb "#d02020" title "largest over a sleeper passage", \
     data using "speed_kmh":(1e3 * column("mean_abs_w_m")) with lines lw 2 lc rgb "#000000" title "mean", \
     data using "speed_kmh":(1e3 * column("min_abs_w_m")) with lines lw 1.5 lc rgb "#0060b0" title "smallest"
set ylabel "modulation (%)"
set xlabel "speed (km/h)"
set yrange [0:*]
set key at screen 0.74, graph 1 left top Left reverse font "Sans,11"
plot data using "speed_kmh":(100 * column("modulation")) with lines lw 2 lc rgb "#404040" title "(max - min) / mean", \
     res using "speed_kmh":(strcol("kind") eq "pinned_pinned" ? 0 : NaN) with points pt 9 ps 2 lc rgb "#ff8000" title "passing meets pinned-pinned, V = P f_{pp} / n"
unset multiplot
