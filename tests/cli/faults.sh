#!/bin/sh
# Fault tests (issue 10, "checks that stay"), end to end through the CLI, on a single case with
# plots (tables, run.json, SVG and PNG: every kind of file floqtrack writes):
#  * kill -9 at 8 spread-out moments of a run over an older complete output (computing, writing,
#    plotting, committing): the folder then holds the old complete output or the new one, never
#    a mix, a truncated file or a file outside floqtrack's private .floqtrack/ (a commit that
#    was cut short is rolled forward by the next run, which also removes what the kill left);
#  * a full disk at many points (tmpfs of growing sizes, as root): every run either writes the
#    whole output (exit 0) or says "No space", exits 4 and leaves the old output as it was, with
#    nothing of its own left behind (tests/cli/scale.sh has one size, without plots); the same
#    for a sweep's summary and its plot (exit 4, never 3: a plot cut short by the disk is an
#    I/O failure, not a failed plot);
#  * two runs into one folder at the same moment: one is refused (exit 4) or they follow each
#    other; the folder holds one run's complete output.
# scale.sh covers the kill of a sweep between case folders and --resume.
# Usage: faults.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
. "$src/tests/cli/common.sh"
trap 'umount "$tmp/disk" 2>/dev/null; rm -rf "$tmp"' EXIT HUP INT TERM
study=$src/studies/classic.yaml
# old and new outputs differ in every table (another frequency step)
old() { "$exe" run "$study" --quiet -o "$1" "$@"; }
new_args="--set analyses.bands.f_step=7"
# the state of a folder: its file names (outside .floqtrack) and the hashes of its tables
state() { (cd "$1" && find . -path ./.floqtrack -prune -o -print | sort && \
           find . -path ./.floqtrack -prune -o -name '*.csv' -print | sort | xargs sha256sum); }
