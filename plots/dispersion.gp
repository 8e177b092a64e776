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
#   continuous  "1": a continuous foundation (the phase is unwrapped into a wavenumber, rad/m)
#   period      its reference length in m (continuous only)
#
# Top panel: decay in dB/m per wave (log scale; linear when a decay is zero, as on rigid
# supports); bottom panel: phase |Im mu| in rad per period (a continuous foundation: the
# wavenumber). Stopping bands are shaded grey in both panels.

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
if (!exists("continuous") || strlen(continuous) == 0) continuous = "0"
if (!exists("period") || strlen(period) == 0) period = "1"
stats bands using "wave" name "W" nooutput
nwaves = int(W_max)
stats bands using "f_hz" name "F" nooutput
# An undamped model (rigid supports, no loss factors) has zero decay in its passing bands: a
# log axis would hide them, so the decay axis is linear when any decay is zero.
stats bands using (column("decay_db_per_m") <= 0 ? 1 : 0) name "Z" nooutput
has_zero = (Z_sum > 0)
stats bands using (column("decay_db_per_m") > 0 ? column("decay_db_per_m") : 1e-300) \
    name "D" nooutput
# Keep at most seven decades below the largest decay, so that a nearly undamped passing band
# does not squash the plot; the axis starts at the decade below the smallest decay shown.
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
set grid xtics ytics mxtics linecolor rgb "#b0b0b0" dashtype 3 linewidth 1 front
set border 3 front linewidth 1
set tics nomirror out
set mxtics
set xrange [F_min:F_max]
set lmargin at screen 0.11
set rmargin at screen 0.96

# Each wave as its own datablock $WAVE<w> (f, decay, phase). The rows of the waves are
# interleaved in bands.csv, so selecting a wave with a ternary expression would leave undefined
# points between its samples and break the lines.
do for [w=1:nwaves] {
    eval sprintf('set table $WAVE%d separator comma', w)
    plot bands using "f_hz":"decay_db_per_m":"mu_im" with table if (int(column("wave")) == w)
    unset table
}
wave(w) = sprintf('$WAVE%d', w)
set datafile nocolumnheaders

# The phase of a continuous foundation: its 'period' is a reference length, not a property of
# the track, so Im mu (wrapped into (-pi, pi] per reference length) is unwrapped along each
# wave and shown as the wavenumber |k| = |Im mu| / length in rad/m. A periodic track's phase
# per period is its Bloch phase, shown folded into 0 ... pi.
pprev = 0
poff = 0
unwrap(f, m) = (f <= F_min ? (poff = 0, pprev = m) : \
                (poff = poff + (m - pprev > pi ? -2 * pi : (m - pprev < -pi ? 2 * pi : 0)), \
                 pprev = m), m + poff)
phase(f, m) = (continuous eq "1") ? abs(unwrap(f, m)) / real(period) : abs(m)

top_edge = 0.935 - 0.035 * title_lines
if (strlen(title) > 0) {
    set multiplot title title noenhanced font "Sans,14"
} else {
    set multiplot
}
# One legend for both panels (the colours are the same), in a row above the top panel.
set key at screen 0.96, screen (top_edge + 0.025) right center horizontal nobox \
    samplen 2.5 width 1

# ---- top panel: decay ---------------------------------------------------------------------
set tmargin at screen top_edge
set bmargin at screen 0.53
if (has_zero) {
    set yrange [0:*]
    set format y "%g"
} else {
    set logscale y
    set yrange [dlo:*]
    set format y "10^{%T}"
}
set ylabel "decay (dB/m)"
set format x ""
unset xlabel
plot keyentry with boxes fillcolor rgb "#dcdcdc" fillstyle solid 1.0 border lc rgb "#808080" \
         title (nstop > 0 ? "stopping band" : ""), \
     for [w=1:nwaves] wave(w) using 1:2 with lines linetype (w - 1) % 8 + 1 \
         title sprintf("wave %d", w)

# ---- bottom panel: phase ------------------------------------------------------------------
set tmargin at screen 0.50
set bmargin at screen 0.09
unset logscale y
set format y "%g"
if (continuous eq "1") {
    set yrange [0:*]
    set ylabel "wavenumber |k| (rad/m)"
} else {
    set yrange [0:pi]
    set ytics ("0" 0, "π/4" pi/4, "π/2" pi/2, "3π/4" 3*pi/4, "π" pi)
    set ylabel "phase |Im μ| (rad per period)"
}
set format x "%g"
set xlabel "frequency f (Hz)"
unset key
plot for [w=1:nwaves] wave(w) using 1:(phase($1, $3)) with lines linetype (w - 1) % 8 + 1 \
         title sprintf("wave %d", w)

unset multiplot
set output
