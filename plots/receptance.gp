# floqtrack — point receptance of the infinite periodic track.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/receptance'; term='png'; outfile='out/receptance/receptance.png'" plots/receptance.gp
#
# Variables: dir (folder with receptance.csv), term ('png' or 'svg'), outfile, title (optional).
# receptance.csv: f_hz,load_at,response_at,re_m_per_n,im_m_per_n,abs_m_per_n,phase_deg
# Top: |alpha| (m/N) against frequency, log-log; bottom: phase (degrees). One curve per load
# position (its point receptance: response_at = load_at).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/receptance." . term
if (!exists("title")) title = ""
data = dir . "/receptance.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"

# the distinct load positions, in order of appearance (a label is one word)
set table $L
plot data using (strcol("load_at")) with table
unset table
loads = ""
do for [i=1:|$L|] {
    lab = word($L[i], 1)
    if (strstrt(" " . loads . " ", " " . lab . " ") == 0) { loads = loads . " " . lab }
}
nloads = words(loads)

set multiplot layout 2,1 title title noenhanced
set logscale x
set format x "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set key top right
set logscale y
set format y "10^{%T}"
set ylabel "|receptance| (m/N)"
unset xlabel
set lmargin 12
plot for [i=1:nloads] data using "f_hz":(strcol("load_at") eq word(loads,i) && \
     strcol("response_at") eq word(loads,i) ? column("abs_m_per_n") : NaN) \
     with lines lw 2 title word(loads, i)
unset logscale y
set format y "%g"
set ylabel "phase (degrees)"
set xlabel "frequency f (Hz)"
set yrange [-180:180]
set ytics 45
unset key
plot for [i=1:nloads] data using "f_hz":(strcol("load_at") eq word(loads,i) && \
     strcol("response_at") eq word(loads,i) ? column("phase_deg") : NaN) \
     with lines lw 2 title word(loads, i)
unset multiplot
