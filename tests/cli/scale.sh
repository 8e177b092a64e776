#!/bin/sh
# Studies at scale and output integrity (issues 12 and 10), end to end through the CLI:
#  * --jobs 1, --jobs 2, --shard 1/2 + 2/2 + merge and (when built with MPI) mpirun -np 2 give
#    byte-identical CSVs;
#  * a sweep killed with SIGKILL midway leaves only complete case folders, and --resume then
#    gives the same outputs as one uninterrupted run;
#  * a case that fails (an unphysical swept value: pad stiffness 1e300 makes the cell singular)
#    is reported (stderr, cases.csv error column, run.json) and the others are written (exit 5);
#  * a sweep of more than 64 cases is validated up front on a sample; a case refused only when
#    it runs is a failed case (cases.csv with its error, exit 5), the sweep goes on;
#  * a stale folder is refused (exit 4) and --force removes only floqtrack's own files;
#  * a locked folder is refused; links are never written through; orphans are cleaned up;
#  * a plot that gnuplot leaves truncated is not committed (exit 3); a full disk leaves the old
#    output intact (exit 4).
# Usage: scale.sh FLOQTRACK SOURCE_DIR [MPIRUN]
set -u
exe=$1
src=$2
mpirun=${3:-}
. "$src/tests/cli/common.sh"
sums() { (cd "$1" && find . -name '*.csv' | sort | xargs sha256sum); }
same() { # same A B WHAT
    if sums "$1" >"$tmp/a" && sums "$2" >"$tmp/b" && [ -s "$tmp/a" ] && cmp -s "$tmp/a" "$tmp/b"
    then ok "$3"; else bad "$3"; diff "$tmp/a" "$tmp/b" | head -5; fi
}

# a 24-case sweep of the classic track's bands (100 frequencies each)
sed -e 's/f_step: 10/f_step: 29.9/' -e 's/\[0.55, 0.6, 0.65\]/[0.5, 0.55, 0.6, 0.65, 0.7, 0.75]/' \
    -e 's/\[60e6, 200e6, 600e6\]/[60e6, 120e6, 200e6, 600e6]/' \
    "$src/studies/sweep-pads.yaml" >"$tmp/sweep.yaml"
run() { "$exe" run "$tmp/sweep.yaml" --no-plot --quiet "$@"; }

run -o "$tmp/j1" --jobs 1 || bad "jobs 1: exit $?"
run -o "$tmp/j2" --jobs 2 || bad "jobs 2: exit $?"
[ "$(ls -d "$tmp"/j1/case-* | wc -l)" -eq 24 ] || bad "24 case folders"
same "$tmp/j1" "$tmp/j2" "--jobs 1 and --jobs 2: byte-identical CSVs"
run -o "$tmp/s1" --shard 1/2 && run -o "$tmp/s2" --shard 2/2 \
    && "$exe" merge -o "$tmp/merged" "$tmp/s1" "$tmp/s2" || bad "shards and merge: exit $?"
same "$tmp/j1" "$tmp/merged" "--shard 1/2 + 2/2 + merge: byte-identical CSVs"
if [ -n "$mpirun" ]; then
    # OpenMPI's own start-up allocations are never freed: under LeakSanitizer they are not
    # floqtrack's leaks (the serial runs above check those)
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 \
        ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
        "$mpirun" --allow-run-as-root --oversubscribe -np 2 "$exe" run "$tmp/sweep.yaml" \
        --no-plot --quiet -o "$tmp/mpi" || bad "mpirun -np 2: exit $?"
    same "$tmp/j1" "$tmp/mpi" "mpirun -np 2: byte-identical CSVs"
fi

# kill -9 midway, then --resume
sed -e 's/f_step: 29.9/f_step: 0.1/' "$tmp/sweep.yaml" >"$tmp/slow.yaml"
"$exe" run "$tmp/slow.yaml" --no-plot --quiet -o "$tmp/full" --jobs 2 || bad "slow sweep"
"$exe" run "$tmp/slow.yaml" --no-plot --quiet -o "$tmp/killed" --jobs 2 &
pid=$!
i=0
while [ "$(ls -d "$tmp"/killed/case-* 2>/dev/null | wc -l)" -lt 5 ] && [ $i -lt 600 ]; do
    sleep 0.05; i=$((i + 1))
