#!/bin/sh
# Studies at scale (issue 12): wall time and peak memory of sweeps of the classic track's bands
# (100 frequencies per case) with 100, 1,000 and 10,000 cases, --jobs 1 against --jobs 2; the
# 10,000-frequency bands run of the classic track with --jobs 1 and 2; optionally the same
# figures for another floqtrack (BASELINE=path/to/floqtrack, e.g. main's build) in the same run;
# the single 10,000-frequency bands run (REPEAT runs each, the minimum; the device flushes of
# one run by strace); the peak memory of a sweep's summary alone, and the time of check (validation before the
# first case) on a sweep of 99,856 cases of a 1000-support layout. Each sweep's line ends with
# its summary's time after the last case (run.json write_s: the serial tail) and the start-up
# of the tool alone (floqtrack --version) is timed before the single run; the single run's
# phases (run.json) follow its line; where the rest of its wall time goes: bench/single-run.md.
# CPU seconds (user + sys) beside each wall time: on a shared machine the wall times of a
# loaded run say little. CORRUGATION=1 also times the 20-speed corrugation sweep
# (bench/bench_corrugation.sh: the shipped study, its former 120 m track, BASELINE's). Under a launcher floqtrack runs
# floqtrack-mpi from its own folder (src/cli/main.c): the plain tool links no MPI.
# Usage: [SIZES="100 1000 10000"] [REPEAT=15] [BASELINE=...] bench/bench_scale.sh [FLOQTRACK] [SOURCE_DIR]
# (SIZES= : no sweeps: the single run and check only; CHECK=0: no check)
set -eu
exe=${1:-build/src/cli/floqtrack}
src=${2:-.}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sweep() { # sweep N_SPACINGS N_PADS -> a study with N_SPACINGS x N_PADS cases
    sp=$(awk -v n="$1" 'BEGIN { for (i = 0; i < n; i++) printf "%s%.6f", i ? ", " : "", 0.5 + 0.3 * i / n }')
    pd=$(awk -v n="$2" 'BEGIN { for (i = 0; i < n; i++) printf "%s%.6g", i ? ", " : "", 50e6 + 550e6 * i / n }')
    sed -e 's/f_step: 10/f_step: 29.9/' -e "s/\[0.55, 0.6, 0.65\]/[$sp]/" \
        -e "s/\[60e6, 200e6, 600e6\]/[$pd]/" "$src/studies/sweep-pads.yaml"
}
runs=0
measure() { # LABEL EXE ARGS... -> "label: wall s, CPU s, peak RSS MiB"
    label=$1; shift
    # the last run's folder is moved aside, removed at the end: ext4 without a journal skips
    # the inodes freed in the last minute when it allocates one, and a sweep's 7 files a case
    # just removed made the next run's file creation scan thousands of them (issue 12)
    runs=$((runs + 1))
    [ ! -e "$tmp/out" ] || mv "$tmp/out" "$tmp/old.$runs"
    /usr/bin/time -f '%e %U %S %M' -o "$tmp/time" "$@" -o "$tmp/out" --no-plot --quiet >/dev/null 2>&1 || true
    read -r wall user sys kb <"$tmp/time"
    # the summary after the last case (cases.csv, run.json; not its commit): run.json's write_s
    ws=$(sed -n 's/.*"write_s": *\([0-9.e+-]*\).*/\1/p' "$tmp/out/run.json" 2>/dev/null | tail -n 1)
    printf '%-44s %8.2f s %8.2f s CPU %8.1f MiB  summary %s s  load %s\n' "$label" "$wall" \
        "$(echo "$user + $sys" | bc -l)" "$(echo "$kb / 1024" | bc -l)" "${ws:--}" \
        "$(cut -d' ' -f1 /proc/loadavg)"
}
sweep 10 10 >"$tmp/s100.yaml"
sweep 25 40 >"$tmp/s1000.yaml"
sweep 100 100 >"$tmp/s10000.yaml"
for n in ${SIZES-100 1000 10000}; do
    measure "sweep $n cases, --jobs 1" "$exe" run "$tmp/s$n.yaml" --jobs 1
    measure "sweep $n cases, --jobs 2" "$exe" run "$tmp/s$n.yaml" --jobs 2
    if [ -n "${BASELINE:-}" ]; then
        measure "baseline: sweep $n cases, --jobs 1" "$BASELINE" run "$tmp/s$n.yaml" --jobs 1
        measure "baseline: sweep $n cases, --jobs 2" "$BASELINE" run "$tmp/s$n.yaml" --jobs 2
    fi
