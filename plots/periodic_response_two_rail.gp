# floqtrack — rail displacement under a pair of loads moving along the periodic two-rail track,
# against speed: the in-phase and the out-of-phase pair, mean over a sleeper passage and extremes
# (rail 0 under its load).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/m'; term='png'; outfile='out/m/periodic_response.png'" plots/periodic_response_two_rail.gp
#
# periodic_response.csv: pair,speed_m_s,speed_kmh,mean_abs_w_m,max_abs_w_m,min_abs_w_m,modulation,...

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/periodic_response." . term
if (!exists("title")) title = ""
data = dir . "/periodic_response.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 800
load plotdir . "/style.gp"
stats data using "speed_kmh" name "V" nooutput
if (V_max <= V_min) { set xrange [V_min - 1:V_max + 1] } else { set xrange [V_min:V_max] }
# one pair's rows: the value, NaN for the other pair's (no line joins the two)
sel(p, v) = strcol("pair") eq p ? v : NaN
set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
set rmargin at screen 0.72
set ylabel "|w| under the load (mm)"
unset xlabel
set key at screen 0.74, graph 1 left top Left reverse font "Sans,11"
set datafile missing NaN
plot data using "speed_kmh":(sel("in_phase", 1e3 * column("mean_abs_w_m"))) with lines lw 2 lc rgb "#000000" title "in phase, mean", \
     data using "speed_kmh":(sel("in_phase", 1e3 * column("max_abs_w_m"))) with lines lw 1 dt 2 lc rgb "#000000" title "in phase, largest", \
     data using "speed_kmh":(sel("out_of_phase", 1e3 * column("mean_abs_w_m"))) with lines lw 2 lc rgb "#d02020" title "out of phase, mean", \
     data using "speed_kmh":(sel("out_of_phase", 1e3 * column("max_abs_w_m"))) with lines lw 1 dt 2 lc rgb "#d02020" title "out of phase, largest"
set ylabel "modulation (%)"
set xlabel "speed (km/h)"
set yrange [0:*]
plot data using "speed_kmh":(sel("in_phase", 100 * column("modulation"))) with lines lw 2 lc rgb "#000000" title "in phase", \
     data using "speed_kmh":(sel("out_of_phase", 100 * column("modulation"))) with lines lw 2 lc rgb "#d02020" title "out of phase"
unset multiplot
