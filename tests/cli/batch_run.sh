#!/bin/sh
# A whole study folder through the library alone (issue 9): examples/batch_study.c calls
# ft_batch_run and nothing else; its folder must hold the same files as `floqtrack run
# --no-plot` writes, and every CSV byte for byte the same (run.json and report.html differ
# only in what the command line and the clock put there). A single case, a sweep (case
# folders, cases.csv) and a comparison (variant folders, comparison.csv).
# Usage: batch_run.sh FLOQTRACK SOURCE_DIR BATCH_STUDY
set -u
exe=$1
src=$2
batch=$3
. "$src/tests/cli/common.sh"
for name in classic sweep-pads compare-layouts; do
    study="$src/studies/$name.yaml"
    "$exe" run "$study" -o "$tmp/cli-$name" --no-plot --quiet >/dev/null 2>"$tmp/err" \
        || { no "$name: floqtrack run: $(cat "$tmp/err")"; continue; }
    "$batch" "$study" "$tmp/lib-$name" >/dev/null 2>"$tmp/err" \
        || { no "$name: ft_batch_run: $(cat "$tmp/err")"; continue; }
    (cd "$tmp/cli-$name" && find . -type f | sort) >"$tmp/cli-files"
    (cd "$tmp/lib-$name" && find . -type f | sort) >"$tmp/lib-files"
    if ! cmp -s "$tmp/cli-files" "$tmp/lib-files"; then
        no "$name: other files than the CLI's: $(diff "$tmp/cli-files" "$tmp/lib-files" | grep '^[<>]' | head -n 5)"
        continue
    fi
    n=0
    for f in $(grep '\.csv$' "$tmp/cli-files"); do
        n=$((n + 1))
        cmp -s "$tmp/cli-$name/$f" "$tmp/lib-$name/$f" || no "$name: $f differs from the CLI's"
    done
    [ "$n" -gt 0 ] || no "$name: no tables"
    echo "ok   $name: $(wc -l <"$tmp/cli-files") files, $n tables the same as the CLI's"
done
exit $fail