done
sed -e 's/f_step: 5/f_step: 0.299/' "$src/studies/classic.yaml" >"$tmp/b10k.yaml"
grep -q 'f_step: 0.299' "$tmp/b10k.yaml" || sed -i 's/\(bands: {[^}]*f_step: *\)[0-9.]*/\10.299/' "$tmp/b10k.yaml"
# the single run (issue 12, "one case faster"): REPEAT runs of each (default 15), this build
# and BASELINE's in turn, into a folder of its own that each run rewrites (as a user's rerun);
# the minimum wall and CPU of each and the flushes of one run (strace -c -f, if installed)
single() { # LABEL EXE JOBS -> "label: min wall s, min CPU s over REPEAT runs, device flushes"
    i=0 wmin=1e9 cmin=1e9
    while [ $i -lt "${REPEAT:-15}" ]; do
        /usr/bin/time -f '%e %U %S' -o "$tmp/time" "$2" run "$tmp/b10k.yaml" -o "$tmp/one.$3.$4" \
            --no-plot --quiet --jobs "$3" >/dev/null 2>&1 || true
        read -r wall user sys <"$tmp/time"
        wmin=$(awk -v a="$wall" -v m="$wmin" 'BEGIN { print a < m ? a : m }')
        cmin=$(awk -v a="$user" -v b="$sys" -v m="$cmin" 'BEGIN { print a + b < m ? a + b : m }')
        i=$((i + 1))
    done
    flushes=-
    if command -v strace >/dev/null 2>&1; then
        flushes=$(strace -f -c -e trace=fsync,fdatasync,syncfs "$2" run "$tmp/b10k.yaml" \
            -o "$tmp/one.$3.$4" --no-plot --quiet --jobs "$3" 2>&1 >/dev/null \
            | awk '$NF ~ /^(fsync|fdatasync|syncfs)$/ { n += $4 } END { print n + 0 }')
    fi
    printf '%-44s %8.3f s %8.3f s CPU (min of %s)  flushes %s  load %s\n' "$1" "$wmin" "$cmin" \
        "${REPEAT:-15}" "$flushes" "$(cut -d' ' -f1 /proc/loadavg)"
    # the last run's own phases (run.json): the sweep's solves, the band edges, the analyses
    # as a whole (plans and tables included) and the tables' writing (bench/single-run.md)
    rj="$tmp/one.$3.$4/run.json"
    printf '%-44s solve %s  edges %s  analyses %s  write %s s\n' "  its phases (last run)" \
        "$(sed -n 's/.*"solve_s": *\([0-9.e+-]*\).*/\1/p' "$rj" 2>/dev/null | head -n 1)" \
        "$(sed -n 's/.*"edges_s": *\([0-9.e+-]*\).*/\1/p' "$rj" 2>/dev/null | head -n 1)" \
        "$(sed -n 's/.*"analyses_s": *\([0-9.e+-]*\).*/\1/p' "$rj" 2>/dev/null | tail -n 1)" \
        "$(sed -n 's/.*"write_s": *\([0-9.e+-]*\).*/\1/p' "$rj" 2>/dev/null | tail -n 1)"
}
# start-up alone (the dynamic loader, the libraries' constructors): 100 runs of floqtrack
# --version in one timed shell loop (a run is below /usr/bin/time's 10 ms resolution), the
# CPU per run (the loop's shell included, the same for both)
startup() { # LABEL EXE -> CPU per run, shared libraries
    /usr/bin/time -f '%U %S' -o "$tmp/time" sh -c \
        'i=0; while [ $i -lt 100 ]; do "$0" --version >/dev/null; i=$((i + 1)); done' "$2" \
        >/dev/null 2>&1 || true
    read -r user sys <"$tmp/time"
    printf '%-44s %8.2f ms CPU a run (100 runs), %s shared libraries  load %s\n' "$1" \
        "$(echo "($user + $sys) * 10" | bc -l)" "$(ldd "$2" 2>/dev/null | grep -c '=>')" \
        "$(cut -d' ' -f1 /proc/loadavg)"
}
startup "start-up (floqtrack --version)" "$exe"
[ -z "${BASELINE:-}" ] || startup "baseline: start-up (floqtrack --version)" "$BASELINE"
for j in 1 2; do
    single "bands 10,000 frequencies, --jobs $j" "$exe" $j a
    [ -z "${BASELINE:-}" ] || single "baseline: bands 10,000 frequencies, --jobs $j" "$BASELINE" $j b