done
kill -9 $pid 2>/dev/null
wait $pid 2>/dev/null
n=$(ls -d "$tmp"/killed/case-* 2>/dev/null | wc -l)
if [ "$n" -ge 1 ] && [ "$n" -lt 24 ] && [ ! -e "$tmp/killed/cases.csv" ]; then
    ok "killed midway with $n of 24 case folders"
else
    bad "killed midway ($n case folders)"
fi
incomplete=0
for d in "$tmp"/killed/case-*; do
    [ -f "$d/.floqtrack-case" ] || incomplete=1
    for f in $(sed -n 's/^file //p' "$d/.floqtrack-case"); do [ -s "$d/$f" ] || incomplete=1; done
    cmp -s "$d/bands.csv" "$tmp/full/$(basename "$d")/bands.csv" || incomplete=1
done
[ $incomplete = 0 ] && ok "every case folder after the kill is complete" || bad "an incomplete case folder"
"$exe" run "$tmp/slow.yaml" --no-plot -o "$tmp/killed" --jobs 2 --resume >/dev/null 2>"$tmp/err" \
    || bad "resume: exit $?"
grep -q "kept from an earlier run" "$tmp/err" && ok "resume kept the finished cases" \
    || bad "resume kept nothing: $(cat "$tmp/err")"
same "$tmp/full" "$tmp/killed" "killed + --resume = one uninterrupted run"
[ "$(ls "$tmp/killed/.floqtrack")" = "$(printf 'lock\nmanifest')" ] && ok "no staging left" \
    || bad "left in .floqtrack: $(ls "$tmp/killed/.floqtrack")"

# a failing case
sed -e 's/\[60e6, 200e6, 600e6\]/[60e6, 1e300, 600e6]/' "$src/studies/sweep-pads.yaml" >"$tmp/failing.yaml"
"$exe" run "$tmp/failing.yaml" --no-plot --quiet -o "$tmp/failing" 2>"$tmp/err"
st=$?
if [ $st -eq 5 ] && [ -d "$tmp/failing/case-001" ] && [ ! -e "$tmp/failing/case-002" ] \
    && [ -d "$tmp/failing/case-003" ] && grep -q 'case 002' "$tmp/err" \
    && head -1 "$tmp/failing/cases.csv" | grep -q ',error$' \
    && grep -q '^2,0.55,1e300,.*singular' "$tmp/failing/cases.csv" \
    && grep -q '"error"' "$tmp/failing/run.json"; then
    ok "a failing case is reported, the others are written (exit 5)"
else
    bad "failing case: exit $st, $(cat "$tmp/err")"
fi

# a sweep beyond 64 cases is validated up front on a sample (every value of each key once, the
# last and the most expensive case): a combination outside it that the study's rules forbid
# (f_max 500 < f_min 1000, case 41 of 9 x 9) passes check and fails alone when it runs
sed -e 's/f_step: 5/f_step: 290/' "$src/studies/classic.yaml" >"$tmp/combo.yaml"
cat >>"$tmp/combo.yaml" <<'EOF'
sweep:
  analyses.bands.f_max: [3000, 2900, 2800, 2700, 500, 2600, 2500, 2400, 2300]
  analyses.bands.f_min: [10, 20, 30, 40, 1000, 50, 60, 70, 80]
EOF
"$exe" check "$tmp/combo.yaml" >"$tmp/out" 2>&1 && grep -q 'validated 18 of 81 cases' "$tmp/out" \
    && ok "check of an 81-case sweep validates 18 cases up front" || bad "check: $(tail -3 "$tmp/out")"
