# floqtrack — regions of the moving oscillating load in the speed-frequency plane, with their
# boundaries (double roots of the moving-frame dispersion relation).  Needs gnuplot >= 5.4.
#
#   gnuplot -e "dir='out/moving'; term='png'; outfile='out/moving/regions.png'" plots/regions.gp
#
# regions.csv: speed_m_s,f_hz,V0,Omega,region,n_propagating,region_code (speed-major grid;
# region_code = 10 x waves ahead + waves behind; each region that occurs gets its own colour
# and legend entry); one frequency (or one speed): the waves ahead and behind as lines;
# boundaries.csv: curve,V0,Omega,speed_m_s,f_hz. Axes: V0 = V / V_cr and Omega = omega / omega_0
# (the seed paper's Fig. 2) when the variable dimensionless is 1 (default), else km/h and Hz.

if (!exists("dir") || strlen(dir) == 0) dir = "."
if (!exists("term") || strlen(term) == 0) term = "png"
if (!exists("outfile") || strlen(outfile) == 0) outfile = dir . "/regions." . term
if (!exists("title")) title = ""
if (!exists("dimensionless")) dimensionless = 1

if (!exists("plotdir") || strlen(plotdir) == 0) plotdir = system("dirname '" . ARG0 . "'")
width = 1200
height = 900
load plotdir . "/style.gp"
set title title noenhanced
regions = dir . "/regions.csv"
bounds = dir . "/boundaries.csv"
set datafile missing ""
# The regions that occur, by their code 10 n_ahead + n_behind, in increasing order: each gets
# one colour of a discrete palette and one legend entry.
set table $CODES
plot regions using (column("region_code")) with table
unset table
found = " "
do for [i=1:|$CODES|] {
    c = int(real(word($CODES[i], 1)))
    if (strstrt(found, " " . c . " ") == 0) { found = found . c . " " }
}
codes = ""
do for [c=0:99] { if (strstrt(found, " " . c . " ") > 0) { codes = codes . " " . c } }
ncodes = words(codes)
idx(c) = sum [j=1:ncodes] (int(word(codes, j)) == int(c) ? j : 0)
region_colours = "#f0f0f0 #9ecae1 #fdae6b #74c476 #9e9ac8 #e6550d #3182bd #31a354 #756bb1 #636363"
rcol(j) = word(region_colours, (j - 1) % 10 + 1)
rname(c) = sprintf("A%dB%d: %d wave%s ahead of the load, %d behind", int(c) / 10, int(c) % 10, \
    int(c) / 10, int(c) / 10 == 1 ? "" : "s", int(c) % 10)
# a step palette: colour j over [j - 0.5, j + 0.5] of the colour range [0.5, n + 0.5]
pal = "set palette defined ("
do for [j=1:ncodes] { pal = pal . sprintf("%s%g '%s', %g '%s'", j > 1 ? ", " : "", j - 0.5, rcol(j), j + 0.5, rcol(j)) }
eval pal . ")"
set cbrange [0.5:ncodes + 0.5]
unset colorbox

stats regions using "V0" name "X" nooutput
stats regions using "Omega" name "Y" nooutput
if (dimensionless) {
    xcol = "V0"; ycol = "Omega"
    set xlabel "V_0 = V / V_{cr}"
    set ylabel "{/Symbol W} = {/Symbol w} / {/Symbol w}_0"
} else {
    xcol = "speed_m_s"; ycol = "f_hz"
    set xlabel "speed V (m/s)"
    set ylabel "frequency f (Hz)"
}
set key outside bottom center vertical maxrows 4 noenhanced
# the number of boundary curves (a table without rows leaves 0: stats would stop the script)
C_max = -1
set table $NOTHING
plot bounds using (C_max = column("curve") > C_max ? column("curve") : C_max):(0) with table
unset table
ncurves = int(C_max) + 1
legend = "for [j=1:ncodes] keyentry with boxes fc rgb rcol(j) fs solid 1.0 border lc rgb '#606060' title rname(word(codes, j))"

if (Y_max <= Y_min || X_max <= X_min) {
    # one frequency (or one speed): the waves radiated ahead of and behind the load, as lines
    one_f = (Y_max <= Y_min)
    if (one_f) {
        set xrange [*:*]
        if (!dimensionless) { set xlabel "speed V (m/s)" }
        set title title . sprintf("\nat one frequency, %s = %g", dimensionless ? "Omega" : "f (Hz)", Y_min) noenhanced
        across = xcol
    } else {
        if (!dimensionless) { set xlabel "frequency f (Hz)" } else { set xlabel "{/Symbol W} = {/Symbol w} / {/Symbol w}_0" }
        set title title . sprintf("\nat one speed, %s = %g", dimensionless ? "V0" : "V (m/s)", X_min) noenhanced
        across = ycol
    }
    set ylabel "waves radiated"
    stats regions using (int(column("region_code")) / 10 > int(column("region_code")) % 10 ? \
        int(column("region_code")) / 10 : int(column("region_code")) % 10) name "N" nooutput
    set yrange [-0.4:(N_max < 2 ? 2.5 : N_max + 0.5)]
    set ytics 1
    eval "plot " . legend . ", " . \
        "regions using across:(int(column('region_code')) / 10) with steps lw 3 lc rgb '#d02020' title 'ahead of the load', " . \
        "regions using across:(int(column('region_code')) % 10) with steps lw 3 dt 2 lc rgb '#0060b0' title 'behind the load', " . \
        "regions using across:(-0.15):(idx(column('region_code'))) with points pt 5 ps 2 palette notitle"
} else {
    set xrange [X_min:X_max]
    if (dimensionless) { set yrange [Y_min:Y_max] } else { stats regions using "f_hz" name "FY" nooutput; set yrange [FY_min:FY_max]; stats regions using "speed_m_s" name "SX" nooutput; set xrange [SX_min:SX_max] }
    eval "plot regions using xcol:ycol:(idx(column('region_code'))) with image notitle, " . legend . \
        ", for [c=0:ncurves-1] bounds using xcol:(column('curve') == c ? column(ycol) : NaN) " . \
        "with lines lw 2 lc rgb 'black' title (c == 0 ? 'region boundaries' : '')"
}
