#!/usr/bin/env bash
# Plots that do not mislead, read from the script that draws them (plots.gp) and the data:
# a two-key sweep is one curve per value of the other key and every swept key is a column
# of sweep_<gait>.csv; bars start at zero; every axis has its unit; a walking gait and its
# jogging partner share one colour in every figure, from a colour-blind-safe palette; log
# axes print plain numbers.
. "$(dirname "$0")/lib.sh"
cd "$tmp"
printf 'library: two\nanalysis: { resonance: { points: 5 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100, sweep: { alpha: [0.3, 0.4], leg_length: [0.8, 1.0, 1.2] } }\n  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }\n' >two.yaml
"$gd" run two.yaml --out two --quiet >/dev/null 2>&1
check "the two-key sweep runs (exit $?)" $?
gp=two/plots.gp
header=$(head -1 two/sweep_walk.csv)
[ "$header" = alpha,leg_length,omega_lin,omega_ql,omega_nl,omega_opt,effort_rms ]
check "sweep_walk.csv has a column per swept key ($header)" $?
pairs=$(tail -n +2 two/sweep_walk.csv | cut -d, -f1-2 | sort -u | wc -l)
check "its six rows are told apart by their swept keys ($pairs distinct)" $([ "$pairs" = 6 ] && echo 0 || echo 1)
sec=$(awk '/^# sweep walk:/ { on = 1 } on && /^unset title/ { exit } on' "$gp")
n03=$(grep -o "title '[a-z_]*, alpha 0.3'" <<<"$sec" | wc -l)
n04=$(grep -o "title '[a-z_]*, alpha 0.4'" <<<"$sec" | wc -l)
lc03=$(grep -o "lc [0-9]* dt [0-9]* title '[a-z_]*, alpha 0.3'" <<<"$sec" | awk '{print $2}' | sort -u)
lc04=$(grep -o "lc [0-9]* dt [0-9]* title '[a-z_]*, alpha 0.4'" <<<"$sec" | awk '{print $2}' | sort -u)
check "sweep_walk.png: a curve per frequency per alpha ($n03 + $n04), one colour per alpha ($lc03, $lc04)" \
  $([ "$n03" = 4 ] && [ "$n04" = 4 ] && [ "$(wc -w <<<"$lc03")" = 1 ] && [ "$lc03" != "$lc04" ] && echo 0 || echo 1)
grep -q "set xlabel 'leg_length (m)'" <<<"$sec"
check "the sweep's axis names its key and unit" $?
grep -q 'using (\$1 == 0.29999999999999999 && 1 ? \$2 : NaN)' <<<"$sec"
check "each curve takes only its own rows (the others are NaN: no line jumps back)" $?

awk '/^# Figure 1\(c\)/ { on = 1 } on && /^set yrange/ { print; exit }' "$gp" | grep -q '^set yrange \[0:'
check "Figure 1(c)'s bars start at zero" $?
bad=$(grep -E "^set [xy]label '[^']+'" "$gp" | grep -v "(" | sort -u)
check "every axis label has its unit (without: ${bad:-none})" $([ -z "$bad" ] && echo 0 || echo 1)
logs=$(grep -c '^set logscale y' "$gp")
fmts=$(grep -A1 '^set logscale y' "$gp" | grep -c "^set format y '%g'")
check "every log axis prints plain numbers ($fmts of $logs)" $([ "$logs" -ge 1 ] && [ "$fmts" = "$logs" ] && echo 0 || echo 1)
grep -qi "F0E442" "$gp"
yellow=$?
check "the palette is Okabe and Ito's, eight colours, no yellow" \
  $([ "$(grep -c "^set linetype [1-8] lc rgb '#" "$gp")" = 8 ] && [ $yellow = 1 ] && echo 0 || echo 1)
# A walking gait and its partner: the same colour in Figures 1(a), 1(b) and resonance.png.
for fig in "Figure 1(a)" "Figure 1(b)" "Resonance"; do
  sec=$(awk -v h="# $fig" 'index($0, h) == 1 { on = 1; next } on && /^# / { exit } on' "$gp")
  differ=0; pairs=0
  for w in $(grep -o "title 'walk_[^']*'" <<<"$sec" | sed "s/title 'walk_//; s/'//"); do
    cw=$(grep -o "lc [0-9]* dt [0-9]* title 'walk_$w'" <<<"$sec" | awk '{print $2}')
    cj=$(grep -o "lc [0-9]* dt [0-9]* title 'jog_$w'" <<<"$sec" | awk '{print $2}')
    pairs=$((pairs + 1))
    [ -n "$cw" ] && [ "$cw" = "$cj" ] || differ=$((differ + 1))
  done
  check "$fig: each walk and its jog share a colour ($pairs pairs, $differ differ)" \
    $([ $pairs -ge 1 ] && [ $differ = 0 ] && echo 0 || echo 1)
done
finish plots