"$exe" run "$tmp/combo.yaml" --no-plot --quiet -o "$tmp/combo" --jobs 2 2>"$tmp/err"
st=$?
if [ $st -eq 5 ] && [ ! -e "$tmp/combo/case-041" ] && [ -d "$tmp/combo/case-042" ] \
    && [ "$(ls -d "$tmp"/combo/case-* | wc -l)" -eq 80 ] && grep -q 'case 041: .*f_max' "$tmp/err" \
    && grep -q '^41,500,1000,.*must be > f_min' "$tmp/combo/cases.csv"; then
    ok "a case refused when it runs is a failed case, the sweep goes on (exit 5)"
else
    bad "refused case: exit $st, $(cat "$tmp/err")"
fi

# stale results and --force
cp -r "$tmp/j1" "$tmp/stale"
echo "my notes" >"$tmp/stale/notes.txt"
"$exe" run "$src/studies/sweep-pads.yaml" --no-plot --quiet -o "$tmp/stale" 2>"$tmp/err"
st=$?
[ $st -eq 4 ] && grep -q 'results of another study\|did not write' "$tmp/err" \
    && [ -d "$tmp/stale/case-024" ] && ok "a stale folder is refused (exit 4)" \
    || bad "stale folder: exit $st, $(cat "$tmp/err")"
"$exe" run "$src/studies/sweep-pads.yaml" --no-plot --quiet -o "$tmp/stale" --force 2>"$tmp/err"
st=$?
if [ $st -eq 0 ] && [ ! -e "$tmp/stale/case-010" ] && [ -d "$tmp/stale/case-009" ] \
    && [ "$(cat "$tmp/stale/notes.txt")" = "my notes" ]; then
    ok "--force removes floqtrack's stale case folders and keeps the user's file"
else
    bad "--force: exit $st, $(cat "$tmp/err")"
fi

# a locked folder
if command -v flock >/dev/null 2>&1; then
    flock "$tmp/j1/.floqtrack/lock" sleep 3 &
    sleep 0.5
    run -o "$tmp/j1" 2>"$tmp/err"
    st=$?
    wait
    [ $st -eq 4 ] && grep -q 'being written by another floqtrack run' "$tmp/err" \
        && ok "a second writer is refused (exit 4)" || bad "lock: exit $st, $(cat "$tmp/err")"
fi

# links: never written through
mkdir "$tmp/link" "$tmp/elsewhere"
echo victim >"$tmp/victim"
chmod 4755 "$tmp/victim"
ln -s "$tmp/victim" "$tmp/link/bands.csv"
"$exe" run "$src/studies/classic.yaml" --no-plot --quiet -o "$tmp/link" --force 2>"$tmp/err"
st=$?
[ $st -eq 4 ] && [ "$(cat "$tmp/victim")" = victim ] && grep -q 'symbolic link' "$tmp/err" \
    && ok "a file link in the output folder is refused, its target untouched" \
    || bad "file link: exit $st"
cp -r "$tmp/j1" "$tmp/dirlink"
rm -rf "$tmp/dirlink/case-003"
ln -s "$tmp/elsewhere" "$tmp/dirlink/case-003"
run -o "$tmp/dirlink" --force 2>"$tmp/err"
st=$?
[ $st -eq 4 ] && [ -z "$(ls "$tmp/elsewhere")" ] && ok "a folder link is refused, nothing written through it" \
    || bad "folder link: exit $st"
"$exe" run "$src/studies/classic.yaml" --no-plot --quiet -o "$tmp/mode" || bad "classic"
[ "$(stat -c %a "$tmp/mode/bands.csv")" = "$(printf '%o' $((0644 & ~$(umask))))" ] \
    && ok "outputs are 0644 & ~umask" || bad "mode $(stat -c %a "$tmp/mode/bands.csv")"