done
if [ "${CORRUGATION:-0}" = 1 ]; then
    # the study as shipped, the former 120 m track, BASELINE's (which needs the track_length)
    REPEAT=1 sh "$src/bench/bench_corrugation.sh" "$exe" "$src"
fi
# the summary alone (every case kept by --resume): its peak memory must not grow with the cases
for n in ${SIZES-100 1000 10000}; do
    rm -rf "$tmp/out"
    "$exe" run "$tmp/s$n.yaml" -o "$tmp/out" --no-plot --quiet >/dev/null 2>&1 || true
    /usr/bin/time -f '%e %U %M' -o "$tmp/time" "$exe" run "$tmp/s$n.yaml" -o "$tmp/out" --no-plot \
        --quiet --resume >/dev/null 2>&1 || true
    read -r wall user kb <"$tmp/time"
    printf '%-44s %8.2f s %8.1f MiB\n' "summary of $n cases (--resume)" "$wall" "$(echo "$kb / 1024" | bc -l)"
done
[ "${CHECK:-1}" = 1 ] || exit 0
# validation before the first case: check of 99,856 cases of a 1000-support custom layout
awk 'BEGIN {
    print "title: 1000-support cell"
    print "rail: {beam: timoshenko, E: 2.1e11, I: 3.055e-5, mass: 60.0, A: 7.69e-3, G: 8.1e10, kappa: 0.4, loss_factor: 0.02}"
    print "support:"
    print "  pad: {stiffness: 120e6, loss_factor: 0.25}"
    print "  sleeper: {mass: 140}"
    print "  ballast: {stiffness: 50e6, loss_factor: 1.0}"
    print "layout:\n  kind: custom\n  period: 600\n  supports:"
    for (i = 0; i < 1000; i++) printf "    - {x: %.4f}\n", 0.6 * i
    print "analyses:\n  bands: {f_min: 10, f_max: 3000, f_step: 29.9}\nsweep:"
    printf "  support.pad.stiffness: ["; for (i = 0; i < 316; i++) printf "%s%.6g", i ? ", " : "", 120e6 + 1e5 * i; print "]"
    printf "  support.ballast.stiffness: ["; for (i = 0; i < 316; i++) printf "%s%.6g", i ? ", " : "", 50e6 + 1e5 * i; print "]"
}' >"$tmp/big.yaml"
/usr/bin/time -f '%e %U %M' -o "$tmp/time" "$exe" check "$tmp/big.yaml" --max-work 1e16 -q \
    >/dev/null 2>&1 || true
read -r wall user kb <"$tmp/time"
printf '%-44s %8.2f s %8.2f s CPU\n' "check 99,856 cases, 1000 supports" "$wall" "$user"
exit 0
