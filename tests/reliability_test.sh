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

# ---- Signals inside long work ----
# A jogging gait with a stiff contact solves for minutes: SIGTERM to the parent alone
# stops it and its workers within a second.
cat >slow.yaml <<'YAML'
library: slow
analysis: { resonance: { points: 0 } }
gaits:
  - { name: j1, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }
  - { name: j2, type: jogging, alpha: 0.41, delta: 0.3, gamma: 1e7 }
YAML
"$gd" run slow.yaml --out slow --jobs 2 --quiet >/dev/null 2>slow.err &
pid=$!
sleep 3
kids=$(ps -o pid= --ppid $pid | tr '\n' ' ')
t0=$(date +%s%N)
kill -TERM $pid
wait $pid
rc=$?
ms=$((($(date +%s%N) - t0) / 1000000))
# A worker killed with its parent is reaped by init, not at once: it is gone when it no
# longer runs (absent, or a zombie), polled for up to a second.
alive=0
for _ in $(seq 20); do
  alive=0
  for k in $kids; do
    st=$(ps -o stat= -p "$k" 2>/dev/null)
    [ -n "$st" ] && [ "${st#Z}" = "$st" ] && alive=$((alive + 1))
  done
  [ $alive = 0 ] && break
  sleep 0.05
done
check "SIGTERM during a long solve: exit 130 ($rc) in $ms ms" $([ $rc = 130 ] && [ $ms -lt 1100 ] && echo 0 || echo 1)
check "its ${kids:+workers }($kids) are gone ($alive alive)" $([ -n "$kids" ] && [ $alive = 0 ] && echo 0 || echo 1)

# ---- One run per output directory ----
printf 'library: lk\nocp: { time_budget: 2 }\nanalysis: { resonance: { points: 0 } }\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }\n' >hold.yaml
"$gd" run hold.yaml --out lk --quiet >/dev/null 2>&1 &
holder=$!
for _ in $(seq 50); do [ -s lk/.gaitdesign.lock ] && break; sleep 0.05; done
"$gd" run say.yaml --out lk --quiet >/dev/null 2>second.err
rc=$?
check "a second run into a locked directory: exit 2 ($rc)" $([ $rc = 2 ] && echo 0 || echo 1)
check "it names the holder's pid ($holder)" $(grep -q "pid $holder" second.err && echo 0 || echo 1)
"$gd" run say.yaml --out lk --wait --quiet >/dev/null 2>&1
rc=$?
wait $holder
check "with --wait it runs after the holder ($rc)" $([ $rc = 1 ] && grep -q '^weak,' lk/summary.csv && echo 0 || echo 1)

# ---- One complete generation ----
# Every SPEC path of DIR resolves into the generation DIR/current, which lists each gait
# of its summary with its trajectory; nothing of an unfinished run is visible.
whole() {
  local d=$1 gen
  gen=$(readlink -f "$d/current") || return 1
  [ -f "$d/summary.csv" ] || return 1
  [ "$(readlink -f "$d/summary.csv")" = "$gen/summary.csv" ] || return 1
  for g in $(tail -n +2 "$d/summary.csv" | cut -d, -f1); do
    [ "$(readlink -f "$d/$g.csv")" = "$gen/$g.csv" ] || return 1
  done
  [ "$(ls -d "$d"/gen-* | wc -l)" -le 2 ]
}
gen_sums() { (cd "$1/current" && md5sum $(ls)); }
printf 'library: g\nocp: { intervals: 20 }\nanalysis: { resonance: { points: 0 } }\ngaits:\n' >g100.yaml
for g in g1 g2 g3; do printf '  - { name: %s, type: walking, alpha: 0.4, F_w: 100 }\n' $g >>g100.yaml; done
sed -e 's/F_w: 100/F_w: 150/' -e 's/name: g1, /name: g1, max_iter: 1, /' g100.yaml >g150.yaml
"$gd" run g100.yaml --out gd --quiet >/dev/null 2>&1
before=$(gen_sums gd)
"$gd" run g150.yaml --out gd >/dev/null 2>int.err &
pid=$!
for _ in $(seq 200); do [ "$(grep -c '^\[' int.err)" -ge 2 ] && break; sleep 0.02; done
kill -INT $pid
wait $pid
rc=$?
check "Ctrl-C after two gaits: exit 130 ($rc)" $([ $rc = 130 ] && echo 0 || echo 1)
check "the previous generation is untouched" $([ "$(gen_sums gd)" = "$before" ] && echo 0 || echo 1)
check "it is whole at the SPEC paths" $(whole gd && echo 0 || echo 1)

