# floqtrack — point receptance of the infinite periodic track.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/receptance'; term='png'; outfile='out/receptance/receptance.png'" plots/receptance.gp
#
# Variables: dir (folder with receptance.csv), term ('png' or 'svg'), outfile, title (optional).
# receptance.csv: f_hz,load_at,response_at,re_m_per_n,im_m_per_n,abs_m_per_n,phase_deg
# load1, load2, ...: the legend names of the loads (optional).
# Top: |alpha| (m/N) against frequency, log-log; bottom: phase (degrees). Every (load,
# response) pair of the table: the point receptance solid, the transfer receptances dashed.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/receptance." . term
if (!exists("title")) title = ""
data = dir . "/receptance.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1300
height = 900
load plotdir . "/style.gp"

# The curves: every distinct (load_at, response_at) pair, in order of appearance. A point
# receptance (response_at = load_at) is solid, the transfer receptances of the same load are
# dashed in its colour. The legend names a load by the variable load<i> (from the study: where
# it is and the defect it stands over), else by its label.
set table $P
plot data using (strcol("load_at") . "|" . strcol("response_at")) with table
unset table
pairs = ""
loads = ""
do for [i=1:|$P|] {
    pr = word($P[i], 1)
    if (strstrt(" " . pairs . " ", " " . pr . " ") == 0) { pairs = pairs . " " . pr }
    ld = pr[1:strstrt(pr, "|") - 1]
    if (strstrt(" " . loads . " ", " " . ld . " ") == 0) { loads = loads . " " . ld }
}
npairs = words(pairs)
nloads = words(loads)
load_of(k) = (pk = word(pairs, k), pk[1:strstrt(pk, "|") - 1])
resp_of(k) = (pk = word(pairs, k), pk[strstrt(pk, "|") + 1:])
load_index(l) = sum [j=1:nloads] (word(loads, j) eq l ? j : 0)
load_name(l) = exists(sprintf("load%d", load_index(l))) ? value(sprintf("load%d", load_index(l))) : "load at " . l
# the nth transfer response of its load (0 for the point receptance): its dash type
resp_rank(k) = (lk = load_of(k), sum [j=1:k] (load_of(j) eq lk && resp_of(j) ne lk ? 1 : 0))
resp_name(k) = (rk = resp_of(k), rk eq load_of(k) ? "point" : \
    (strstrt(rk, "midspan") == 1 ? "response " . rk[8:] . " m from mid-span" : "response at x = " . rk . " m"))
curve_title(k) = resp_of(k) eq load_of(k) ? load_name(load_of(k)) : "    " . resp_name(k)
is_pair(k) = strcol("load_at") eq load_of(k) && strcol("response_at") eq resp_of(k)

stats data using "f_hz" name "F" nooutput
set multiplot layout 2,1 title title noenhanced
set logscale x
set xrange [F_min:F_max]
set format x "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set key at screen 0.62, graph 1 left top vertical noenhanced Left reverse font "Sans,11" samplen 3
set logscale y
set format y "10^{%T}"
set ylabel "|receptance| (m/N)"
unset xlabel
set lmargin 12
set rmargin at screen 0.6
plot for [k=1:npairs] data using "f_hz":(is_pair(k) ? column("abs_m_per_n") : NaN) \
     with lines lw (resp_rank(k) == 0 ? 2 : 1.5) lc rgb col(load_index(load_of(k))) \
     dt int(resp_rank(k) % 5 + 1) title curve_title(k)
unset logscale y
set format y "%g"
set ylabel "phase (degrees)"
set xlabel "frequency f (Hz)"
set yrange [-180:180]
set ytics 45
unset key
plot for [k=1:npairs] data using "f_hz":(is_pair(k) ? column("phase_deg") : NaN) \
     with lines lw (resp_rank(k) == 0 ? 2 : 1.5) lc rgb col(load_index(load_of(k))) \
     dt int(resp_rank(k) % 5 + 1) notitle
unset multiplot
