#!/usr/bin/env bash
# Failures that say what to do (the hint column, printed and in summary.csv): u_max below
# the torque a gait needs, a period bracket that excludes the optimum; and the columns a
# failed solve leaves empty. The numbers a hint gives come from elsewhere: the torque from
# the same gait solved without the bound, the period from omega_ql.
. "$(dirname "$0")/lib.sh"
cd "$tmp"
light='analysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\n'
walk='gaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100%s }\n'
col() { # summary.csv, column name: the first row's value (hints have no commas)
  awk -F, -v c="$2" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i } NR == 2 { print $k }' "$1"
}

printf "library: free_u\n$light$walk" "" >free_u.yaml
"$gd" run free_u.yaml --out free_u --quiet >/dev/null 2>&1
check "the gait without a low u_max solves (exit $?)" $?
rms=$(col free_u/summary.csv effort_rms)

printf "library: umax\n$light$walk" ", u_max: 5" >umax.yaml
"$gd" run umax.yaml --out umax --quiet >umax.out 2>umax.err
rc=$?
status=$(col umax/summary.csv status)
hint=$(col umax/summary.csv hint)
echo "u_max 5: $status; hint: $hint"
check "u_max too small: exit 1 ($rc), an Ipopt failure ($status)" \
  $([ $rc = 1 ] && [[ $status == ipopt:* ]] && echo 0 || echo 1)
need=$(sed -n 's/.*(peak \([0-9.e+]*\) N m; RMS \([0-9.e+]*\) N m.*/\1 \2/p' <<<"$hint")
awk -v n="$need" -v r="$rms" 'BEGIN { split(n, v, " "); d = v[2] / r - 1; if (d < 0) d = -d;
  printf "needs peak %s N m, RMS %s N m; the unbounded gait: RMS %s N m\n", v[1], v[2], r;
  exit !(v[1] > 5 && d < 1e-3) }'
check "its hint: the torque the gait needs (RMS as the gait solved without the bound) against u_max 5" $?
grep -q "raise the gait's u_max (or actuation.u_max)" <<<"$hint"
check "its hint names the key to change" $?
grep -qF "walk: what to do: $hint" umax.out
check "the hint is printed under the table" $?
grep -q '<p class="hint">What to do: u_max 5 N m is below the torque' umax/index.html
check "the report page says what to do in the gait's section" $?
check "a failed solve leaves omega_opt, T_opt, effort_rms empty" \
  $([ "$(col umax/summary.csv omega_opt)$(col umax/summary.csv T_opt)$(col umax/summary.csv effort_rms)" = nannannan ] && echo 0 || echo 1)

printf "library: bracket\n${light}ocp: { period_min: 0.3, period_max: 0.5 }\n$walk" "" >bracket.yaml
"$gd" run bracket.yaml --out bracket --quiet >bracket.out 2>&1
rc=$?
status=$(col bracket/summary.csv status)
hint=$(col bracket/summary.csv hint)
wql=$(col bracket/summary.csv omega_ql)
echo "bracket [0.3, 0.5] s: $status; hint: $hint"
check "a bracket that excludes the optimum: exit 1 ($rc), ocp:period_at_bound" \
  $([ $rc = 1 ] && [ "$status" = ocp:period_at_bound ] && echo 0 || echo 1)
want=$(awk -v w="$wql" 'BEGIN { printf "%.4g", 2 * 3.14159265358979 / w }')
grep -qF "upper bound of the period bracket (ocp.period_max 0.5 s); omega_ql predicts T = $want s outside the bracket: raise ocp.period_max" <<<"$hint"
check "its hint: the bound hit and the period omega_ql predicts (2 pi/$wql = $want s)" $?
printf "library: bracket_lo\n${light}ocp: { period_min: 0.9, period_max: 2 }\n$walk" "" >lo.yaml
"$gd" run lo.yaml --out lo --quiet >/dev/null 2>&1
hint=$(col lo/summary.csv hint)
grep -qF "lower bound of the period bracket (ocp.period_min 0.9 s)" <<<"$hint" && grep -q "lower ocp.period_min" <<<"$hint"
check "a bracket above the optimum: the hint names the lower bound ($hint)" $?
# A measurement that does not settle while the optimum and the tracking succeed: a warning,
# not a failed gait (exit 0). This co-designed walk's natural oscillation spreads 1.4 %.
printf "library: unsettled\n$light$walk" ", design: { period: 0.714, free: { leg_stiffness: [20, 400], hip_stiffness: [0, 400] } }" >unsettled.yaml
"$gd" run unsettled.yaml --out unsettled --quiet >unsettled.out 2>&1
rc=$?
spread=$(col unsettled/summary.csv nl_spread)
warn=$(col unsettled/summary.csv warnings)
echo "nl_spread $spread: $(col unsettled/summary.csv status), track $(col unsettled/summary.csv track_status); warnings: $warn"
pct=$(awk -v s="$spread" 'BEGIN { printf "%.3g", 100 * s }')
check "an unsettled omega_nl (nl_spread $spread > 0.01) with a good optimum: exit 0 ($rc), status ok" \
  $([ $rc = 0 ] && [ "$(col unsettled/summary.csv status)" = ok ] && awk -v s="$spread" 'BEGIN { exit !(s > 0.01) }' && echo 0 || echo 1)
grep -qF "omega_nl unsettled: its cycles spread $pct % (nl_spread; limit 1 %)" <<<"$warn" && grep -qF "walk: warning: $warn" unsettled.out
check "it is a warning in the warnings column and under the table" $?
# A gait name longer than the old 22-character column: both printed tables stay aligned
# (every line's status starts where its header's does).
long=walk_with_a_name_of_thirty_two_c
printf "library: long\n${light}ocp: { period_min: 0.3, period_max: 0.5 }\ngaits:\n  - { name: $long, type: walking, alpha: 0.4, F_w: 100 }\n  - { name: w, type: free, alpha: 0.4 }\n" >long.yaml
"$gd" run long.yaml --out long --quiet >long.out 2>&1
aligned=$(awk '/^gait / { at = index($0, "status"); n++; next }
  at && /^(walk_with_a_name_of_thirty_two_c|w) +(walking|free) / { if (substr($0, at, 2) != "oc" && substr($0, at, 2) != "ok") bad++ }
  /^$/ { at = 0 } END { print (n == 2 && bad == 0) ? "yes" : "no" }' long.out)
check "a 32-character gait name keeps both printed tables aligned" $([ "$aligned" = yes ] && echo 0 || echo 1)
finish hints
