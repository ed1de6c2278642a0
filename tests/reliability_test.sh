#!/usr/bin/env bash
# Reliability (issue 16): the outcome of each gait said where it is seen, time budgets and
# stop signals inside long work, one locked run per output directory, results published
# as one generation.
set -u
gd=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
check() { if [ "$2" = 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi; }
cd "$tmp"

# ---- Say what happened ----
# Weak controller gains: the gait solves, its tracking fails; w0 gets no Ipopt iteration.
cat >say.yaml <<'YAML'
library: say
ocp: { intervals: 20 }
control: { kp: 0.01, kd: 0.01, k_phase: 0.01, k_freq: 0.01 }
analysis: { resonance: { points: 0 } }
gaits:
  - { name: weak, type: walking, alpha: 0.4, F_w: 100 }
  - { name: w0, type: walking, alpha: 0.4, F_w: 100, max_iter: 0 }
YAML
"$gd" run say.yaml --out say >table.txt 2>progress.txt
rc=$?
check "a failed gait: exit 1 ($rc)" $([ $rc = 1 ] && echo 0 || echo 1)
check "the progress line names the failing tracking stage" $(grep -q '^\[.*weak *track:' progress.txt && echo 0 || echo 1)
check "the table row names it" $(grep -q '^weak .* track:' table.txt && echo 0 || echo 1)
check "tracking that never ran says not_run" \
  $(grep -q '^w0,.*,ipopt:Maximum_Iterations_Exceeded,.*,not_run,' say/summary.csv && echo 0 || echo 1)

printf 'library: budget\nocp: { intervals: 20, time_budget: 1e-6 }\nanalysis: { resonance: { points: 0 } }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n' >budget.yaml
"$gd" run budget.yaml --out budget --quiet >/dev/null 2>&1
check "a gait over its time budget says ocp:time_budget" \
  $(grep -q '^w,.*,ocp:time_budget,' budget/summary.csv && echo 0 || echo 1)

# ---- Names ----
seg=$(head -c 240 /dev/zero | tr '\0' x)
long=$seg/$seg/$seg/$seg
"$gd" run say.yaml --out "$tmp/$long" --quiet >/dev/null 2>long.err
rc=$?
check "an --out too long for the file names: exit 2 ($rc) before any work" \
  $([ $rc = 2 ] && grep -q "too long" long.err && [ ! -e "$tmp/$long" ] && echo 0 || echo 1)

echo "reliability: $fails failed"
exit $((fails > 0))
