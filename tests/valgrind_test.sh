#!/usr/bin/env bash
# valgrind memcheck on a whole `gaitdesign run` of a small library (optimiser, both
# simulations, the controller scenarios, CSV files, plots): no memory error, no definite
# leak. Exit 99 is valgrind's own error status.
. "$(dirname "$0")/lib.sh"
supp=$2
cat >"$tmp/small.yaml" <<'YAML'
library: small
ocp: { intervals: 20 }
analysis: { resonance: { points: 7 } }
gaits:
  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }
  - { name: free, type: free, alpha: 0.4 }
YAML
valgrind --quiet --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
  --show-leak-kinds=definite --suppressions="$supp" --child-silent-after-fork=yes \
  "$gd" run "$tmp/small.yaml" --out "$tmp/out" --quiet >"$tmp/stdout" 2>"$tmp/valgrind.log"
rc=$?
cat "$tmp/valgrind.log"
check "gaitdesign under valgrind: no memory error, no definite leak (exit $rc)" $rc
grep -q '^walk,.*,ok,' "$tmp/out/summary.csv"
check "the walking gait's row is ok" $?
finish valgrind
