# floqtrack — dispersion diagram (Floquet bands) of one case.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/classic'; term='png'; outfile='out/classic/dispersion.png'" plots/dispersion.gp
#
# Variables (set with -e before the script):
#   dir      folder holding bands.csv and band_edges.csv                    (default '.')
#   term     'png' (pngcairo 1200x900) or 'svg' (svg 1200x900)              (default 'png')
#   outfile  image to write                                  (default dir/dispersion.<term>)
#   title    title above the plot, drawn verbatim (no markup)                 (optional)
#
# bands.csv:       f_hz,wave,mu_re,mu_im,decay_db_per_m  (one row per frequency and wave,
#                  wave 1 = least attenuated; mu is the Floquet exponent per period)
# band_edges.csv:  band,kind,f_lo_hz,f_hi_hz             (kind 'pass' or 'stop')
#
# Top panel: decay in dB/m per wave (log scale); bottom panel: phase |Im mu| in rad per
# period. Stopping bands are shaded grey in both panels.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/dispersion." . term
if (!exists("title")) title = ""

bands = dir . "/bands.csv"
edges = dir . "/band_edges.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"


# ---- the data: waves, frequency range, decay range ------------------------------------------
stats bands using "wave" name "W" nooutput
nwaves = int(W_max)
stats bands using "f_hz" name "F" nooutput
# (zero or negative decays, which a damped model does not give, map to a tiny positive value so
# that stats always has data)
stats bands using (column("decay_db_per_m") > 0 ? column("decay_db_per_m") : 1e-300) \
    name "D" nooutput
# Keep at most seven decades below the largest decay, so that a nearly undamped passing band
# does not squash the plot.
dmax = (D_max > 1e-300) ? D_max : 1.0
dmin = (D_min > dmax * 1e-7) ? D_min : dmax * 1e-7
dlo = 10.0**floor(log10(dmin))

# ---- stopping bands: grey rectangles spanning each panel -----------------------------------
set table $STOP
plot edges using "f_lo_hz":"f_hi_hz" with table if (strcol("kind") eq "stop")
unset table
nstop = |$STOP|
do for [i=1:nstop] {
    lo = real(word($STOP[i], 1))
    hi = real(word($STOP[i], 2))
    set object i rectangle from first lo, graph 0 to first hi, graph 1 \
        behind clip fillcolor rgb "#dcdcdc" fillstyle solid 1.0 noborder
}

# ---- common look --------------------------------------------------------------------------
set style line 1 linecolor rgb "#0060ad" linewidth 2
set style line 2 linecolor rgb "#dd181f" linewidth 2
set style line 3 linecolor rgb "#009e73" linewidth 2
set style line 4 linecolor rgb "#e69f00" linewidth 2
set style line 5 linecolor rgb "#56b4e9" linewidth 2
set style line 6 linecolor rgb "#cc79a7" linewidth 2
set style line 7 linecolor rgb "#000000" linewidth 2
set style line 8 linecolor rgb "#999999" linewidth 2
set grid xtics ytics mxtics linecolor rgb "#b0b0b0" dashtype 3 linewidth 1 front
set border 3 front linewidth 1
set tics nomirror out
set mxtics
set xrange [F_min:F_max]
set lmargin at screen 0.11
set rmargin at screen 0.96

# Each wave as its own datablock $WAVE<w> (f, decay, |Im mu|). The rows of the waves are
# interleaved in bands.csv, so selecting a wave with a ternary expression would leave undefined
# points between its samples and break the lines.
do for [w=1:nwaves] {
    eval sprintf('set table $WAVE%d separator comma', w)
    plot bands using "f_hz":"decay_db_per_m":(abs(column("mu_im"))) \
        with table if (int(column("wave")) == w)
    unset table
}
wave(w) = sprintf('$WAVE%d', w)
set datafile nocolumnheaders

if (strlen(title) > 0) {
    set multiplot title title noenhanced font "Sans,16"
    top_edge = 0.895
} else {
    set multiplot
    top_edge = 0.935
}
# One legend for both panels (the colours are the same), in a row above the top panel.
set key at screen 0.96, screen (top_edge + 0.03) right center horizontal nobox \
    samplen 2.5 width 1

# ---- top panel: decay ---------------------------------------------------------------------
set tmargin at screen top_edge
set bmargin at screen 0.53
set logscale y
set yrange [dlo:*]
set format y "10^{%T}"
set ylabel "decay (dB/m)"
set format x ""
unset xlabel
plot keyentry with boxes fillcolor rgb "#dcdcdc" fillstyle solid 1.0 border lc rgb "#808080" \
         title (nstop > 0 ? "stopping band" : ""), \
     for [w=1:nwaves] wave(w) using 1:2 with lines linestyle (w - 1) % 8 + 1 \
         title sprintf("wave %d", w)

# ---- bottom panel: phase ------------------------------------------------------------------
set tmargin at screen 0.50
set bmargin at screen 0.09
unset logscale y
set yrange [0:pi]
set format y "%g"
set ytics ("0" 0, "π/4" pi/4, "π/2" pi/2, "3π/4" 3*pi/4, "π" pi)
set ylabel "phase |Im μ| (rad per period)"
set format x "%g"
set xlabel "frequency f (Hz)"
unset key
plot for [w=1:nwaves] wave(w) using 1:3 with lines linestyle (w - 1) % 8 + 1 \
         title sprintf("wave %d", w)

unset multiplot
set output
