#!/bin/sh
# Runs every shipped study (and the gallery of studies/seeds/, whose published trends
# tests/cli/seed_trends.sh then asserts) through the CLI (no plots) and checks that each run exits 0 and
# writes non-empty result tables whose every number is finite; one study also renders its
# plots. Every table is then compared byte for byte with tests/cli/regression.sha256, the
# SHA-256 of each CSV recorded before the library study runner (issue 9) replaced the CLI's own
# analysis code: a refactor must not change a single digit. meson runs this test with glibc's
# baseline (non-FMA) libm variants (GLIBC_TUNABLES in tests/cli/meson.build), whose results do
# not depend on the CPU: the FMA variants of exp/sin/... round differently in the last bit.
# To record new values after an intended change: REGRESSION_UPDATE=1 meson test run_studies.
# The same studies then run through the library alone (examples/run_study.c: ft_study_load,
# ft_run_case, ft_table_write_csv; no CLI), whose tables must match the same values.
# Usage: run_studies.sh FLOQTRACK SOURCE_DIR RUN_STUDY
set -u
exe=$1
src=$2
lib=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
# the shipped studies, then the gallery of the seed papers' results (studies/seeds/, written to
# seeds/<name>; their trends are asserted below)
for study in "$src"/studies/*.yaml "$src"/studies/seeds/*.yaml; do
    name=$(basename "$study" .yaml)
    case "$study" in */seeds/*) name=seeds/$name ;; esac
    out="$tmp/$name"
    if ! "$exe" run "$study" -o "$out" --no-plot --quiet 2>"$tmp/err"; then
        echo "FAIL $name: exit status $? ($(cat "$tmp/err"))"
        fail=1
        continue
    fi
    for f in $(find "$out" -name '*.csv'); do
        # a continuous foundation has no spans: its pinned_pinned.csv is the header alone
        min=2
        case "$name/$(basename "$f")" in continuous/pinned_pinned.csv) min=1 ;; esac
        if [ ! -s "$f" ] || [ "$(wc -l <"$f")" -lt "$min" ]; then
            echo "FAIL $name: $f is empty"
            fail=1
        fi
        if grep -qiE '(^|,)(nan|-?inf)(,|$)' "$f"; then
            echo "FAIL $name: $f holds a non-finite number"
            fail=1
        fi
    done
    [ -s "$out/run.json" ] || { echo "FAIL $name: no run.json"; fail=1; }
    echo "ok   $name"
done
# plots: one study end to end, as the quick start runs it
if command -v gnuplot >/dev/null 2>&1; then
    if "$exe" run "$src/studies/classic.yaml" -o "$tmp/plot" --quiet \
        && [ -s "$tmp/plot/dispersion.png" ] && [ -s "$tmp/plot/dispersion.svg" ]; then
        echo "ok   classic with plots"
    else
        echo "FAIL classic with plots"
        fail=1
    fi
fi
# a rerun into the same folder replaces the files and leaves no temporary behind
"$exe" run "$src/studies/classic.yaml" -o "$tmp/classic" --no-plot --quiet || fail=1
if ls "$tmp/classic" | grep -q '\.[A-Za-z0-9]\{6\}$'; then
    echo "FAIL temporary files left in $tmp/classic"
    fail=1
fi
# regression: every CSV byte-identical to the recorded SHA-256 (run.json holds timings: not compared)
golden="$src/tests/cli/regression.sha256"
hashes() { # folder holding one output folder per study -> "sha256  study/file" lines
    (cd "$1" && for study in "$src"/studies/*.yaml "$src"/studies/seeds/*.yaml; do
        name=$(basename "$study" .yaml)
        case "$study" in */seeds/*) name=seeds/$name ;; esac
        [ -d "$name" ] && find "$name" -name '*.csv'
    done | sort | xargs sha256sum)
}
hashes "$tmp" >"$tmp/hashes"
if [ "${REGRESSION_UPDATE:-0}" = 1 ]; then
    cp "$tmp/hashes" "$golden"
    echo "ok   regression values recorded in $golden"
elif ! cmp -s "$tmp/hashes" "$golden"; then
    echo "FAIL regression: tables differ from $golden (< recorded, > this run):"
    diff "$golden" "$tmp/hashes" | grep '^[<>]'
    fail=1
else
    echo "ok   regression: $(wc -l <"$golden") tables byte-identical to the recorded values"
fi
# the library alone: every study through ft_run_case, the same tables
mkdir "$tmp/lib"
for study in "$src"/studies/*.yaml; do
    name=$(basename "$study" .yaml)
    "$lib" "$study" "$tmp/lib/$name" 2>"$tmp/err" || { echo "FAIL $name through the library: $(cat "$tmp/err")"; fail=1; }
done
# (the gallery is a CLI matter: its sweeps are not run through the library a second time)
hashes "$tmp/lib" >"$tmp/lib-hashes"
grep -v '  seeds/' "$golden" >"$tmp/golden-lib"
if ! cmp -s "$tmp/lib-hashes" "$tmp/golden-lib"; then
    echo "FAIL library runner: tables differ from $golden (< recorded, > this run):"
    diff "$tmp/golden-lib" "$tmp/lib-hashes" | grep '^[<>]'
    fail=1
else
    echo "ok   library runner: the same $(wc -l <"$tmp/golden-lib") tables through ft_run_case alone"
fi
# the seed papers' trends on the gallery's tables
sh "$src/tests/cli/seed_trends.sh" "$tmp/seeds" || fail=1
# every table as docs/outputs.md describes it
python3 "$src/tests/cli/outputs_doc.py" "$tmp" "$src/docs/outputs.md" || fail=1
exit $fail
