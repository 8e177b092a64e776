#!/bin/sh
# The 20-speed corrugation sweep (studies/corrugation.yaml, --no-plot, --jobs 2; issue 12, "one
# case faster"): wall and CPU seconds (user + sys), the smallest of REPEAT runs (default 3), the
# load average beside them; the study as shipped (each speed's track from the decay) against
# the former fixed 120 m track (--set analyses.time_domain.track_length=120) with the same
# binary and, with BASELINE=path/to/floqtrack (e.g. main's build), with that one (TODAY=: the
# study as shipped with another binary; REFERENCE=: a converged contact_vs_speed.csv); then the
# largest difference of each column of contact_vs_speed.csv against the 120 m run, as a
# fraction of the force range (largest f_max - smallest f_min).
# Usage: bench/bench_corrugation.sh [FLOQTRACK] [SOURCE_DIR]
set -eu
exe=${1:-build/src/cli/floqtrack}
src=${2:-.}
study=$src/studies/corrugation.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=${REPEAT:-3}
run() { # LABEL OUT EXE ARGS... -> "label: wall s, CPU s (min of n), load"
    label=$1; out=$2; shift 2
    best_w=; best_c=
    i=0
    while [ $i -lt "$n" ]; do
        rm -rf "$tmp/$out"
        /usr/bin/time -f '%e %U %S' -o "$tmp/time" "$@" -o "$tmp/$out" --no-plot --quiet --jobs 2 \
            >/dev/null 2>&1 || { echo "$label: failed"; return 0; }
        read -r wall user sys <"$tmp/time"
        cpu=$(echo "$user + $sys" | bc -l)
        if [ -z "$best_w" ] || [ "$(echo "$wall < $best_w" | bc -l)" = 1 ]; then best_w=$wall; fi
        if [ -z "$best_c" ] || [ "$(echo "$cpu < $best_c" | bc -l)" = 1 ]; then best_c=$cpu; fi
        i=$((i + 1))
    done
    printf '%-46s %7.2f s %7.2f s CPU   load %s\n' "$label" "$best_w" "$best_c" \
        "$(cut -d' ' -f1-3 /proc/loadavg)"
}
run "corrugation, track from the decay" auto "$exe" run "$study"
run "corrugation, track_length 120 m" fixed "$exe" run "$study" \
    --set analyses.time_domain.track_length=120
[ -z "${BASELINE:-}" ] || run "baseline: corrugation, track_length 120 m" base "$BASELINE" run \
    "$study" --set analyses.time_domain.track_length=120
# TODAY=path/to/floqtrack (e.g. main's build): the study as shipped with that binary, the
# outputs the new defaults are compared with
[ -z "${TODAY:-}" ] || run "today: corrugation as shipped" today "$TODAY" run "$study"
against() { # LABEL REFERENCE.csv OTHER.csv: the largest difference per column / force range
    [ -f "$2" ] && [ -f "$3" ] || return 0
    paste -d, "$2" "$3" | awk -F, -v label="$1" '
        NR == 1 { next }
        { for (c = 2; c <= 4; c++) { d = $c - $(c + 6); if (d < 0) d = -d; if (d > w[c]) w[c] = d }
          if (NR == 2 || $3 > hi) hi = $3; if (NR == 2 || $2 < lo) lo = $2 }
        END { printf "against %s (force range %.0f N): f_min %.2e, f_max %.2e, f_mean %.2e of the range\n",
                     label, hi - lo, w[2] / (hi - lo), w[3] / (hi - lo), w[4] / (hi - lo) }'
}
against "120 m" "$tmp/fixed/contact_vs_speed.csv" "$tmp/auto/contact_vs_speed.csv"
against "today's outputs" "$tmp/today/contact_vs_speed.csv" "$tmp/auto/contact_vs_speed.csv"
# REFERENCE=contact_vs_speed.csv of a converged run; default bench/corrugation_reference.csv:
# every speed with 2.4 s of undamped run-in on its auto track (docs/theory-time-domain.md,
# "The damped start"; a damped start of 0.6 + 1.0 s of the same 2.4 s differs by 3.5e-5).
# It was made by a scratch build whose ft__td_run_in (src/timedomain/start.c) returned
# max(2 periods, 2.4 s x V), undamped, for every speed, remade so (bit for bit) when the start
# rule was checked (h37); the study key run_in remakes it: --set analyses.time_domain.run_in=2.4
REFERENCE=${REFERENCE:-$src/bench/corrugation_reference.csv}
[ -z "${REFERENCE:-}" ] || against "the reference" "$REFERENCE" "$tmp/auto/contact_vs_speed.csv"
[ -z "${REFERENCE:-}" ] || against "the reference (today's)" "$REFERENCE" "$tmp/today/contact_vs_speed.csv"
exit 0
