# floqtrack — sweep summary: the first stopping band of every case.  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/sweep'; term='png'; outfile='out/sweep/cases.png'" plots/cases.gp
#
# Variables: dir (folder holding cases.csv, default '.'), term ('png' or 'svg', default 'png'),
# outfile (default dir/cases.<term>), title (optional, drawn verbatim).
#
# cases.csv: a column "case" (1, 2, ...), the swept values, then headline results; only the
# columns named case, bands.stop1_lo_hz and bands.stop1_hi_hz are read, so the swept columns can be
# anything. A case without a stopping band (bands.stop1_hi_hz <= bands.stop1_lo_hz, or empty) is skipped.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/cases." . term
if (!exists("title")) title = ""

cases = dir . "/cases.csv"

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"


has_band(lo, hi) = (hi > lo) ? 1 : 0
stats cases using "case" name "C" nooutput
stats cases using (has_band(column("bands.stop1_lo_hz"), column("bands.stop1_hi_hz"))) name "S" nooutput
n_with_band = int(S_sum)

if (strlen(title) > 0) { set title title noenhanced font "Sans,16" }
# the x axis: each case by its swept values (variable swept: the key paths, space-separated)
if (!exists("swept")) swept = ""
nswept = words(swept)
# (the first three swept keys label the cases, written out in the plot command: strcol cannot
# be called from a user function there)
if (nswept > 0) {
    xl = ""
    do for [k=1:nswept] { xl = xl . (k > 1 ? " / " : "") . word(swept, k) }
    set xlabel "case: " . xl noenhanced offset 0, -(nswept < 3 ? nswept - 1 : 2)
} else {
    set xlabel "case"
}
set ylabel "frequency f (Hz)"
set xrange [C_min - 0.5:C_max + 0.5]
set xtics 1 nomirror out noenhanced
set mxtics 1
set ytics nomirror out
set border 3
set grid ytics linecolor rgb "#b0b0b0" dashtype 3 linewidth 1
set key top left opaque nobox
set style fill solid 1.0 border rgb "#404040"

if (n_with_band == 0) {
    set label 1 "no stopping band in any case" at graph 0.5, graph 0.5 center
    set yrange [0:1]
    # (an invisible curve below the range: gnuplot needs something to plot)
    plot -1 with lines linecolor rgb "white" notitle
} else {
    set autoscale y
    set offsets 0, 0, graph 0.12, graph 0.08
    # the tic label: the swept values of the case, one per line (strcol cannot sit in a
    # conditional there, so the expression is written for the number of swept keys)
    xt = "sprintf('%d', int(column('case')))"
    if (nswept > 0) {
        xt = ""
        do for [k=1:(nswept < 3 ? nswept : 3)] {
            xt = xt . (k > 1 ? " . \"\\n\" . " : "") . sprintf("strcol('%s')", word(swept, k))
        }
    }
    eval "plot cases using 'case'" . \
         ":(has_band(column('bands.stop1_lo_hz'), column('bands.stop1_hi_hz')) ? " . \
         "(column('bands.stop1_lo_hz') + column('bands.stop1_hi_hz')) / 2 : NaN)" . \
         ":(0.3):((column('bands.stop1_hi_hz') - column('bands.stop1_lo_hz')) / 2)" . \
         ":xtic(" . xt . ") with boxxyerror fillcolor rgb '#9ecae1' " . \
         "title 'first stopping band (f_{lo} to f_{hi})'"
}
set output
