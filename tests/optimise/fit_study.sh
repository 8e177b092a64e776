#!/bin/sh
# studies/fit-receptance.yaml through the CLI: the calibration recovers the parameters the
# synthetic measurement was made with (studies/data/README.md: the inputs of the generator, not
# results) within three of its reported standard errors, none at a bound, and writes every
# output it promises. Usage: fit_study.sh FLOQTRACK SOURCE_DIR
set -u
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$1" run "$2/studies/fit-receptance.yaml" -o "$tmp/out" --no-plot --quiet || { echo "FAIL run"; exit 1; }
fail=0
for f in fit_parameters.csv fit_correlation.csv fit_residuals.csv fit_history.csv optimum.yaml \
         run.json optimum/receptance.csv optimum/run.json; do
    [ -s "$tmp/out/$f" ] || { echo "FAIL $f missing"; fail=1; }
done
awk -F, -v fail=0 '
    BEGIN { t["support.pad.stiffness"] = 180e6; t["support.pad.loss_factor"] = 0.3;
            t["support.ballast.stiffness"] = 80e6; t["support.ballast.loss_factor"] = 0.8;
            t["support.sleeper.mass"] = 150 }
    NR > 1 { z = ($2 - t[$1]) / $3; n++
             ok = ($3 > 0) && (z < 3) && (z > -3) && ($6 == 0)
             printf "%s %-28s %.6g +- %.3g (truth %g, z = %+.2f)\n", ok ? "ok  " : "FAIL", $1, $2, $3, t[$1], z
             if (!ok) fail = 1 }
    END { if (n != 5) { print "FAIL expected 5 parameters"; fail = 1 }; exit fail }' \
    "$tmp/out/fit_parameters.csv" || fail=1
# the optimum is a runnable study: optimum.yaml runs as it is
"$1" check "$tmp/out/optimum.yaml" --quiet || { echo "FAIL optimum.yaml does not load"; fail=1; }
exit $fail
