# floqtrack — responses of a sleeper of a two-rail track per unit load (docs/theory-two-rail.md,
# "Receptance").  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/two-rail'; term='png'; outfile='out/two-rail/sleeper_response.png'" plots/sleeper_response.gp
#
# Variables: dir (folder with sleeper_response.csv), term ('png' or 'svg'), outfile, title.
# sleeper_response.csv: f_hz,load,sleeper,quantity,re,im,abs, one block of frequencies per
# (load, sleeper, quantity) in that order; the quantities w_seat0_m_per_n, w_seat1_m_per_n,
# w_centre_m_per_n, heave_m_per_n, roll_rad_per_n, pitch_rad_per_n, moment_seat0_nm_per_n,
# moment_seat1_nm_per_n, moment_centre_nm_per_n.
# The first sleeper listed, one colour per load: top, the deflection at the rail seat under the
# load (rail 1's for a load on rail 1, else rail 0's; solid) and at the centre (dashed); bottom,
# the bending moment at the same seat (solid) and at the centre (dashed).

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/sleeper_response." . term
if (!exists("title")) title = ""
data = dir . "/sleeper_response.csv"

if (term eq "png") {
    set terminal pngcairo size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    set terminal svg size 1200,900 enhanced font "Sans,13" linewidth 1.5 background rgb "white"
}
set output outfile
set datafile separator comma
set datafile columnheaders

# ---- the blocks: frequencies per block, sleepers, loads ----------------------------------------
stats data using "f_hz" name "F" nooutput
stats data using (column("f_hz") == F_min ? 1 : 0) name "B" nooutput
nblocks = int(B_sum)
nf = int(F_records / nblocks)
set table $FIRST
plot data using (column("sleeper")):(strcol("load")) with table if (column("f_hz") == F_min)
unset table
sleepers = ""
do for [i=1:|$FIRST|] {
    s = word($FIRST[i], 1)
    if (strstrt(" " . sleepers . " ", " " . s . " ") == 0) { sleepers = sleepers . " " . s }
}
nsl = words(sleepers)
nloads = nblocks / (9 * nsl)
kind(i) = word($FIRST[(i - 1) * nsl * 9 + 1], 2)
# first row (0-based) of the block of load i, the first sleeper, quantity q (0-based)
start(i, q) = ((i - 1) * nsl * 9 + q) * nf
seat(i) = kind(i) eq "rail1" ? 1 : 0
array C[8] = ["#0060ad", "#dd181f", "#009e73", "#e69f00", "#56b4e9", "#cc79a7", "#000000", "#999999"]
colour(i) = C[(i - 1) % 8 + 1]

# each panel down to five decades below its largest value (the centre of a cracked sleeper
# can be nearly still)
stats data using (strstrt(strcol("quantity"), "w_") == 1 ? column("abs") : NaN) name "W" nooutput
stats data using (strstrt(strcol("quantity"), "moment_") == 1 ? column("abs") : NaN) \
    name "M" nooutput
top(v) = 10.0**ceil(log10(v))

set xrange [F_min:F_max]
set multiplot layout 2,1 title sprintf("%s%ssleeper %s", title, strlen(title) ? ": " : "", \
    word(sleepers, 1)) noenhanced font ",15"
set logscale xy
set format x "10^{%T}"
set format y "10^{%T}"
set grid xtics mxtics ytics lc rgb "#dddddd"
set key bottom left font ",12" samplen 2.5 opaque
set lmargin 12
set ylabel "deflection per load (m/N)"
set yrange [top(W_max) * 1e-5:top(W_max)]
unset xlabel
plot for [i=1:nloads] data every ::start(i, seat(i))::(start(i, seat(i)) + nf - 1) \
         using "f_hz":"abs" with lines lw 2 lc rgb colour(i) \
         title sprintf("load %d, %s: at the seat of rail %d", i, kind(i), seat(i)), \
     for [i=1:nloads] data every ::start(i, 2)::(start(i, 2) + nf - 1) \
         using "f_hz":"abs" with lines lw 1.5 dt 2 lc rgb colour(i) \
         title (i == nloads ? "dashed: at the centre" : "")
set ylabel "bending moment per load (N m/N)"
set yrange [top(M_max) * 1e-5:top(M_max)]
set xlabel "frequency f (Hz)"
unset key
plot for [i=1:nloads] data every ::start(i, 6 + seat(i))::(start(i, 6 + seat(i)) + nf - 1) \
         using "f_hz":"abs" with lines lw 2 lc rgb colour(i), \
     for [i=1:nloads] data every ::start(i, 8)::(start(i, 8) + nf - 1) \
         using "f_hz":"abs" with lines lw 1.5 dt 2 lc rgb colour(i)
unset multiplot