# orphans of a killed run are cleaned up by the next one
touch "$tmp/mode/bands.csv.Ab12Cd" "$tmp/mode/dispersion.png.XyZ123"
mkdir "$tmp/mode/.floqtrack/tmp-abcdefgh" "$tmp/mode/case-007"
touch "$tmp/mode/.floqtrack/tmp-abcdefgh/bands.csv"
"$exe" run "$src/studies/classic.yaml" --no-plot --quiet -o "$tmp/mode" || bad "classic again"
[ ! -e "$tmp/mode/bands.csv.Ab12Cd" ] && [ ! -e "$tmp/mode/dispersion.png.XyZ123" ] \
    && [ ! -e "$tmp/mode/.floqtrack/tmp-abcdefgh" ] && [ ! -e "$tmp/mode/case-007" ] \
    && ok "temporaries, staging folders and empty case folders of a killed run are removed" \
    || bad "orphans left: $(ls -a "$tmp/mode" "$tmp/mode/.floqtrack")"

# a truncated plot (gnuplot exits 0 on a failed write) is not committed
mkdir "$tmp/bin"
cat >"$tmp/bin/gnuplot" <<'EOF'
#!/bin/sh
out=$(printenv FT_PLOT_OUTFILE)
printf '<?xml version="1.0"?>\n<svg width="10"><g><path d="M0 0' >"$out"
exit 0
EOF
chmod +x "$tmp/bin/gnuplot"
PATH="$tmp/bin:$PATH" "$exe" run "$src/studies/classic.yaml" --quiet -o "$tmp/plot" 2>"$tmp/err"
st=$?
[ $st -eq 3 ] && [ -s "$tmp/plot/bands.csv" ] && [ ! -e "$tmp/plot/dispersion.svg" ] \
    && [ ! -e "$tmp/plot/dispersion.png" ] && grep -q 'truncated\|not a PNG' "$tmp/err" \
    && ok "a truncated plot is not committed (exit 3), the tables are" \
    || bad "truncated plot: exit $st, $(cat "$tmp/err")"

# a full disk: the old output stays as it was
mkdir "$tmp/small"
if mount -t tmpfs -o size=160k tmpfs "$tmp/small" 2>/dev/null; then
    "$exe" run "$src/studies/classic.yaml" --no-plot --quiet -o "$tmp/small/out" || bad "small"
    sums "$tmp/small/out" >"$tmp/before"
    "$exe" run "$src/studies/classic.yaml" --no-plot --quiet -o "$tmp/small/out" \
        --set analyses.bands.f_step=2 2>"$tmp/err"
    st=$?
    sums "$tmp/small/out" >"$tmp/after"
    [ $st -eq 4 ] && cmp -s "$tmp/before" "$tmp/after" && grep -q 'No space' "$tmp/err" \
        && [ "$(ls "$tmp/small/out/.floqtrack")" = "$(printf 'lock\nmanifest')" ] \
        && ok "a full disk leaves the old output intact and says so (exit 4)" \
        || bad "full disk: exit $st, $(cat "$tmp/err")"
    umount "$tmp/small"
else
    echo "skip full disk (cannot mount a tmpfs here)"
fi

# two concurrent runs cannot mix
for i in 1 2 3; do
    run -o "$tmp/conc" --force 2>"$tmp/e1" & p1=$!
    "$exe" run "$tmp/slow.yaml" --no-plot --quiet -o "$tmp/conc" --force 2>"$tmp/e2" & p2=$!
    wait $p1; s1=$?
    wait $p2; s2=$?
    if [ $s1 -eq 0 ] && [ $s2 -eq 0 ]; then :; # one after the other: fine
    elif [ $s1 -ne 4 ] && [ $s2 -ne 4 ]; then bad "concurrent runs: exits $s1 $s2"; fi
done
same "$tmp/conc" "$tmp/conc" "concurrent runs" >/dev/null
if [ -e "$tmp/conc/cases.csv" ]; then
    h=$(sha256sum <"$tmp/conc/cases.csv")
    [ "$h" = "$(sha256sum <"$tmp/j1/cases.csv")" ] || [ "$h" = "$(sha256sum <"$tmp/full/cases.csv")" ] \
        && ok "concurrent runs: the folder holds one run's complete output" || bad "mixed output"
fi

[ $fail -eq 0 ] && echo "scale: all checks passed"
exit $fail