# every plot complete (the SVG closed, the PNG ending with its IEND chunk)
plots_whole() {
    for f in "$1"/*.svg; do [ -e "$f" ] || continue; tail -c 16 "$f" | grep -q '</svg>' || return 1; done
    for f in "$1"/*.png; do
        [ -e "$f" ] || continue
        [ "$(tail -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = "49454e44ae426082" ] || return 1
    done
}
# nothing of floqtrack's outside .floqtrack but result files; in it only lock, manifest (and
# after a kill, the staging it will clean up)
no_orphans() {
    [ -z "$(cd "$1" && find . -path ./.floqtrack -prune -o -type f -name '*.*.??????' -print)" ] &&
        [ "$(ls "$1/.floqtrack")" = "$(printf 'lock\nmanifest')" ]
}

"$exe" run "$study" --quiet -o "$tmp/ref-old" || bad "reference old run: exit $?"
# shellcheck disable=SC2086
"$exe" run "$study" --quiet -o "$tmp/ref-new" $new_args || bad "reference new run: exit $?"
state "$tmp/ref-old" >"$tmp/old.state"
state "$tmp/ref-new" >"$tmp/new.state"
cmp -s "$tmp/old.state" "$tmp/new.state" && bad "old and new outputs do not differ"

# ---- kill -9 at spread-out moments ----------------------------------------------------------
# the run to kill: the new study over a copy of the old output (timed as it is killed)
rm -rf "$tmp/k"
cp -a "$tmp/ref-old" "$tmp/k"
t0=$(date +%s%N)
# shellcheck disable=SC2086
"$exe" run "$study" --quiet -o "$tmp/k" --force $new_args || bad "timed run"
t1=$(date +%s%N)
dur=$(( (t1 - t0) / 1000 ))   # microseconds
kills=${FT_FAULT_KILLS:-8}
mixed=0 left=0 seen_old=0 seen_new=0 seen_mid=0
k=0 scale=12
while [ $k -lt $kills ] || { [ $seen_new -eq 0 ] && [ $k -lt $((kills + 6)) ]; }; do
    rm -rf "$tmp/k"
    cp -a "$tmp/ref-old" "$tmp/k"
    # shellcheck disable=SC2086
    "$exe" run "$study" --quiet -o "$tmp/k" --force $new_args 2>/dev/null &
    pid=$!
    # moments spread over the whole run, the last one 1.2 times its duration; if the machine
    # is slower now and no kill came late enough, later ones wait longer
    [ $k -ge $kills ] && scale=$((scale * 2))
    sleep "$(awk -v d="$dur" -v k="$k" -v n="$kills" -v s="$scale" \
        'BEGIN { if (k >= n) k = n - 1; printf "%.6f", d * s / 10 * k / (n - 1) / 1e6 }')"
    kill -9 $pid 2>/dev/null
    wait $pid 2>/dev/null
    state "$tmp/k" >"$tmp/k.state"
    if cmp -s "$tmp/k.state" "$tmp/old.state"; then
        seen_old=$((seen_old + 1))
    elif cmp -s "$tmp/k.state" "$tmp/new.state"; then
        seen_new=$((seen_new + 1))
    elif [ -e "$tmp/k/.floqtrack/journal" ]; then
        seen_mid=$((seen_mid + 1)) # a commit cut short: the next run must finish it
    else
        mixed=1
        echo "after a kill at $k/$kills: neither the old nor the new output:"
        diff "$tmp/old.state" "$tmp/k.state" | head -8
    fi
    plots_whole "$tmp/k" || { mixed=1; echo "after a kill at $k/$kills: a truncated plot"; }
    # the next run (the same study) rolls forward, cleans up and leaves the new output
    # shellcheck disable=SC2086
    "$exe" run "$study" --quiet -o "$tmp/k" --force $new_args 2>"$tmp/err" \
        || { left=1; echo "run after the kill: $(cat "$tmp/err")"; }
    state "$tmp/k" >"$tmp/k.state"
    cmp -s "$tmp/k.state" "$tmp/new.state" && no_orphans "$tmp/k" && plots_whole "$tmp/k" \
        || { left=1; echo "after the kill at $k/$kills and a new run: $(ls -a "$tmp/k" "$tmp/k/.floqtrack")"; }
    k=$((k + 1))
done
[ $mixed = 0 ] && ok "kill -9 at $k moments: old output $seen_old, new $seen_new, commit cut short $seen_mid times; never a mix or a truncated file" \
    || bad "kill -9: a mixed or truncated output"
[ $left = 0 ] && ok "after each kill the next run leaves the complete new output and no orphan" \
    || bad "kill -9: orphans or a wrong output after the next run"
[ $seen_old -ge 1 ] && [ $seen_new -ge 1 ] || bad "the kills did not span the run (old $seen_old, new $seen_new)"

# ---- a commit cut short at each of its steps (commit.c, ft__outdir_commit_top) -----------
# Built by hand from the two reference outputs: OUT holds the old output and in .floqtrack the
# new files staged (tmp-cut), manifest.new, and the journal (after the commit point, with
# MOVED of the files already renamed) or only journal.new (before it). MOVED "odd": the
# renames are made at once (commit.c), so any of them may be done when the run is killed: here
# the manifest's and every other file's. A user's file makes the next run refuse the folder,
# after its open has rolled the commit forward (or back).
cut_commit() { # MOVED JOURNAL_NAME -> $tmp/cut
    rm -rf "$tmp/cut"
    cp -a "$tmp/ref-old" "$tmp/cut"
    mkdir "$tmp/cut/.floqtrack/tmp-cut"
    if [ "$1" = odd ]; then cp "$tmp/ref-new/.floqtrack/manifest" "$tmp/cut/.floqtrack/manifest"
    else cp "$tmp/ref-new/.floqtrack/manifest" "$tmp/cut/.floqtrack/manifest.new"; fi
    { echo "stage tmp-cut"; echo manifest; } >"$tmp/cut/.floqtrack/$2"
    i=0
    for f in $(cd "$tmp/ref-new" && ls); do
        echo "file $f" >>"$tmp/cut/.floqtrack/$2"
        if { [ "$1" = odd ] && [ $((i % 2)) = 1 ]; } || { [ "$1" != odd ] && [ $i -lt "$1" ]; }
        then cp -p "$tmp/ref-new/$f" "$tmp/cut/$f"
        else cp -p "$tmp/ref-new/$f" "$tmp/cut/.floqtrack/tmp-cut/$f"; fi
        i=$((i + 1))
    done
    echo "notes" >"$tmp/cut/user-notes.txt"
    "$exe" run "$study" --quiet -o "$tmp/cut" >/dev/null 2>&1 && return 1
    rm "$tmp/cut/user-notes.txt"
    [ "$(ls -A "$tmp/cut/.floqtrack")" = "$(printf 'lock\nmanifest')" ]
}
cutbad=0
for moved in 0 2 99 odd; do
    cut_commit $moved journal && state "$tmp/cut" | cmp -s - "$tmp/new.state" \
        && cmp -s "$tmp/cut/.floqtrack/manifest" "$tmp/ref-new/.floqtrack/manifest" \
        || { cutbad=1; echo "a commit cut after the commit point ($moved renamed) not finished"; }
done
cut_commit 0 journal.new && state "$tmp/cut" | cmp -s - "$tmp/old.state" \
    && cmp -s "$tmp/cut/.floqtrack/manifest" "$tmp/ref-old/.floqtrack/manifest" \
    || { cutbad=1; echo "a commit cut before the commit point not undone"; }
# a completed commit whose journal outlived it (its staging folder gone): nothing is removed
cp -a "$tmp/ref-old" "$tmp/done"
printf 'stage tmp-gone\nmanifest\nremove bands.csv\n' >"$tmp/done/.floqtrack/journal"
echo "notes" >"$tmp/done/user-notes.txt"
"$exe" run "$study" --quiet -o "$tmp/done" >/dev/null 2>&1
rm "$tmp/done/user-notes.txt"
state "$tmp/done" | cmp -s - "$tmp/old.state" && [ ! -e "$tmp/done/.floqtrack/journal" ] \
    || { cutbad=1; echo "the journal of a completed commit changed the folder"; }
[ $cutbad = 0 ] && ok "a commit cut short is finished after its commit point (0, 2, every other, all files renamed) and undone before it; a completed commit's journal changes nothing" \
    || bad "a commit cut short at a given step"

# ---- a full disk at many points -------------------------------------------------------------
# A 1 MiB tmpfs (as root) and a filler file that leaves free only so much room: from 8 KiB to
# more than a whole output, so that the disk fills while the tables, run.json, each plot, the
# manifest are written, or not at all.
mkdir "$tmp/disk"
if mount -t tmpfs -o size=1m tmpfs "$tmp/disk" 2>/dev/null; then
    need=$(du -sk "$tmp/ref-new" | cut -f1)
    full=0 nsizes=0 nfull=0 s=8
    fill() { # leave $1 KiB free
        rm -f "$tmp/disk/fill"
        avail=$(df -k --output=avail "$tmp/disk" | tail -1)
        [ "$avail" -gt "$1" ] && dd if=/dev/zero of="$tmp/disk/fill" bs=1k count=$((avail - $1)) 2>/dev/null
        true
    }
    while [ $s -le $((need + 64)) ]; do
        nsizes=$((nsizes + 1))
        # over the old complete output: the old output stays as it was, or the new is whole
        rm -rf "$tmp/disk/out" "$tmp/disk/fill"
        cp -a "$tmp/ref-old" "$tmp/disk/out"
        fill $s
        # shellcheck disable=SC2086
        "$exe" run "$study" --quiet -o "$tmp/disk/out" --force $new_args 2>"$tmp/err"
        st=$?
        state "$tmp/disk/out" >"$tmp/d.state"
        if [ $st -eq 0 ]; then
            cmp -s "$tmp/d.state" "$tmp/new.state" && plots_whole "$tmp/disk/out" \
                || { full=1; echo "${s}k free over the old output: exit 0, incomplete"; }
        else
            nfull=$((nfull + 1))
            [ $st -eq 4 ] && grep -q 'No space' "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ] \
                && cmp -s "$tmp/d.state" "$tmp/old.state" && plots_whole "$tmp/disk/out" \
                && no_orphans "$tmp/disk/out" \
                || { full=1; echo "${s}k free over the old output: exit $st: $(cat "$tmp/err")"
                     diff "$tmp/old.state" "$tmp/d.state" | head -5; ls -a "$tmp/disk/out/.floqtrack"; }
        fi
        # into a new folder: complete, or no folder left
        rm -rf "$tmp/disk/out"
        fill $s
        "$exe" run "$study" --quiet -o "$tmp/disk/out" 2>"$tmp/err"
        st=$?
        if [ $st -eq 0 ]; then
            state "$tmp/disk/out" | cmp -s - "$tmp/old.state" && plots_whole "$tmp/disk/out" \
                || { full=1; echo "${s}k free, new folder: exit 0 with an incomplete output"; }
        else
            [ $st -eq 4 ] && grep -q 'No space' "$tmp/err" && [ ! -e "$tmp/disk/out" ] \
                || { full=1; echo "${s}k free, new folder: exit $st: $(cat "$tmp/err"); left: $(find "$tmp/disk/out" 2>/dev/null)"; }
        fi
        s=$((s + (need + 64) / 7))
    done
    [ $full = 0 ] && [ $nfull -ge 3 ] \
        && ok "a full disk at $nsizes points ($nfull too small): the old output intact or the new one complete; one line 'No space', exit 4, nothing left behind" \
        || bad "full disk ($nfull of $nsizes sizes too small)"
    # A sweep's summary (cases.csv, its plot, run.json, report.html) on a full disk: --resume
    # over the complete output runs no case and writes the summary alone, so the disk fills
    # while the summary's plot is rendered or committed (24 - 56 KiB free on tmpfs: the plot;
    # 8 and 72 KiB: report.html); exit 4, one 'No space' line, the old output as it was.
    rm -rf "$tmp/disk/out" "$tmp/disk/fill"
    sweep='sweep={support.pad.stiffness: [1.2e8, 2.4e8]}'
    "$exe" run "$study" --quiet -o "$tmp/disk/out" --set "$sweep" || bad "sweep: exit $?"
    state "$tmp/disk/out" >"$tmp/s.state"
    full=0 plots=0
    for s in 8 24 40 56 72 88 120; do
        fill $s
        "$exe" run "$study" --quiet -o "$tmp/disk/out" --resume --set "$sweep" 2>"$tmp/err"
        st=$?
        grep -q 'cannot write the plots' "$tmp/err" && plots=$((plots + 1))
        state "$tmp/disk/out" | cmp -s - "$tmp/s.state" && plots_whole "$tmp/disk/out" \
            && no_orphans "$tmp/disk/out" && { [ $st -eq 0 ] || { [ $st -eq 4 ] \
            && grep -q 'No space' "$tmp/err" && [ "$(wc -l <"$tmp/err")" -eq 1 ]; }; } \
            || { full=1; echo "sweep summary, ${s}k free: exit $st: $(cat "$tmp/err")"; }
    done
    rm -f "$tmp/disk/fill"
    umount "$tmp/disk"
    [ $full = 0 ] && [ $plots -ge 1 ] \
        && ok "a full disk at a sweep's summary ($plots times at its plot): exit 4, one 'No space' line, the old output intact" \
        || bad "full disk at a sweep's summary (at its plot $plots times)"
else
    echo "skip full disk (cannot mount a tmpfs here: needs root)"
fi

# ---- two runs into one folder at the same moment --------------------------------------------
mixed=0
for i in 1 2 3 4; do
    rm -rf "$tmp/c"
    "$exe" run "$study" --quiet -o "$tmp/c" 2>"$tmp/e1" & p1=$!
    # shellcheck disable=SC2086
    "$exe" run "$study" --quiet -o "$tmp/c" --force $new_args 2>"$tmp/e2" & p2=$!
    wait $p1; s1=$?
    wait $p2; s2=$?
    state "$tmp/c" >"$tmp/c.state"
    if ! cmp -s "$tmp/c.state" "$tmp/old.state" && ! cmp -s "$tmp/c.state" "$tmp/new.state"; then
        mixed=1; echo "concurrent runs (exits $s1 $s2): a mixed folder"
    fi
    for s in $s1 $s2; do [ "$s" -eq 0 ] || [ "$s" -eq 4 ] || { mixed=1; echo "exit $s"; }; done
    if [ $s1 -eq 4 ]; then grep -q 'another floqtrack run\|another study\|did not write' "$tmp/e1" || { mixed=1; cat "$tmp/e1"; }; fi
done
[ $mixed = 0 ] && ok "two concurrent runs: one refused or one after the other, never a mix" \
    || bad "concurrent runs"

[ $fail -eq 0 ] && echo "faults: all checks passed"
exit $fail
