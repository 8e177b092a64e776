#!/bin/sh
# The reproducers of issue 10, as given there, through the CLI: each must end within its time
# limit (no hang, no crash), exit 2 with one line on stderr that escapes every control
# character, and write no output folder. (The library-level tests of the same inputs are in
# tests/study/test_hardening.c; the output-integrity ones in scale.sh and faults.sh.)
# Usage: reproducers.sh FLOQTRACK SOURCE_DIR
set -u
# $out is split on purpose (no spaces in the temporary folder)
# shellcheck disable=SC2086
exe=$1
src=$2
. "$src/tests/cli/common.sh"
trap 'rm -rf "$tmp"' EXIT HUP INT TERM
n=0
esc=$(printf '\033')
cr=$(printf '\r')
# expect WHAT TEXT CMD...: exit 2 (or $want) within 60 s, one line holding TEXT, no ESC or CR, no folder
expect() {
    what=$1 text=$2
    shift 2
    n=$((n + 1))
    rm -rf "$tmp/out"
    timeout 60 "$@" >"$tmp/stdout" 2>"$tmp/err"
    st=$?
    if [ $st -ne "${want:-2}" ] || [ "$(wc -l <"$tmp/err")" -ne 1 ] || ! grep -qF -- "$text" "$tmp/err" \
        || grep -q "$esc\|$cr" "$tmp/err" || [ -e "$tmp/out" ]; then
        echo "FAIL $what: exit $st (124: timed out), stderr:"
        cat "$tmp/err"
        fail=1
    else
        printf 'ok   %s: %s\n' "$what" "$(cut -c1-150 "$tmp/err")"
    fi
}
corr=$src/studies/corrugation.yaml
# a run into $tmp/out (arguments before the study's name go after it)
out="-o $tmp/out --no-plot --quiet"
# 1. sizes of the time-domain plan
expect "f_max 1e300" "f_max" "$exe" run "$corr" $out --set analyses.time_domain.f_max=1e300
expect "hertz_constant 1e70" "at most 1e+06 Hz" "$exe" run "$corr" $out --set analyses.time_domain.vehicle.hertz_constant=1e70
expect "wheel_mass 1e-100" "at most 1e+06 Hz" "$exe" run "$corr" $out --set analyses.time_domain.vehicle.wheel_mass=1e-100
expect "track_length 1.1e6" "track_length" "$exe" run "$corr" $out --set analyses.time_domain.track_length=1.1e6
# 2. a sweep key path of 400,000 parts (in the file: an argument that long exceeds the kernel's
#    128 KiB per argument)
{ cat "$src/studies/classic.yaml"; printf 'sweep:\n  '; awk 'BEGIN { for (i = 1; i < 400000; i++) printf "a."; print "a: [1, 2]" }'; } >"$tmp/deep.yaml"
expect "sweep key path of 400,000 parts" "key path too deep" "$exe" run "$tmp/deep.yaml" $out
awk 'BEGIN { for (i = 1; i < 20000; i++) printf "a."; print "a=1" }' >"$tmp/deep.arg"
expect "--set key path of 20,000 parts" "key path too deep" "$exe" run "$src/studies/classic.yaml" $out --set "$(cat "$tmp/deep.arg")"
# 3. a directive with invalid UTF-8 (libfyaml looped), NUL bytes
printf '%%\377' >"$tmp/h.yaml"
expect "'%\\xff' as a study file (check)" "yaml directive" "$exe" check "$tmp/h.yaml"
expect "'%\\xff' as a study file (run)" "yaml directive" "$exe" run "$tmp/h.yaml" $out
expect "--set title=%\\xbb" "yaml directive" "$exe" check "$src/studies/classic.yaml" --set "$(printf 'title=%%\273')"
{ cat "$src/studies/classic.yaml"; printf '\000garbage\377\n'; } >"$tmp/nul.yaml"
expect "classic.yaml + NUL + garbage" "NUL byte" "$exe" check "$tmp/nul.yaml"
# 4. special files as data files
mkfifo "$tmp/fifo.csv"
sed -e 's|kind: corrugation, amplitude: 1.0e-5, wavelength: 0.05|kind: measured, file: fifo.csv|' \
    "$corr" >"$tmp/fifo.yaml"
