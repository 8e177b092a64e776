# floqtrack — the look every plot shares: terminal, fonts, colours.  gnuplot >= 5.4.
#
# Loaded by each script (load plotdir . "/style.gp") after it has set term, outfile, width and
# height (pixels). Colours: eight that read on white and in grey print (no yellow), the same
# order in every plot: curve k has linetype k (col(k) is its colour as text).

if (!exists("width")) width = 1200
if (!exists("height")) height = 900
if (term eq "png") {
    set terminal pngcairo size width,height enhanced font "Sans,13" linewidth 1.5 background rgb "white"
} else {
    if (term eq "svg") {
        set terminal svg size width,height enhanced font "Sans,13" linewidth 1.5 background rgb "white"
    } else {
        print "term must be 'png' or 'svg', not '" . term . "'"
        exit status 1
    }
}
set output outfile
set datafile separator comma
set datafile columnheaders
set datafile missing ""
colours = "#0060b0 #d02020 #208040 #7030a0 #000000 #b05000 #00909a #808080"
col(k) = word(colours, (int(k) - 1) % 8 + 1)
do for [k=1:8] {
    set linetype k linecolor rgb col(k) linewidth 2 pointtype (k % 7) + 1 dashtype solid
}
set linetype cycle 8
# the title (the study's and what this case is) in a font a little larger than the labels
if (!exists("title")) title = ""
# lines of the title (a newline-separated string), for the scripts that place panels by hand
title_lines = (strlen(title) > 0) ? 1 : 0
do for [i=1:strlen(title)] { if (title[i:i] eq "\n") { title_lines = title_lines + 1 } }
# a log axis spanning the data exactly: range(lo, hi) of stats minima and maxima
