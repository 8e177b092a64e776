# floqtrack — measured and fitted receptance of a calibration.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/fit'; term='png'; outfile='out/fit/fit_receptance.png'" plots/fit_receptance.gp
#
# fit_residuals.csv: set,data,f_hz,quantity,measured,fitted,residual; a receptance data set has
# abs_m_per_n and phase_deg rows (magnitude on log-log axes above, phase below), a decay-rate
# set decay_db_per_m rows (not drawn here). One colour per data set: measured as points,
# fitted as a line.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/fit_receptance." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
r = dir . "/fit_residuals.csv"
stats r using "set" name "S" nooutput
nsets = int(S_max)
colours = "#0060b0 #d02020 #208040 #a05000 #6040a0 #007080 #b03080 #404040"
col(k) = word(colours, (k - 1) % 8 + 1)
is(q, k) = strcol("quantity") eq q && column("set") == k

set multiplot layout 2,1 title title noenhanced font "Sans,15"
set logscale xy
set autoscale xfix
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics mytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|receptance| (m/N)"
set key top right
plot for [k=1:nsets] r using "f_hz":(is("abs_m_per_n", k) ? column("measured") : NaN) \
         with points pt 6 ps 0.9 lc rgb col(k) title sprintf("measured, set %d", k), \
     for [k=1:nsets] r using "f_hz":(is("abs_m_per_n", k) ? column("fitted") : NaN) \
         with lines lw 2 lc rgb col(k) title sprintf("fitted, set %d", k)
unset logscale y
set format y "%g"
set ylabel "phase (deg)"
set yrange [-180:180]
set ytics 45
plot for [k=1:nsets] r using "f_hz":(is("phase_deg", k) ? column("measured") : NaN) \
         with points pt 6 ps 0.9 lc rgb col(k) notitle, \
     for [k=1:nsets] r using "f_hz":(is("phase_deg", k) ? column("fitted") : NaN) \
         with lines lw 2 lc rgb col(k) notitle
unset multiplot