expect "a FIFO as the profile (check)" "a FIFO" "$exe" check "$tmp/fifo.yaml"
sed -e 's|fifo.csv|/dev/zero|' "$tmp/fifo.yaml" >"$tmp/zero.yaml"
expect "/dev/zero as the profile (run)" "a character device" "$exe" run "$tmp/zero.yaml" $out
sed -e 's|file: data/hammer-support.csv|file: /dev/zero|' "$src/studies/fit-receptance.yaml" >"$tmp/fitzero.yaml"
expect "/dev/zero as measured data" "a character device" "$exe" check "$tmp/fitzero.yaml"
# 12. one line, safe to print; a data file's excerpt is short
sed -e 's|beam: timoshenko|beam: "timo\\nshenko"|' "$src/studies/classic.yaml" >"$tmp/nl.yaml"
expect 'beam: "timo\nshenko"' 'timo\nshenko' "$exe" check "$tmp/nl.yaml"
sed -e 's|beam: timoshenko|beam: "\\e]0;owned\\a\\e[31m"|' "$src/studies/classic.yaml" >"$tmp/osc.yaml"
expect "ESC/OSC in a study" '\x1b]0;owned\x07' "$exe" check "$tmp/osc.yaml"
printf 'x_m,z_m\nroot:x:0:0:secret-password-of-root:/root:/bin/bash\n' >"$tmp/passwd.csv"
sed -e 's|fifo.csv|passwd.csv|' "$tmp/fifo.yaml" >"$tmp/passwd.yaml"
expect "a password file as the profile" '(got "root:x:0:0:secre...")' "$exe" run "$tmp/passwd.yaml" $out
grep -q password "$tmp/err" && { echo "FAIL the password reached the message"; fail=1; }
# a data file's name with printf conversions, quoted in a message check builds at its key
# (ft_study_plan_key_diag took the message as a format: %n crashed check, exit 139)
printf 'x_m,z_m\nabc,def\n' >"$tmp/p%s%s%s%s%s%s%s%s%n.csv"
sed -e 's|fifo.csv|"p%s%s%s%s%s%s%s%s%n.csv"|' "$tmp/fifo.yaml" >"$tmp/pct.yaml"
expect "printf conversions in a profile's name" 'p%s%s%s%s%s%s%s%s%n.csv:2:1' "$exe" check "$tmp/pct.yaml"
mkdir "$tmp/root"
sed -e 's|passwd.csv|../passwd.csv|' "$tmp/passwd.yaml" >"$tmp/root/s.yaml"
expect "--data-root: a profile outside it" "outside the data root" \
    "$exe" check "$tmp/root/s.yaml" --data-root "$tmp/root"
sed -e 's|file: data/hammer-support.csv|file: /etc/passwd|' "$src/studies/fit-receptance.yaml" >"$tmp/root/fit.yaml"
expect "--data-root: measured data outside it" "fit.measured[0].file: the measured data /etc/passwd is outside" \
    "$exe" check "$tmp/root/fit.yaml" --data-root "$tmp/root"
expect "--data-root that does not exist" "cannot resolve" \
    "$exe" check "$src/studies/classic.yaml" --data-root "$tmp/none"
"$exe" check "$src/studies/fit-receptance.yaml" --data-root "$src/studies" >/dev/null 2>"$tmp/err" \
    && echo "ok   --data-root: the shipped fit study reads its data inside studies/" \
    || { echo "FAIL --data-root studies/: $(cat "$tmp/err")"; fail=1; }
# the CLI's own messages quote the command line: a study or folder name with ESC, an option
expect "ESC in the study's name" 'a\x1b]0;x\x07.yaml' "$exe" check "$tmp/$(printf 'a\033]0;x\007.yaml')"
expect "ESC in an unknown option" '\x1b[31m' "$exe" check "$src/studies/classic.yaml" "$(printf -- '-x\033[31m')"
want=4 expect "ESC in the output folder's name (an I/O failure)" '\x1b[31m' "$exe" run "$src/studies/classic.yaml" --no-plot -o "/proc/$(printf 'x\033[31m')/y"
[ $fail -eq 0 ] && echo "reproducers: all $n passed"
exit $fail
