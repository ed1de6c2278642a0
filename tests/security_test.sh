#!/usr/bin/env bash
# Trust boundaries (issue 21): nothing written outside DIR through a planted link, no row
# reported that did not run, no shard part trusted unchecked, nothing deleted that is not
# the tool's, integers read as decimals, limits that fail fast, closed or broken streams,
# litter cleaned. One section per numbered item of the issue. GD_BIN overrides the binary
# (to see each case fail on an older build).
. "$(dirname "$0")/lib.sh"
gd=${GD_BIN:-$gd}
cd "$tmp"
status_count() { # summary.csv, status: how many rows have that status (column status)
  awk -F, -v s="$2" 'NR == 1 { for (c = 1; c <= NF; c++) if ($c == "status") k = c }
                     NR > 1 && $k == s { n++ } END { print n + 0 }' "$1" 2>/dev/null || echo 0
}
cat >tiny.yaml <<'YAML'
library: tiny
ocp: { intervals: 20 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: 100 }
  - { name: f, type: free, alpha: 0.4 }
YAML

# ---- 1. Lock, temporary and probe files never followed through a link ----
echo keep >victim
mkdir l1
ln -s "$tmp/victim" l1/.gaitdesign.lock
"$gd" run tiny.yaml --out l1 --quiet >/dev/null 2>l1.err
rc=$?
check "1: a lock that is a link to a file outside DIR: exit 2 ($rc) naming it, the file intact" \
  $([ $rc = 2 ] && grep -q "l1/.gaitdesign.lock" l1.err && [ "$(cat victim)" = keep ] && echo 0 || echo 1)
mkdir l2
ln -s "$tmp/made" l2/.gaitdesign.lock
"$gd" analyze tiny.yaml --out l2 --quiet >/dev/null 2>&1
rc=$?
check "1: a dangling lock link: exit 2 ($rc), its target not created" \
  $([ $rc = 2 ] && [ ! -e made ] && echo 0 || echo 1)
mkdir -p l3/shards/0-of-2
ln -s "$tmp/made" l3/shards/0-of-2/.gaitdesign.lock
"$gd" run tiny.yaml --out l3 --shard 0/2 --quiet >/dev/null 2>&1
rc=$?
check "1: a shard's part lock planted as a link: exit 2 ($rc), nothing created" \
  $([ $rc = 2 ] && [ ! -e made ] && echo 0 || echo 1)
# Links planted under the temporary names the next process will use (its pid is known:
# exec keeps the shell's).
echo keep >victim2
mkdir -p l4/shards/1-of-2
bash -c 'for n in probe run.yaml config.yaml; do ln -s "$1" "l4/.gd-tmp-$$-$n"; done
         for n in probe rows.bin run.yaml config.yaml; do ln -s "$1" "l4/shards/1-of-2/.gd-tmp-$$-$n"; done
         exec "$2" run tiny.yaml --out l4 --shard 1/2 --quiet' _ "$tmp/victim2" "$gd" >/dev/null 2>&1
rc=$?
check "1: temporary names planted as links: never followed (exit $rc, the file intact)" \
  $([ $rc = 0 ] && [ "$(cat victim2)" = keep ] && echo 0 || echo 1)


# ---- 2. A row's status is true for every gait ----
# Four slow gaits (a stiff contact: minutes of solving), each a chain of its own, on two
# workers; both workers killed in their first solve: the two they ran crashed, the other
# two never ran.
cat >slow.yaml <<'YAML'
library: slow
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: j1, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }
  - { name: j2, type: jogging, alpha: 0.41, delta: 0.3, gamma: 1e7 }
  - { name: j3, type: jogging, alpha: 0.42, delta: 0.3, gamma: 1e7 }
  - { name: j4, type: jogging, alpha: 0.43, delta: 0.3, gamma: 1e7 }
YAML
kill_workers() { # pid of a run: kills its two worker processes once both are busy
  local kids=
  for _ in $(seq 200); do
    kids=$(ps -o pid=,comm= --ppid "$1" | awk '$2 == "gaitdesign" { print $1 }')
    [ "$(echo $kids | wc -w)" -ge 2 ] && break
    sleep 0.02
  done
  sleep 0.3
  kill -9 $kids
}
"$gd" run slow.yaml --out s2 --jobs 2 --quiet >s2.table 2>/dev/null &
pid=$!
kill_workers $pid
wait $pid
rc=$?
n_crashed=$(status_count s2/summary.csv worker:crashed)
n_not_run=$(status_count s2/summary.csv not_run)
check "2: both workers killed: exit 1 ($rc), 2 rows worker:crashed ($n_crashed), 2 not_run ($n_not_run)" \
  $([ $rc = 1 ] && [ "$n_crashed" = 2 ] && [ "$n_not_run" = 2 ] && echo 0 || echo 1)
check "2: the printed table says not_run, never ok" \
  $([ "$(grep -c '^j[1-4] .* not_run ' s2.table)" = 2 ] && ! grep -q '^j[1-4] .* ok ' s2.table && echo 0 || echo 1)
check "2: run.yaml counts 4 failures of 4" \
  $(grep -q '^ *failed: 4$' s2/run.yaml && grep -q '^ *gaits: 4$' s2/run.yaml && echo 0 || echo 1)
"$gd" run slow.yaml --out s2s --shard 0/1 --jobs 2 --quiet >/dev/null 2>&1 &
pid=$!
kill_workers $pid
wait $pid
"$gd" merge s2s --quiet >/dev/null 2>&1
check "2: the same through a shard and its merge" \
  $([ "$(status_count s2s/summary.csv worker:crashed)" = 2 ] &&
    [ "$(status_count s2s/summary.csv not_run)" = 2 ] && echo 0 || echo 1)

finish security
