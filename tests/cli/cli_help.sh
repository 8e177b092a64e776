#!/bin/sh
# The command line as a new user meets it: per-command help, -V, an unknown command, --opt=value,
# the man page (renders without warnings, names every option of the help), bash completion,
# exit status 3 and run.json when a plot fails.
# Usage: cli_help.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
. "$src/tests/cli/common.sh"
for c in run check merge figures; do
    "$exe" "$c" --help >"$tmp/h" 2>&1 || no "$c --help exits $?"
    grep -q "^usage: floqtrack $c" "$tmp/h" || no "$c --help: $(head -1 "$tmp/h")"
    "$exe" help "$c" | cmp -s - "$tmp/h" || no "help $c differs from $c --help"
done
"$exe" run --help | grep -q '^examples:' || no "run --help has no examples"
"$exe" check --help | grep -q '^examples:' || no "check --help has no examples"
[ "$("$exe" -V)" = "$("$exe" --version)" ] || no "-V"
"$exe" -V | grep -q '^floqtrack [0-9]' || no "-V prints $("$exe" -V)"
"$exe" frobnicate >"$tmp/o" 2>&1
[ $? = 2 ] || no "an unknown command exits 2"
grep -q "unknown command 'frobnicate'" "$tmp/o" || no "unknown command: $(head -1 "$tmp/o")"
"$exe" run --frobnicate x 2>"$tmp/o"
[ $? = 2 ] && grep -q 'unknown option --frobnicate' "$tmp/o" || no "unknown option: $(cat "$tmp/o")"
# --set=k=v and --set k v mean the same; check says "1 support body"
"$exe" check "$src/studies/classic.yaml" --set=layout.spacing=0.65 >"$tmp/a" || no "--set=k=v refused"
"$exe" check "$src/studies/classic.yaml" --set layout.spacing=0.65 >"$tmp/b" || no "--set k=v refused"
cmp -s "$tmp/a" "$tmp/b" || no "--set=k=v differs from --set k=v"
grep -q 'period 0.65 m, 1 support body$' "$tmp/a" || no "check: $(head -1 "$tmp/a")"
"$exe" check "$src/studies/classic.yaml" --set= 2>/dev/null && no "--set= accepted"
# the man page: renders without warnings and names every option the help lists
if command -v groff >/dev/null 2>&1; then
    groff -man -Tutf8 -ww -z "$src/src/cli/floqtrack.1" 2>"$tmp/w"
    [ -s "$tmp/w" ] && no "man page warnings: $(head -3 "$tmp/w")"
fi
for opt in $("$exe" run --help | grep -o -- '--[a-z][a-z-]*' | sort -u); do
    grep -q -- "$(echo "$opt" | sed 's/-/\\\\-/g')" "$src/src/cli/floqtrack.1" || no "man page lacks $opt"
done
# bash completion
if command -v bash >/dev/null 2>&1; then
    comp() { bash -c ". '$src/src/cli/floqtrack.bash-completion'; COMP_WORDS=($1); COMP_CWORD=$2; _floqtrack; echo \"\${COMPREPLY[*]}\""; }
    [ "$(comp 'floqtrack ru' 1)" = run ] || no "completion of 'ru': $(comp 'floqtrack ru' 1)"
    [ "$(comp 'floqtrack run --no' 2)" = --no-plot ] || no "completion of 'run --no': $(comp 'floqtrack run --no' 2)"
    comp "floqtrack check --s" 2 | grep -q -- --set || no "completion of 'check --s'"
fi
# a plot that fails: exit status 3, the results written, run.json says which
if command -v gnuplot >/dev/null 2>&1; then
    mkdir "$tmp/plots"
    cp "$src/plots/"*.gp "$tmp/plots/"
    echo 'this is not gnuplot' >"$tmp/plots/dispersion.gp"
    FLOQTRACK_PLOTS_DIR="$tmp/plots" "$exe" run "$src/studies/classic.yaml" -o "$tmp/out" --quiet 2>"$tmp/err"
    rc=$?
    [ $rc = 3 ] || no "a failed plot exits $rc, not 3"
    [ -s "$tmp/out/bands.csv" ] || no "a failed plot left no tables"
    tr -d ' \n' <"$tmp/out/run.json" | grep -q '"failed":\["dispersion"\]' ||
        no "run.json does not list the failed plot"
fi
[ $fail = 0 ] && echo "cli_help: all ok"
exit $fail
