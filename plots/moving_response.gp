# floqtrack — amplitude of the rail displacement under a moving oscillating load against speed
# and frequency.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/moving'; term='png'; outfile='out/moving/moving_response.png'" plots/moving_response.gp
#
# moving_response.csv: speed_m_s,f_hz,abs_w_under_load_m,phase_deg (speed-major grid). A map
# over (speed, frequency); one frequency (e.g. a constant load): |w| and phase against speed;
# one speed: against frequency.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/moving_response." . term
if (!exists("title")) title = ""

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
data = dir . "/moving_response.csv"
stats data using "speed_m_s" name "X" nooutput
stats data using "f_hz" name "Y" nooutput
set grid lc rgb "#dddddd"
if (Y_max <= Y_min) {
    # one load frequency (a constant load when it is 0): |w| and phase against speed
    set multiplot layout 2,1 title title . sprintf("\nload frequency %g Hz", Y_min) noenhanced
    if (X_max > X_min) { set xrange [3.6 * X_min:3.6 * X_max] }
    set ylabel "|w| under the load, for the load amplitude F (m)"
    set format y "%.4g"
    unset xlabel
    plot data using (3.6 * column("speed_m_s")):"abs_w_under_load_m" with lines lw 2 lc rgb col(1) notitle
    set format y "%g"
    set ylabel "phase (degrees)"
    set xlabel "speed (km/h)"
    plot data using (3.6 * column("speed_m_s")):"phase_deg" with lines lw 2 lc rgb col(2) notitle
    unset multiplot
} else {
    if (X_max <= X_min) {
        # one speed: against the load frequency
        set multiplot layout 2,1 title title . sprintf("\nat %g km/h", 3.6 * X_min) noenhanced
        set xrange [Y_min:Y_max]
        set logscale y
        set format y "10^{%T}"
        set ylabel "|w| under the load (m)"
        unset xlabel
        plot data using "f_hz":"abs_w_under_load_m" with lines lw 2 lc rgb col(1) notitle
        unset logscale y
        set format y "%g"
        set ylabel "phase (degrees)"
        set xlabel "frequency of the load (Hz)"
        plot data using "f_hz":"phase_deg" with lines lw 2 lc rgb col(2) notitle
        unset multiplot
    } else {
        set title title noenhanced
        set xlabel "speed (km/h)"
        set ylabel "frequency of the load (Hz)"
        set cblabel "|w| under the load (m)"
        set logscale cb
        set format cb "10^{%T}"
        set palette rgbformulae 33,13,10
        set xrange [3.6 * X_min:3.6 * X_max]
        set yrange [Y_min:Y_max]
        unset grid
        plot data using (3.6 * column("speed_m_s")):"f_hz":"abs_w_under_load_m" with image notitle
    }
}
