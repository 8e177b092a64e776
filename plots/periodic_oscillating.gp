# floqtrack — rail displacement under an oscillating load F e^{i 2 pi f t} moving along the
# periodic track: the largest |w| under the load over a sleeper passage and the passage
# modulation, against speed, one curve per load frequency (a speed-frequency map when there are
# more than 8 frequencies; against frequency when there is one speed).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/m'; term='png'; outfile='out/m/periodic_oscillating.png'" plots/periodic_oscillating.gp
#
# periodic_oscillating.csv: speed_m_s,speed_kmh,f_hz,mean_abs_w_m,max_abs_w_m,min_abs_w_m,
# modulation,phase_deg; speed-major (the frequencies of one speed are consecutive rows), every
# (speed, frequency) of the grid present, frequencies evenly spaced.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/periodic_oscillating." . term
if (!exists("title")) title = ""
data = dir . "/periodic_oscillating.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 800
load plotdir . "/style.gp"
stats data using "speed_kmh" name "V" nooutput
stats data using "f_hz" name "F" nooutput
# frequencies per speed: the rows of the first (lowest) speed
stats data using (column("speed_kmh") == V_min ? 1 : 0) name "C" nooutput
nf = int(C_sum)
nv = int(V_records / nf)
fk(k) = nf > 1 ? F_min + (F_max - F_min) * k / (nf - 1.0) : F_min

set multiplot layout 2,1 title title noenhanced
set grid lc rgb "#dddddd"
if (nv == 1) {
    # one speed: against the load frequency (a single point still gets a readable strip)
    if (F_max <= F_min) { set xrange [F_min - 1:F_max + 1] } else { set xrange [F_min:F_max] }
    set ylabel "|w| under the load (mm)"
    unset xlabel
    set key top right
    plot data using "f_hz":(1e3 * column("max_abs_w_m")) with linespoints lw 1.5 pt 7 ps 0.6 lc rgb "#d02020" title "largest over a sleeper passage", \
         data using "f_hz":(1e3 * column("mean_abs_w_m")) with linespoints lw 2 pt 7 ps 0.6 lc rgb "#000000" title "mean", \
         data using "f_hz":(1e3 * column("min_abs_w_m")) with linespoints lw 1.5 pt 7 ps 0.6 lc rgb "#0060b0" title "smallest"
    set ylabel "modulation (%)"
    set xlabel sprintf("load frequency (Hz), at %g km/h", V_min)
    set yrange [0:*]
    set key top left
    plot data using "f_hz":(100 * column("modulation")) with linespoints lw 2 pt 7 ps 0.6 lc rgb "#404040" title "(max - min) / mean"
} else {
    if (nf <= 8) {
        set xrange [V_min:V_max]
        set ylabel "largest |w| under the load (mm)"
        unset xlabel
        set logscale y
        set key bottom left
        plot for [k=0:nf-1] data every nf::k using "speed_kmh":(1e3 * column("max_abs_w_m")) with lines lw 2 lt k+1 title sprintf("%g Hz", fk(k))
        unset logscale y
        set ylabel "modulation (%)"
        set xlabel "speed (km/h)"
        set yrange [0:*]
        set key top left
        plot for [k=0:nf-1] data every nf::k using "speed_kmh":(100 * column("modulation")) with lines lw 2 lt k+1 title sprintf("%g Hz", fk(k))
    } else {
        # many frequencies: maps over the (speed, frequency) grid
        set xrange [V_min:V_max]
        if (F_max <= F_min) { set yrange [F_min - 0.5:F_max + 0.5] } else { set yrange [F_min:F_max] }
        set palette rgbformulae 33,13,10
        set ylabel "load frequency (Hz)"
        unset xlabel
        set cblabel "largest |w| under the load (m)"
        set logscale cb
        set format cb "10^{%T}"
        plot data using "speed_kmh":"f_hz":"max_abs_w_m" with image notitle
        unset logscale cb
        set format cb "%g"
        set cblabel "modulation (%)"
        set xlabel "speed (km/h)"
        plot data using "speed_kmh":"f_hz":(100 * column("modulation")) with image notitle
    }
}
unset multiplot
