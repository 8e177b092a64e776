#!/bin/sh
# An optimisation in every case of a sweep: the classic Euler-Bernoulli spacing whose
# pinned-pinned frequency is 1000 Hz, for two rail masses; each case's optimum (run.json
# "optimise"."optimum") is the closed form L = sqrt(pi / (2 f) sqrt(EI / m)) to 1e-9 (the
# search's tolerance 1e-12 in normalised coordinates), and cases.csv lists both.
# Usage: sweep_optimise.sh FLOQTRACK
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cat >"$tmp/study.yaml" <<'YAML'
title: sweep of optimisations
rail: {beam: euler-bernoulli, E: 2.1e11, I: 3.055e-5, mass: 60}
support:
  pad: {stiffness: 120e6, loss_factor: 0.25}
  sleeper: {mass: 140}
  ballast: {stiffness: 50e6, loss_factor: 1.0}
layout: {kind: classic, spacing: 0.6}
optimise:
  variables: {layout.spacing: [0.4, 0.9]}
  objective: {target: track.pinned_pinned_hz, value: 1000}
  xtol_rel: 1e-12
sweep:
  rail.mass: [50, 70]
YAML
"$1" run "$tmp/study.yaml" -o "$tmp/out" --no-plot --quiet || { echo "FAIL run: exit $?"; exit 1; }
fail=0
for c in 1 2; do
    m=$([ $c = 1 ] && echo 50 || echo 70)
    L=$(sed -n '/"optimum"/,/}/s/.*"layout.spacing": *\([0-9.eE+-]*\).*/\1/p' "$tmp/out/case-00$c/run.json" | head -n 1)
    awk -v L="$L" -v m="$m" -v c="$c" 'BEGIN {
        ref = sqrt(3.14159265358979324 / 2000 * sqrt(2.1e11 * 3.055e-5 / m)); e = (L - ref) / ref
        ok = L != "" && e < 1e-9 && e > -1e-9
        printf "%s case %d (rail mass %g kg/m): spacing %s, closed form %.15g, rel err %.2e\n", ok ? "ok  " : "FAIL", c, m, L, ref, e
        exit !ok }' || fail=1
done
[ "$(wc -l <"$tmp/out/cases.csv")" = 3 ] || { echo "FAIL cases.csv has not 2 cases"; fail=1; }
exit $fail
