#!/bin/sh
# The gallery of the seed papers' results (studies/seeds/, docs/validation.md): the trend each
# published result shows, asserted on the tables the gallery studies wrote. Called by
# run_studies.sh with the folder holding one output folder per gallery study.
# Usage: seed_trends.sh OUT
set -u
out=$1
fail=0
no() { echo "FAIL seeds: $*"; fail=1; }
# column NAME of cases.csv (by header), all rows
col() { awk -F, -v n="$2" 'NR==1{for(i=1;i<=NF;i++) if($i==n) c=i; next} {print $c}' "$1"; }
# is the list on stdin strictly increasing / decreasing?
increasing() { awk 'NR>1 && $1 <= p {bad=1} {p=$1} END{exit bad}'; }
decreasing() { awk 'NR>1 && $1 >= p {bad=1} {p=$1} END{exit bad}'; }
row() { sed -n "$2p" "$1"; }

# ---- seed 001, Fig. 6: the contact force grows with the depth of the dip, for both shapes and
# both positions; the bimodal dip gives the larger force at 0.5 mm; the position matters less
# than the shape (cases: kind x start x depth, depth fastest)
c=$out/001-contact-vs-depth/cases.csv
col "$c" time_domain.f_max_n >"$out/f1"
for k in 0 1 2 3; do
    sed -n "$((3 * k + 1)),$((3 * k + 3))p" "$out/f1" | increasing || no "001: f_max not increasing with depth (group $((k + 1)))"
done
u_above=$(row "$out/f1" 3); u_mid=$(row "$out/f1" 6); b_above=$(row "$out/f1" 9); b_mid=$(row "$out/f1" 12)
awk -v u="$u_above" -v b="$b_above" 'BEGIN{exit !(b > u)}' || no "001: bimodal not above unimodal at 0.5 mm above S3"
awk -v u="$u_mid" -v b="$b_mid" 'BEGIN{exit !(b > u)}' || no "001: bimodal not above unimodal at 0.5 mm at mid-span"
# the published 82.6 (unimodal, 0.1 mm) and 101.1 kN (0.5 mm) above S3: within 10 %
awk -v a="$(row "$out/f1" 1)" -v b="$u_above" 'BEGIN{exit !(a > 0.9 * 82.6e3 && a < 1.1 * 82.6e3 && b > 0.9 * 101.1e3 && b < 1.1 * 101.1e3)}' ||
    no "001: unimodal above S3 not within 10 % of 82.6 and 101.1 kN"

# ---- seed 001, Table 1 and Fig. 16: hanging sleepers raise the largest contact force at every
# depth (cases 1-3 intact, 4-6 hanging)
# (from each case's contact_vs_speed.csv: cases.csv quotes the defects lists)
for i in 1 2 3 4 5 6; do
    awk -F, 'NR == 2 {print $3}' "$out/001-hanging-sleepers/case-00$i/contact_vs_speed.csv"
done >"$out/f2"
for d in 1 2 3; do
    awk -v a="$(row "$out/f2" $d)" -v b="$(row "$out/f2" $((d + 3)))" 'BEGIN{exit !(b > a)}' ||
        no "001: hanging sleepers do not raise f_max at depth $d"
done
sed -n 1,3p "$out/f2" | increasing || no "001: intact f_max not increasing with depth"

# ---- seed 002, Fig. 2: regions in the (V0, Omega) plane of a Timoshenko beam with V_G = 0.5.
# Below the shear wave speed (V0 < 0.5) Omega crosses A0B0 -> A1B1 -> A2B2; at V0 = 0 the
# boundaries are Omega = 1 (the foundation's cut-on) and the cut-off of the second spectrum
# sqrt(k'GA / rho I) / omega_0 = 1.2726 (the first boundary falls with speed, the second hardly
# moves: at V0 = 0.2 it must still lie between the grid's neighbours of 1.2726); above V0 = 0.5
# the load outruns the shear waves.
r=$out/002-regions/regions.csv
awk -F, 'NR>1 && $3 > 0.19 && $3 < 0.21 {print $4, $5}' "$r" | sort -g | awk '{print $2}' | uniq >"$out/seq"
[ "$(tr '\n' ' ' <"$out/seq")" = "A0B0 A1B1 A2B2 " ] || no "002: regions at V0 = 0.2: $(tr '\n' ' ' <"$out/seq")"
awk -F, 'NR>1 && $3 > 0.19 && $3 < 0.21 {if ($5 == "A0B0" && $4 > a0) a0 = $4;
         if ($5 == "A1B1" && $4 > a1) a1 = $4; if ($5 == "A2B2" && (b1 == "" || $4 < b1)) b1 = $4}
         END {exit !(a0 > 0.7 && a0 < 1 && a1 < 1.2726 && b1 > 1.2726)}' "$r" ||
    no "002: region boundaries at V0 = 0.2 are not below Omega = 1 and at 1.2726"
