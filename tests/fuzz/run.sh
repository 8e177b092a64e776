#!/bin/sh
# tests/fuzz/run.sh MODE KIND EXE SEED_DIR...
#   MODE replay: run every seed once (libFuzzer -runs=0, or the replay driver)
#   MODE fuzz:   fuzz for FT_FUZZ_SECONDS (default 20) from the seeds, new inputs into a
#                scratch corpus; a crash leaves its input in the scratch folder (named on stderr)
#   KIND libfuzzer (EXE is a libFuzzer program: this build's in a -Dfuzz=true build, else the
#        clang build of tests/fuzz/clang_build.sh), replay (EXE is linked with replay.c), or
#        skip:REASON (MODE fuzz only: no libFuzzer program, exit 77 saying why)
set -eu
mode=$1 kind=$2 exe=$3
shift 3
if [ "$mode" = replay ]; then
    if [ "$kind" = libfuzzer ]; then
        exec "$exe" -runs=0 "$@"
    fi
    exec "$exe" "$@"
fi
case $kind in
    libfuzzer) ;;
    *)
        echo "fuzz_run: skipped: ${kind#skip:}; with clang's libFuzzer (tools/setup installs it)" \
             "this build's fuzz_run_* build the targets with clang; or a build of its own:" \
             "CC=clang meson setup build-fuzz -Dfuzz=true -Db_sanitize=address,undefined &&" \
             "meson test -C build-fuzz --suite fuzz (the seeds are replayed here by fuzz_corpus_*)"
        exit 77 ;;
esac
if [ ! -x "$exe" ]; then
    echo "fuzz_run: $exe is missing (meson test builds it; --no-rebuild does not)" >&2
    exit 1
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/ft-fuzz-run-XXXXXX")
mkdir "$work/corpus"
# -timeout: one input of a few kB loads in milliseconds; 60 s is a hang even on a machine
# shared with other builds (10 s gave false alarms there).
# -rss_limit_mb / -malloc_limit_mb: a study may not need more than 2 GB to be loaded.
if "$exe" -max_total_time="${FT_FUZZ_SECONDS:-20}" -timeout=60 -rss_limit_mb=2048 \
        -malloc_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
        -artifact_prefix="$work/" "$work/corpus" "$@" > "$work/log" 2>&1; then
    tail -n 12 "$work/log"
    rm -rf "$work"
    exit 0
fi
tail -n 60 "$work/log"
echo "fuzz_run: a finding; the input and the log are kept in $work" >&2
ls "$work" >&2
exit 1
