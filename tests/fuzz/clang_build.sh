#!/bin/sh
# tests/fuzz/clang_build.sh MESON CLANG SOURCE_DIR BUILD_DIR STAMP
# The libFuzzer programs for fuzz_run_* in a build that is not a fuzz build (gcc): a build of
# this project of its own in BUILD_DIR (a folder of the outer build tree) with clang,
# -Dfuzz=true and the address and undefined-behaviour sanitizers, of the three fuzz targets
# only. Configured once; afterwards ninja rebuilds what changed (a no-op when nothing did), and
# ccache (when installed) makes a fresh folder cheap. Debug with -O1, as the README's long run:
# assertions on, a few times faster than -O0 per input.
set -eu
meson=$1 clang=$2 src=$3 dir=$4 stamp=$5
if [ ! -f "$dir/build.ninja" ]; then
    cc=$clang
    if command -v ccache >/dev/null 2>&1; then
        cc="ccache $clang"
    fi
    rm -rf "$dir"
    # mpi off: the fuzz targets do not link it, and its detection costs seconds
    CC=$cc "$meson" setup "$dir" "$src" -Dfuzz=true -Db_sanitize=address,undefined \
        -Dbuildtype=debug -Doptimization=1 -Dmpi=disabled -Dtest_light=disabled >"$dir.log" 2>&1 ||
        { cat "$dir.log" >&2; echo "clang_build: meson setup of $dir failed" >&2; rm -rf "$dir"; exit 1; }
fi
ninja -C "$dir" tests/fuzz/fuzz_study tests/fuzz/fuzz_set tests/fuzz/fuzz_data >"$dir.log" 2>&1 ||
    { cat "$dir.log" >&2; echo "clang_build: the fuzz targets did not build in $dir" >&2; exit 1; }
touch "$stamp"