awk -F, 'NR>1 && $4 > 2 && $3 > 0.45 && $3 < 0.55 {print ($3 < 0.5 ? "below" : "above"), $5}' "$r" | sort -u >"$out/vg"
grep -q '^below A2B2$' "$out/vg" && ! grep -q '^above A2B2$' "$out/vg" || no "002: no region boundary at V0 = V_G = 0.5"

# ---- seed 002, Fig. 7: on the nearly rigid rail the wheel bounces (contact lost) at the
# contact resonance, 40-60 km/h, with about 3 times the static load, and the force falls again
# towards 100 km/h; on the real track the rail's receptance takes the resonance away
c=$out/002-corrugation-contact
real=$(awk -F, 'NR>1 && $3 / $5 > m {m = $3 / $5} END{print m}' "$c/case-001/contact_vs_speed.csv")
rig=$(awk -F, 'NR>1 && $3 / $5 > m {m = $3 / $5; v = $1} END{print m, v}' "$c/case-002/contact_vs_speed.csv")
lost=$(awk -F, 'NR>1 && $6 > 0.5 {print $1}' "$c/case-002/contact_vs_speed.csv" | tr '\n' ' ')
at100=$(awk -F, 'NR>1 && $1 == 100 {print $3 / $5}' "$c/case-002/contact_vs_speed.csv")
echo "$rig" | awk '{exit !($1 > 2.5 && $1 < 4 && $2 >= 40 && $2 <= 60)}' || no "002: rigid rail peak $rig (ratio, km/h)"
[ -n "$lost" ] || no "002: no loss of contact on the rigid rail"
awk -v a="$at100" 'BEGIN{exit !(a > 1.1 && a < 2)}' || no "002: rigid rail at 100 km/h: $at100 x static"
awk -v r="$real" 'BEGIN{exit !(r < 1.3)}' || no "002: the real track resonates: $real x static"

# ---- seed 003, Figs 4 and 8: a stiffer rail pad lowers the wheelset; an under-sleeper pad
# (softer support) raises it; the contact force stays within 10 % of the 110 kN static load
mean_w() { awk -F, 'NR>1{s += $5; n++} END{printf "%.9g\n", s / n}' "$1"; }
for c in 1 2 3; do mean_w "$out/003-rail-pad-stiffness/case-00$c/history_120.csv"; done | decreasing ||
    no "003: the wheelset displacement does not fall with the pad stiffness"
w0=$(mean_w "$out/003-under-sleeper-pads/case-001/history_120.csv")
w15=$(mean_w "$out/003-under-sleeper-pads/case-002/history_120.csv")
w30=$(mean_w "$out/003-under-sleeper-pads/case-003/history_120.csv")
awk -v a="$w0" -v b="$w15" -v c="$w30" 'BEGIN{exit !(b > c && c > a)}' ||
    no "003: under-sleeper pads: $w0 (none) $w15 (0.15) $w30 (0.3) m"
for s in 003-rail-pad-stiffness 003-under-sleeper-pads; do
    for f in $(col "$out/$s/cases.csv" time_domain.f_max_n) $(col "$out/$s/cases.csv" time_domain.f_min_n); do
        awk -v f="$f" 'BEGIN{exit !(f > 0.9 * 110e3 && f < 1.1 * 110e3)}' || no "003: $s contact force $f N"
    done
done
[ $fail = 0 ] && echo "ok   seeds: every gallery trend holds"
exit $fail
