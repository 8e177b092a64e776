#!/bin/sh
# tests/study — `floqtrack check` runs the validations that `run` runs before computing
# (issue 16 item 3): a defect that does not fit its sleeper's support (a hanging rigid support,
# a fractured rigid support) is refused by both, exit 2 with the same message naming the
# file; a single missing sleeper on a classic track (one support per cell), which `run` refused
# although `check` accepted it, is accepted by both and run writes the receptance tables.
# Usage: check_defects.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1 src=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/ft-check-defects-XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT HUP INT TERM
fail=0
# the classic receptance study, coarser, with the defects given
make() {
    sed -e "s/^analyses:/defects: [$2]\nanalyses:/" -e 's/  bands: .*//' \
        -e 's/points: 500/points: 20/' "$src/studies/receptance.yaml" >"$work/$1.yaml"
}
make missing '{sleeper: 0, kind: missing}'
if ! "$exe" check "$work/missing.yaml" --quiet 2>"$work/err"; then
    echo "check refuses one missing sleeper: $(cat "$work/err")" >&2
    fail=1
fi
if ! "$exe" run "$work/missing.yaml" -o "$work/out" --no-plot --quiet 2>"$work/err"; then
    echo "run refuses one missing sleeper: $(cat "$work/err")" >&2
    fail=1
elif [ ! -s "$work/out/receptance.csv" ] || [ ! -s "$work/out/defect_modes.csv" ]; then
    echo "run with one missing sleeper wrote no receptance or defect modes" >&2
    fail=1
fi
for kind in "hanging, gap: 1.0e-3" "fractured, stiffness_factor: 0.5"; do
    sed -e "s/^analyses:/defects: [{sleeper: 2, kind: $kind}]\nanalyses:/" \
        -e 's/  bands: .*//' "$src/studies/rigid.yaml" >"$work/rigid.yaml"
    printf '  receptance: {f_min: 10, f_max: 100, points: 5, load_at: [midspan], response_at: [0.6]}\n' \
        >>"$work/rigid.yaml"
    "$exe" check "$work/rigid.yaml" --quiet 2>"$work/check.err"
    c=$?
    "$exe" run "$work/rigid.yaml" -o "$work/rout" --no-plot --quiet 2>"$work/run.err"
    r=$?
    if [ "$c" -ne 2 ] || [ "$r" -ne 2 ]; then
        echo "rigid support, $kind: check exit $c, run exit $r, expected 2 and 2" >&2
        fail=1
    fi
    if ! grep -q "^$work/rigid.yaml:[0-9]*:[0-9]*: defects: sleeper 2: a rigid support cannot be" "$work/check.err" \
        || ! cmp -s "$work/check.err" "$work/run.err"; then
        echo "rigid support, $kind: messages differ or do not say why:" >&2
        cat "$work/check.err" "$work/run.err" >&2
        fail=1
    fi
done
[ "$fail" -eq 0 ] && echo "check_defects: check and run agree"
exit "$fail"
