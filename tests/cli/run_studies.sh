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
# The light variant (FT_TEST_LIGHT=1, which meson sets in a build with the sanitizers, where the
# studies run 4 to 10 times slower) runs the subset $light below: every analysis kind (bands,
# receptance, defects, fit, optimise, sweep, compare, moving load one-rail and two-rail,
# time domain one-rail and two-rail with settlement, crosscheck) and every kind of table
# docs/outputs.md lists, one-rail and two-rail, but the two-rail crosscheck's (28 s of CPU,
# some 250 s under AddressSanitizer, as much as the rest of the light variant: the sanitizers
# run its analysis in tests/two_rail_td/test_ttd_crosscheck.c); the other studies left out
# repeat those writers at a larger size. Their tables are compared with the same lines of regression.sha256
# (the sanitized debug build must write the very same digits); the library runs the subset
# $light_lib (ft_run_case is the code the CLI runs, the large analyses are not run twice), and
# the seed trends, which need the whole gallery, are left to the normal build.
# Usage: run_studies.sh FLOQTRACK SOURCE_DIR RUN_STUDY
set -u
exe=$1
src=$2
lib=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
is_light=${FT_TEST_LIGHT:-0}
# the light variant's studies (release CPU 0.01-11 s each, 45 s in all of the 210 s of every
# study; under AddressSanitizer about 9 times that)
light_lib="biperiodic classic-euler classic compare-layouts continuous custom double-fastener
    rigid v-shaped sweep-pads optimise-biperiodic receptance slab-track defects fit-receptance
    optimise-pad fractured-sleeper moving-load corrugation-rigid-rail"
light="$light_lib settlement two-rail-moving moving-oscillating-track v-shaped-vs-classic-wheelset
    crosscheck seeds/002-regions seeds/003-rail-pad-stiffness"
in_list() { # NAME LIST: is NAME a word of LIST?
    case " $(echo $2) " in *" $1 "*) return 0 ;; esac
    return 1
}
# STUDY_FILE... -> "file name" lines: every study, or in the light variant those of $1's list
select_studies() {
    list=$1
    shift
    for study in "$@"; do
        name=$(basename "$study" .yaml)
        case "$study" in */seeds/*) name=seeds/$name ;; esac
        if [ "$is_light" = 1 ] && ! in_list "$name" "$list"; then continue; fi
        echo "$study $name"
    done
}
select_studies "$light" "$src"/studies/*.yaml "$src"/studies/seeds/*.yaml >"$tmp/studies"
[ "$is_light" = 1 ] && echo "light variant (FT_TEST_LIGHT=1): $(wc -l <"$tmp/studies") studies"
# the shipped studies, then the gallery of the seed papers' results (studies/seeds/, written to
# seeds/<name>; their trends are asserted below)
while read -r study name; do
    out="$tmp/$name"
    if ! "$exe" run "$study" -o "$out" --no-plot --quiet 2>"$tmp/err" </dev/null; then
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
done <"$tmp/studies"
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
    (cd "$1" && while read -r study name; do
        [ -d "$name" ] && find "$name" -name '*.csv'
    done <"$tmp/studies" | sort | xargs sha256sum)
}
golden_of() { # the lines of $golden of the studies in $tmp/studies
    if [ "$is_light" = 1 ]; then
        cut -d' ' -f2 "$tmp/studies" | awk 'NR == FNR { keep[$1] = 1; next }
            { n = split($2, p, "/"); s = p[1]; if (s == "seeds") s = s "/" p[2]; if (s in keep) print }' - "$golden"
    else
        cat "$golden"
    fi
}
hashes "$tmp" >"$tmp/hashes"
if [ "${REGRESSION_UPDATE:-0}" = 1 ] && [ "$is_light" = 1 ]; then
    echo "FAIL regression values are recorded by the whole variant (FT_TEST_LIGHT=0), not the light one"
    fail=1
elif [ "${REGRESSION_UPDATE:-0}" = 1 ]; then
    cp "$tmp/hashes" "$golden"
    echo "ok   regression values recorded in $golden"
elif golden_of >"$tmp/golden-run" && ! cmp -s "$tmp/hashes" "$tmp/golden-run"; then
    echo "FAIL regression: tables differ from $golden (< recorded, > this run):"
    diff "$tmp/golden-run" "$tmp/hashes" | grep '^[<>]'
    fail=1
else
    echo "ok   regression: $(wc -l <"$tmp/golden-run") tables byte-identical to the recorded values"
fi
# the library alone: every study through ft_run_case, the same tables
# (the gallery is a CLI matter: its sweeps are not run through the library a second time)
mkdir "$tmp/lib"
select_studies "$light_lib" "$src"/studies/*.yaml >"$tmp/studies"
while read -r study name; do
    "$lib" "$study" "$tmp/lib/$name" 2>"$tmp/err" </dev/null || { echo "FAIL $name through the library: $(cat "$tmp/err")"; fail=1; }
done <"$tmp/studies"
hashes "$tmp/lib" >"$tmp/lib-hashes"
golden_of | grep -v '  seeds/' >"$tmp/golden-lib"
if ! cmp -s "$tmp/lib-hashes" "$tmp/golden-lib"; then
    echo "FAIL library runner: tables differ from $golden (< recorded, > this run):"
    diff "$tmp/golden-lib" "$tmp/lib-hashes" | grep '^[<>]'
    fail=1
else
    echo "ok   library runner: the same $(wc -l <"$tmp/golden-lib") tables through ft_run_case alone"
fi
# the seed papers' trends on the gallery's tables
if [ "$is_light" = 1 ]; then
    echo "ok   seed trends: not checked in the light variant (they need the whole gallery)"
else
    sh "$src/tests/cli/seed_trends.sh" "$tmp/seeds" || fail=1
fi
# every table as docs/outputs.md describes it
python3 "$src/tests/cli/outputs_doc.py" "$tmp" "$src/docs/outputs.md" || fail=1
exit $fail
