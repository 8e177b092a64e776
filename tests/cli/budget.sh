#!/bin/sh
# The resource budget and check's dry run (issue 10, items 5 and 11), through the CLI:
#  * every reproducer in tests/cli/budget/ (its "# expect: KEY" line names the key responsible)
#    is refused by `check` and by `run` with exit 2, one line on stderr
#    "STUDY:LINE:COL: KEY: ...", within 20 s and 4 GB of address space, and run creates no
#    output folder;
#  * check prints each case's estimate; --max-memory and --max-work override the budgets (a
#    small budget refuses the classic study at its key, a larger one lets the 1100 km track
#    through to its plan's own limit, still refused at its key); bad budget values are usage
#    errors.
# Usage: budget.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
. "$src/tests/cli/common.sh"

# 4 GB of address space, unless the build cannot start under it (AddressSanitizer reserves
# terabytes of shadow memory: then the time limit alone)
limit=4000000
(ulimit -v $limit; "$exe" --version) >/dev/null 2>&1 || limit=unlimited
[ "$limit" = unlimited ] && echo "note: no address-space limit (a sanitizer build)"

# refused STUDY KEY WHAT [ARGS...]: exit 2, one line, at KEY with a position, no output
refused() {
    study=$1 key=$2 what=$3
    shift 3
    rm -rf "$tmp/out"
    (ulimit -v $limit; timeout 20 "$exe" "$what" "$study" "$@" >"$tmp/stdout" 2>"$tmp/stderr")
    rc=$?
    line=$(head -n 1 "$tmp/stderr")
    name="$(basename "$study") $what $*"
    if [ "$rc" -ne 2 ]; then
        bad "$name: exit $rc, expected 2 ($line)"
    elif [ "$(wc -l <"$tmp/stderr")" -ne 1 ]; then
        bad "$name: not one line on stderr"; cat "$tmp/stderr"
    elif ! printf '%s\n' "$line" | grep -q "^$study:[0-9][0-9]*:[0-9][0-9]*: $key: "; then
        bad "$name: not '$study:LINE:COL: $key: ...': $line"
    elif [ -e "$tmp/out" ]; then
        bad "$name: the output folder was created"
    else
        ok "$name: $(printf '%s' "$line" | cut -c1-150)"
    fi
}

n=0
for study in "$src"/tests/cli/budget/*.yaml; do
    key=$(sed -n 's/^# expect: //p' "$study")
    refused "$study" "$key" check
    refused "$study" "$key" run -o "$tmp/out" --no-plot
    n=$((n + 1))
done
[ "$n" -ge 8 ] || bad "only $n reproducers"

classic="$src/studies/classic.yaml"
if "$exe" check "$classic" | grep -q "^  estimate     memory .* work .* operations"; then
    ok "check prints the estimate"
else
    bad "check prints the estimate"
fi
# every shipped study: check prints an estimate, with work, for every analysis the study runs
# (its keys under analyses:), and no case's estimate is 0 operations
for study in "$src"/studies/*.yaml; do
    name=$(basename "$study")
    "$exe" check "$study" >"$tmp/check" 2>&1 || { bad "$name: check failed"; continue; }
    missing=
    for a in $(awk '/^analyses:/{x=1;next} /^[^ #]/{x=0} x && /^  [a-z_]+:/{sub(":.*","");gsub(" ","");print}' "$study"); do
        grep -q "^  $a  *memory .* work [1-9][0-9.e+]* operations" "$tmp/check" || missing="$missing $a"
    done
    if [ -n "$missing" ]; then
        bad "$name: no estimate for$missing"
    elif grep -q "^  estimate .* work 0 operations" "$tmp/check"; then
        bad "$name: a case estimated at 0 operations"
    else
        ok "$name: an estimate for every analysis"
    fi
done
# a budget below the estimate of each analysis estimated since (two-rail time domain,
# crosscheck and moving pairs, the periodic deflection lines) refuses it at its key
refused "$src/studies/fractured-sleeper-wheelset.yaml" "analyses.time_domain.f_max" check \
    --max-work 1e8
refused "$src/studies/fractured-sleeper-wheelset.yaml" "analyses.time_domain.track_length" \
    check --max-memory 10M
refused "$src/studies/crosscheck-two-rail.yaml" "analyses.crosscheck.points" check \
    --max-work 1e10
refused "$src/studies/crosscheck-two-rail.yaml" "analyses.crosscheck.track_length" check \
    --max-memory 16M
refused "$src/studies/two-rail-moving.yaml" "track.sleeper" check --max-work 1e9
refused "$src/studies/moving-load-track.yaml" "layout" check --max-work 1e9
refused "$src/studies/moving-load-track.yaml" "layout" check --max-memory 20M
refused "$classic" "analyses.bands.f_max" check --max-memory 1M
refused "$classic" "analyses.bands.f_max" run -o "$tmp/out" --max-work 1e6
"$exe" check "$classic" --max-memory 64MiB --max-work 1e9 >/dev/null \
    && ok "classic within 64 MiB and 1e9 operations" || bad "classic within 64 MiB, 1e9"
# past the budget, the finite track's own limit (2e6 nodes) still refuses it before allocating
refused "$src/tests/cli/budget/td-track-length-1.1e6.yaml" "analyses.time_domain" check \
    --max-memory 1T
for v in abc 0 -1 1Q 1e400; do
    "$exe" check "$classic" --max-memory "$v" >/dev/null 2>&1
    [ $? -eq 2 ] && ok "--max-memory $v refused" || bad "--max-memory $v refused"
    "$exe" check "$classic" --max-work "$v" >/dev/null 2>&1
    [ $? -eq 2 ] && ok "--max-work $v refused" || bad "--max-work $v refused"
done
exit $fail
