# floqtrack — amplitude of the rail displacement under a moving oscillating load against speed
# and frequency.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/moving'; term='png'; outfile='out/moving/moving_response.png'" plots/moving_response.gp
#
# moving_response.csv: speed_m_s,f_hz,abs_w_under_load_m,phase_deg (speed-major grid).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/moving_response." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
set title title noenhanced
data = dir . "/moving_response.csv"
set xlabel "speed (km/h)"
set ylabel "frequency of the load (Hz)"
set cblabel "|w| under the load (m)"
set logscale cb
set format cb "10^{%T}"
set palette rgbformulae 33,13,10
stats data using "speed_m_s" name "X" nooutput
stats data using "f_hz" name "Y" nooutput
# a single frequency or speed still gets a readable strip
if (X_max <= X_min) { set xrange [3.6 * X_min - 1:3.6 * X_max + 1] } else { set xrange [3.6 * X_min:3.6 * X_max] }
if (Y_max <= Y_min) { set yrange [Y_min - 0.5:Y_max + 0.5] } else { set yrange [Y_min:Y_max] }
plot data using (3.6 * column("speed_m_s")):"f_hz":"abs_w_under_load_m" with image notitle
