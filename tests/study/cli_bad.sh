#!/bin/sh
# tests/study — the CLI on every bad study: `floqtrack run BAD -o OUT` must exit with status 2,
# write exactly one line to stderr that begins with the study's file name, and not create OUT.
# Usage: cli_bad.sh FLOQTRACK BAD_DIR
set -u
exe=$1
dir=$2
work=$(mktemp -d "${TMPDIR:-/tmp}/ft-cli-bad-XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT HUP INT TERM
fail=0
n=0
for study in "$dir"/*.yaml; do
    n=$((n + 1))
    out="$work/out"
    "$exe" run "$study" -o "$out" >"$work/stdout" 2>"$work/stderr"
    status=$?
    lines=$(wc -l <"$work/stderr" | tr -d ' ')
    first=$(head -n 1 "$work/stderr")
    if [ "$status" -ne 2 ]; then
        echo "$study: exit status $status, expected 2" >&2
        fail=1
    fi
    if [ "$lines" -ne 1 ]; then
        echo "$study: $lines lines on stderr, expected 1:" >&2
        cat "$work/stderr" >&2
        fail=1
    fi
    case "$first" in
    "$study:"*) ;;
    *)
        echo "$study: stderr does not begin with the file name: $first" >&2
        fail=1
        ;;
    esac
    if [ -e "$out" ]; then
        echo "$study: the output folder was created" >&2
        rm -rf "$out"
        fail=1
    fi
done
if [ "$n" -eq 0 ]; then
    echo "no bad studies in $dir" >&2
    exit 1
fi
[ "$fail" -eq 0 ] && echo "cli: $n bad studies rejected"
exit "$fail"
