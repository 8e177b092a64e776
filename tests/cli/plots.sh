#!/bin/sh
# Every plot of every shipped study (and one gallery study): run with plots, then
# tests/cli/plots_check.py checks that each table with a script got its PNG and SVG, both
# complete and not empty, and that the SVG draws every series of its table.
# Usage: plots.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
. "$src/tests/cli/common.sh"
need_gnuplot "no plots to check"
for study in "$src"/studies/*.yaml "$src/studies/seeds/002-regions.yaml"; do
    name=$(basename "$study" .yaml)
    "$exe" run "$study" -o "$tmp/$name" --quiet --jobs 2 2>"$tmp/err" || { echo "FAIL $name: exit status $? ($(cat "$tmp/err"))"; fail=1; }
    if [ -s "$tmp/err" ]; then
        # a warning is fine (doubtful physics); a plot that was not drawn is not
        grep -v '^floqtrack: warning:' "$tmp/err" | grep . && { echo "FAIL $name: messages on stderr"; fail=1; }
    fi
done
python3 "$src/tests/cli/plots_check.py" "$tmp" || fail=1
exit $fail
