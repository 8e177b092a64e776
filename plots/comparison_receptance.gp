# floqtrack — point receptances of the variants of a compare study, overlaid.  gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/compare'; term='png'; outfile='out/compare/comparison_receptance.png'" plots/comparison_receptance.gp
#
# comparison_receptance.csv: variant,f_hz,load_at,abs_m_per_n (load_at: support or midspan).
# Solid: above a support; dashed: at mid-span; one colour per variant.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/comparison_receptance." . term
if (!exists("title")) title = ""
data = dir . "/comparison_receptance.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 800
load plotdir . "/style.gp"
set table $V
plot data using (strcol("variant")) with table
unset table
variants = ""
do for [i=1:|$V|] {
    lab = word($V[i], 1)
    if (strstrt(" " . variants . " ", " " . lab . " ") == 0) { variants = variants . " " . lab }
}
nv = words(variants)
set title title noenhanced
stats data using "f_hz" name "F" nooutput
set xrange [F_min:F_max]
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set xlabel "frequency f (Hz)"
set ylabel "|point receptance| (m/N)"
set key outside right top vertical noenhanced font "Sans,11"
plot for [i=1:nv] data using "f_hz":(strcol("variant") eq word(variants,i) && \
         strcol("load_at") eq "support" ? column("abs_m_per_n") : NaN) \
         with lines lw 2 lc rgb col(i) title word(variants, i) . " (support)", \
     for [i=1:nv] data using "f_hz":(strcol("variant") eq word(variants,i) && \
         strcol("load_at") eq "midspan" ? column("abs_m_per_n") : NaN) \
         with lines lw 1.5 dt 2 lc rgb col(i) title word(variants, i) . " (mid-span)"
