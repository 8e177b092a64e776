# floqtrack — deflection of the rail around a moving load at the lowest, the middle (their
# mean) and the highest speed, each named by its value: on a continuous foundation, or on a
# discrete layout's periodic track at two instants, the load above a support (solid) and at
# mid-span (dashed).  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/m'; term='png'; outfile='out/m/moving_profile.png'; periodic='1'" plots/moving_profile.gp
#
# moving_profile.csv: speed_m_s,speed_kmh,xi_m,re_w_m,im_w_m,abs_w_m (xi = x - V t); a discrete
# layout's with load_at (support, midspan) after speed_kmh (periodic = '1').

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/moving_profile." . term
if (!exists("title")) title = ""
if (!exists("periodic")) periodic = "0"
data = dir . "/moving_profile.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 700
load plotdir . "/style.gp"
set title title noenhanced
set grid lc rgb "#dddddd"
set xlabel "distance from the load {/Symbol x} = x - V t (m)"
set ylabel "rail deflection Re w (mm)"
set key top right
stats data using "speed_m_s" name "S" nooutput
v1 = S_min
v3 = S_max
# the middle speed: the one that is neither the lowest nor the highest (NaN rows are skipped)
stats data using (column("speed_m_s") != v1 && column("speed_m_s") != v3 ? column("speed_m_s") : NaN) name "M" nooutput
v2 = M_mean
if (periodic eq "1") {
    is_at(s) = strcol("load_at") eq s
    plot for [i = 1:3] data using "xi_m":(column("speed_m_s") == value(sprintf("v%d", i)) && is_at("support") ? 1e3 * column("re_w_m") : NaN) \
             with lines lw 2 lc rgb col(i == 2 ? 3 : i == 3 ? 2 : 1) title sprintf("%.4g km/h, load above a support", 3.6 * value(sprintf("v%d", i))), \
         for [i = 1:3] data using "xi_m":(column("speed_m_s") == value(sprintf("v%d", i)) && is_at("midspan") ? 1e3 * column("re_w_m") : NaN) \
             with lines lw 2 dt 2 lc rgb col(i == 2 ? 3 : i == 3 ? 2 : 1) title sprintf("%.4g km/h, load at mid-span", 3.6 * value(sprintf("v%d", i)))
} else {
    plot data using "xi_m":(column("speed_m_s") == v1 ? 1e3 * column("re_w_m") : NaN) with lines lw 2 lc rgb col(1) title sprintf("%.4g km/h", 3.6 * v1), \
         data using "xi_m":(column("speed_m_s") == v2 ? 1e3 * column("re_w_m") : NaN) with lines lw 2 lc rgb col(3) title sprintf("%.4g km/h", 3.6 * v2), \
         data using "xi_m":(column("speed_m_s") == v3 ? 1e3 * column("re_w_m") : NaN) with lines lw 2 lc rgb col(2) title sprintf("%.4g km/h", 3.6 * v3)
}
