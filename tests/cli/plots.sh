#!/bin/sh
# Every plot of every shipped study (and one gallery study): run with plots, then
# tests/cli/plots_check.py checks that each table with a script got its PNG and SVG, both
# complete and not empty, and that the SVG draws every series of its table.
# The light variant (FT_TEST_LIGHT=1: a build with the sanitizers, 4 to 10 times slower) plots
# the studies of $light, one or more of every kind of plot but those of the crosscheck, the
# one-rail periodic moving load, the contact histories and the two-rail contact (studies of
# 5-30 s of CPU in a release build, 50-250 s under AddressSanitizer): floqtrack's part of a plot
# (src/output/plots.c: data, temporaries, verification, commit) is the same code for every
# table, and gnuplot is not instrumented; the normal build checks all of them.
# Usage: plots.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
. "$src/tests/cli/common.sh"
need_gnuplot "no plots to check"
light="biperiodic classic-euler classic compare-layouts continuous custom double-fastener rigid
    v-shaped sweep-pads optimise-biperiodic receptance slab-track defects fit-receptance
    optimise-pad fractured-sleeper moving-load corrugation-rigid-rail settlement two-rail-moving
    002-regions"
for study in "$src"/studies/*.yaml "$src/studies/seeds/002-regions.yaml"; do
    name=$(basename "$study" .yaml)
    if [ "${FT_TEST_LIGHT:-0}" = 1 ]; then
        case " $(echo $light) " in *" $name "*) ;; *) continue ;; esac
    fi
    "$exe" run "$study" -o "$tmp/$name" --quiet --jobs 2 2>"$tmp/err" || { echo "FAIL $name: exit status $? ($(cat "$tmp/err"))"; fail=1; }
    if [ -s "$tmp/err" ]; then
        # a warning is fine (doubtful physics); a plot that was not drawn is not
        grep -v '^floqtrack: warning:' "$tmp/err" | grep . && { echo "FAIL $name: messages on stderr"; fail=1; }
    fi
done
python3 "$src/tests/cli/plots_check.py" "$tmp" || fail=1
exit $fail
