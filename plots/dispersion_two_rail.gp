# floqtrack — dispersion diagram of a two-rail track (docs/theory-two-rail.md).  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/two-rail'; term='png'; outfile='out/two-rail/dispersion.png'" plots/dispersion_two_rail.gp
#
# Variables (set with -e before the script):
#   dir      folder holding bands.csv and band_edges.csv                    (default '.')
#   term     'png' (pngcairo 1200x900) or 'svg' (svg 1200x900)              (default 'png')
#   outfile  image to write                                  (default dir/dispersion.<term>)
#   title    title above the plot, drawn verbatim (no markup)                 (optional)
#
# bands.csv:       f_hz,wave,family,mu_re,mu_im,decay_db_per_m  (four waves per frequency;
#                  family symmetric (in phase), antisymmetric (out of phase) or mixed)
# band_edges.csv:  family,band,kind,f_lo_hz,f_hi_hz  (family all, symmetric, antisymmetric)
#
# Top panel: decay in dB/m per wave (log scale), in-phase waves solid, out-of-phase waves
# dashed; bottom panel: phase |Im mu| in rad per period. Grey: no wave propagates (the
# stopping bands of all waves); the bars under the top panel: the stopping bands of each family.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/dispersion." . term
if (!exists("title")) title = ""

bands = dir . "/bands.csv"
edges = dir . "/band_edges.csv"

if (term eq "png") {
    set terminal pngcairo size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    if (term eq "svg") {
        set terminal svg size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
    } else {
        print "dispersion_two_rail.gp: term must be 'png' or 'svg', not '" . term . "'"
        exit status 1
    }
}
set output outfile

set datafile separator comma
set datafile columnheaders

# ---- the data: waves and their families, frequency range, decay range -----------------------
stats bands using "wave" name "W" nooutput
nwaves = int(W_max)
stats bands using "f_hz" name "F" nooutput
stats bands using (column("decay_db_per_m") > 0 ? column("decay_db_per_m") : 1e-300) \
    name "D" nooutput
# at most seven decades below the largest decay (a nearly undamped passing band would squash it)
dmax = (D_max > 1e-300) ? D_max : 1.0
dmin = (D_min > dmax * 1e-7) ? D_min : dmax * 1e-7
dlo = 10.0**floor(log10(dmin))
# the family of each wave: the rows of the first frequency
set table $FAM
plot bands every ::0::(nwaves - 1) using "wave":(strcol("family")) with table
unset table
family(w) = word($FAM[w], 2)
label(f) = f eq "symmetric" ? "in phase" : (f eq "antisymmetric" ? "out of phase" : "mixed")
dash(w) = family(w) eq "antisymmetric" ? 2 : 1
style(w) = family(w) eq "mixed" ? 4 + w : w

# ---- stopping bands ---------------------------------------------------------------------------
# grey rectangles over both panels where no wave propagates; bars of each family's stopping
# bands along the bottom of the top panel (blue in phase, orange out of phase)
nobj = 0
do for [fam in "all symmetric antisymmetric"] {
    set table $STOP
    plot edges using "f_lo_hz":"f_hi_hz" with table \
        if (strcol("kind") eq "stop" && strcol("family") eq fam)
    unset table
    n = |$STOP|
    if (fam eq "all") { n_all = n }
    if (fam eq "symmetric") { n_sym = n }
    if (fam eq "antisymmetric") { n_anti = n }
    do for [i=1:n] {
        nobj = nobj + 1
        lo = real(word($STOP[i], 1))
        hi = real(word($STOP[i], 2))
        if (fam eq "all") {
            set object nobj rectangle from first lo, graph 0 to first hi, graph 1 \
                behind clip fillcolor rgb "#dcdcdc" fillstyle solid 1.0 noborder
        } else {
            y0 = fam eq "symmetric" ? 0.045 : 0.0
            set object nobj rectangle from first lo, graph y0 to first hi, graph (y0 + 0.04) \
                front clip fillcolor rgb (fam eq "symmetric" ? "#0060ad" : "#e69f00") \
                fillstyle solid 0.6 noborder
        }
    }
}
nfamily_objects = nobj

# ---- common look --------------------------------------------------------------------------
# the waves of a family in its colours (in phase blue, out of phase orange), mixed waves apart
set style line 1 linecolor rgb "#0060ad" linewidth 2
set style line 2 linecolor rgb "#56b4e9" linewidth 2
set style line 3 linecolor rgb "#e69f00" linewidth 2
set style line 4 linecolor rgb "#b5400a" linewidth 2
set style line 5 linecolor rgb "#0060ad" linewidth 2
set style line 6 linecolor rgb "#dd181f" linewidth 2
set style line 7 linecolor rgb "#009e73" linewidth 2
set style line 8 linecolor rgb "#e69f00" linewidth 2
set grid xtics ytics mxtics linecolor rgb "#b0b0b0" dashtype 3 linewidth 1 front
set border 3 front linewidth 1
set tics nomirror out
set mxtics
set xrange [F_min:F_max]
set lmargin at screen 0.11
set rmargin at screen 0.96

# each wave as its own datablock $WAVE<w> (f, decay, |Im mu|): the rows are interleaved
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
    top_edge = 0.875
} else {
    set multiplot
    top_edge = 0.915
}
# two legend rows above the top panel: the waves (top plot), the shading (bottom plot)
set key at screen 0.96, screen (top_edge + 0.065) right center horizontal nobox \
    samplen 2 width 0 font ",12"

# ---- top panel: decay ---------------------------------------------------------------------
set tmargin at screen top_edge
set bmargin at screen 0.53
set logscale y
set yrange [dlo:*]
set format y "10^{%T}"
set ylabel "decay (dB/m)"
set format x ""
unset xlabel
plot for [w=1:nwaves] wave(w) using 1:2 with lines linestyle style(w) dashtype dash(w) \
         title sprintf("wave %d: %s", w, label(family(w)))

# ---- bottom panel: phase (the family bars, numbered after the grey bands, stay on top) -----
do for [i=(n_all + 1):nfamily_objects] { unset object i }
set tmargin at screen 0.50
set bmargin at screen 0.09
unset logscale y
set yrange [0:pi]
set format y "%g"
set ytics ("0" 0, "π/4" pi/4, "π/2" pi/2, "3π/4" 3*pi/4, "π" pi)
set ylabel "phase |Im μ| (rad per period)"
set format x "%g"
set xlabel "frequency f (Hz)"
set key at screen 0.96, screen (top_edge + 0.025) right center horizontal nobox \
    samplen 2 width 0 font ",12"
plot keyentry with boxes fillcolor rgb "#dcdcdc" fillstyle solid 1.0 border lc rgb "#808080" \
         title (n_all > 0 ? "no wave propagates" : ""), \
     keyentry with boxes fillcolor rgb "#0060ad" fillstyle solid 0.6 noborder \
         title (n_sym > 0 ? "in-phase stopping" : ""), \
     keyentry with boxes fillcolor rgb "#e69f00" fillstyle solid 0.6 noborder \
         title (n_anti > 0 ? "out-of-phase stopping" : ""), \
     for [w=1:nwaves] wave(w) using 1:3 with lines linestyle style(w) dashtype dash(w) notitle

unset multiplot
set output