# kill -9 at ten moments across solve, simulation, writing and plotting.
"$gd" run g150.yaml --out gk --quiet >/dev/null 2>&1
t0=$(date +%s%N)
"$gd" run g100.yaml --out gk --quiet >/dev/null 2>&1
span=$((($(date +%s%N) - t0) / 1000000))
bad=0
for k in 1 2 3 4 5 6 7 8 9 10; do
  "$gd" run g100.yaml --out gk --quiet >/dev/null 2>&1 &
  pid=$!
  sleep "$(awk -v s=$span -v k=$k 'BEGIN { printf "%.3f", s * k / 10500 }')"
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  whole gk || { echo "  not whole after the kill at $k/10"; bad=$((bad + 1)); }
done
sleep 0.2
orphans=0
for p in $(pgrep -x gnuplot); do
  case "$(readlink "/proc/$p/cwd")" in "$tmp"/*) orphans=$((orphans + 1)) ;; esac
done
check "kill -9 at ten moments in $span ms: one whole generation after each ($bad not)" $([ $bad = 0 ] && echo 0 || echo 1)
check "no gnuplot left running ($orphans)" $([ "$orphans" = 0 ] && echo 0 || echo 1)
"$gd" run g150.yaml --out gk --quiet >/dev/null 2>&1
left=$(ls -a gk | grep -c -e '^\.stage-' -e '^\.gd-tmp-')
check "the next run completes and leaves no staging or temporaries ($left)" \
  $([ "$left" = 0 ] && [ "$(ls -d gk/gen-* | wc -l)" = 1 ] && grep -q '^g1,walking,[^,]*,[^,]*,[^,]*,[^,]*,150,' gk/summary.csv && echo 0 || echo 1)

# A full disk: a run that cannot write publishes nothing and says why.
if mkdir -p disk && mount -t tmpfs -o size=6m tmpfs disk 2>/dev/null; then
  trap 'umount "$tmp/disk" 2>/dev/null; rm -rf "$tmp"' EXIT
  "$gd" run g100.yaml --out disk/o --quiet >/dev/null 2>&1
  before=$(gen_sums disk/o)
  head -c 8M /dev/zero >disk/fill 2>/dev/null
  "$gd" run g150.yaml --out disk/o --quiet >/dev/null 2>full.err
  rc=$?
  check "full disk: exit 2 ($rc)" $([ $rc = 2 ] && echo 0 || echo 1)
  check "full disk: the message names the file and ENOSPC" \
    $(grep -q "disk/o/.*: No space left on device" full.err && echo 0 || echo 1)
  check "full disk: the previous generation is untouched and whole" \
    $([ "$(gen_sums disk/o)" = "$before" ] && whole disk/o && echo 0 || echo 1)
  umount disk
  mount -t tmpfs -o size=64k tmpfs disk
  "$gd" run g100.yaml --out disk/o >/dev/null 2>tiny.err
  rc=$?
  check "an empty 64 KiB disk: exit 2 ($rc), nothing claimed written" \
    $([ $rc = 2 ] && ! grep -q -e "^published" -e "files of [1-9]" tiny.err && grep -q "No space left" tiny.err && echo 0 || echo 1)
  umount disk
else
  echo "skip full-disk checks: cannot mount a tmpfs here (needs root)"
fi

echo "reliability: $fails failed"
exit $((fails > 0))
