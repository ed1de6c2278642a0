#!/usr/bin/env bash
# Reliability (issue 16): the outcome of each gait said where it is seen, time budgets and
# stop signals inside long work, one locked run per output directory, results published
# as one generation.
. "$(dirname "$0")/lib.sh"
here=$tests_dir
t_start=$(date +%s%N)
lap() { echo "     ($1 done at $((($(date +%s%N) - t_start) / 1000000)) ms)"; }
cd "$tmp"

# ---- Say what happened ----
# Weak controller gains: the gait solves, its tracking fails; w0 gets no Ipopt iteration.
cat >say.yaml <<'YAML'
library: say
ocp: { intervals: 20 }
control: { kp: 0.01, kd: 0.01, k_phase: 0.01, k_freq: 0.01 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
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

printf 'library: budget\nocp: { intervals: 20, time_budget: 1e-6 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n' >budget.yaml
"$gd" run budget.yaml --out budget --quiet >/dev/null 2>&1
check "a gait over its time budget says ocp:time_budget" \
  $(grep -q '^w,.*,ocp:time_budget,' budget/summary.csv && echo 0 || echo 1)

lap "say what happened"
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
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: j1, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }
  - { name: j2, type: jogging, alpha: 0.41, delta: 0.3, gamma: 1e7 }
YAML
"$gd" run slow.yaml --out slow --jobs 2 --quiet >/dev/null 2>slow.err &
pid=$!
# Both workers in the long solve (the analysis before it takes milliseconds).
for _ in $(seq 100); do [ "$(ps -o pid= --ppid $pid | wc -l)" -ge 2 ] && break; sleep 0.02; done
sleep 0.5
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

lap "names, signals"
# ---- One run per output directory ----
printf 'library: lk\nocp: { time_budget: 1 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }\n' >hold.yaml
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

lap "lock"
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
printf 'library: g\nocp: { intervals: 20 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n' >g100.yaml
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

lap "Ctrl-C"
# kill -9 at ten moments across solve, simulation, writing and plotting, each chosen by
# what the run (--jobs 2) has said on stderr or is doing (workers, a gnuplot child), so that
# every stage is hit however loaded the machine is. After each kill: one whole generation,
# and every process of the run (workers, gnuplot) gone within 2 s.
"$gd" run g100.yaml --out gk --quiet >/dev/null 2>&1
# The longest solve of a gait (s): past it, the workers simulate.
solve=$(awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "solve_ms") c = i; next }
                 $c > m { m = $c } END { printf "%.3f", m / 1000 }' gk/summary.csv)
said() { [ "$(grep -c -e "$1" gk.err)" -ge "${2:-1}" ]; }
workers() { [ "$(ps -o pid= --ppid $pid | wc -l)" -ge 2 ]; }
plotting() { pgrep -P $pid -x gnuplot >/dev/null; }
# Polls a condition every 10 ms while the run lives (up to 30 s); 1 if the run ended first.
poll() {
  for _ in $(seq 3000); do
    "$@" && return 0
    kill -0 $pid 2>/dev/null || return 1
    sleep 0.01
  done
  return 1
}
moment() {
  case $1 in
    1) sleep 0.05 ;;                           # lock, staging, analysis
    2) poll workers && sleep 0.02 ;;           # the first solves
    3) poll workers && sleep "$solve" && sleep 0.1 ;; # their simulations
    4) poll said '^\[' ;;                       # a gait done: the next one's solve
    5) poll said '^\[' && sleep "$solve" && sleep 0.1 ;; # and its simulation
    6) poll said '^\[' 3 ;;                     # every gait done: the library's files
    7) poll said '^wrote summary' ;;           # the plot data and script
    8) poll plotting ;;                        # gnuplot drawing beside the gaits
    9) poll said '^wrote summary' && poll plotting ;; # the last images being drawn
    10) poll said '^drew the plots' ;;         # the report, the publishing
  esac
}
# The workers and gnuplot processes of this test's runs still running (not zombies): all
# work in $tmp (gnuplot in the staging directory), whoever their parent is now.
ours() {
  local p st
  for p in $(pgrep -x gaitdesign; pgrep -x gnuplot); do
    case "$(readlink "/proc/$p/cwd" 2>/dev/null)" in "$tmp" | "$tmp"/*) ;; *) continue ;; esac
    st=$(ps -o stat= -p "$p" 2>/dev/null)
    [ -n "$st" ] && [ "${st#Z}" = "$st" ] && echo "$p"
  done
}
bad=0 left_procs=0 gp_killed=0
for k in 1 2 3 4 5 6 7 8 9 10; do
  "$gd" run g100.yaml --out gk --jobs 2 >/dev/null 2>gk.err &
  pid=$!
  moment $k
  kids=$(ps -o pid=,comm= --ppid $pid)
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  case "$kids" in *gnuplot*) gp_killed=$((gp_killed + 1)) ;; esac
  echo "  kill $k after: $(tail -1 gk.err | cut -c1-40)$([ -n "$kids" ] && echo "; children:" $kids)"
  whole gk || { echo "  not whole after the kill at moment $k"; bad=$((bad + 1)); }
  for _ in $(seq 200); do
    alive=$(ours | wc -w)
    [ $alive = 0 ] && break
    sleep 0.01
  done
  [ $alive = 0 ] || echo "  left running: $(ours)"
  left_procs=$((left_procs + alive))
done
check "kill -9 at ten moments: one whole generation after each ($bad not)" $([ $bad = 0 ] && echo 0 || echo 1)
check "every worker and gnuplot of a killed run gone within 2 s ($left_procs left; $gp_killed kills while plotting)" \
  $([ $left_procs = 0 ] && [ $gp_killed -ge 1 ] && echo 0 || echo 1)
"$gd" run g150.yaml --out gk --quiet >/dev/null 2>&1
left=$(ls -a gk | grep -c -e '^\.stage-' -e '^\.gd-tmp-')
check "the next run completes and leaves no staging or temporaries ($left)" \
  $([ "$left" = 0 ] && [ "$(ls -d gk/gen-* | wc -l)" = 1 ] && grep -q '^g1,walking,[^,]*,[^,]*,[^,]*,[^,]*,150,' gk/summary.csv && echo 0 || echo 1)

lap "kill -9"
# Interrupted while plotting: nothing is published, the previous generation stays whole
# with its own plots, and gnuplot ends with the run. SIGINT to the parent alone while
# gnuplot draws beside the gaits, then SIGTERM to the run's process group (gnuplot gets it
# too) once every gait is done and the last images are drawn.
"$gd" run g100.yaml --out gp --quiet >/dev/null 2>&1
before=$(gen_sums gp)
# Every gnuplot of these runs reads its script half a second late (it stays the run's own
# child: exec), so that the last figures take longer to draw than the poll below takes to
# see them, however loaded the machine (without it the run could publish first).
mkdir -p slowgp
printf '#!/bin/bash\nexec %s < <(sleep 0.5; cat)\n' "$(command -v gnuplot)" >slowgp/gnuplot
chmod +x slowgp/gnuplot
for how in parent group; do
  PATH="$tmp/slowgp:$PATH" setsid "$gd" run g150.yaml --out gp >/dev/null 2>gp.err &
  pid=$!
  [ $how = parent ] || poll grep -q '^wrote summary' gp.err
  poll plotting
  gps=$(pgrep -P $pid -x gnuplot | tr '\n' ' ')
  if [ $how = parent ]; then kill -INT $pid; else kill -TERM -- -$pid; fi
  wait $pid
  rc=$?
  for _ in $(seq 200); do [ -z "$(ours)" ] && break; sleep 0.01; done
  # The parent says so, or, when gnuplot outlives the grace time, is ended with it.
  check "signal to the $how while plotting (gnuplot $gps): exit 130 ($rc), previous results kept" \
    $([ $rc = 130 ] && [ -n "$gps" ] && grep -q "previous results" gp.err && ! grep -q '^published' gp.err && echo 0 || echo 1)
  check "  the previous generation untouched and whole, no gnuplot left ($(ours | wc -w))" \
    $([ "$(gen_sums gp)" = "$before" ] && whole gp && [ -z "$(ours)" ] && echo 0 || echo 1)
done

lap "signals while plotting"
# Shards and merge exclude each other: shards hold DIR's lock shared, a merge (or a whole
# run) exclusive for all it does. A library-level shared design: its merged output is that
# of one run (summary but the timings, and design.csv, design_gaits.csv byte for byte).
cat >sd.yaml <<'YAML'
library: sd
ocp: { intervals: 20 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: walk, type: walking, alpha: 0.4, F_w: 100 }
  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }
  - { name: w2, type: walking, alpha: 0.4, F_w: 150 }
design:
  free: { leg_stiffness: [20, 400], hip_stiffness: [0, 400] }
  gaits:
    - { gait: walk, period: 0.714 }
    - { gait: jog, period: 0.625 }
YAML
"$gd" run sd.yaml --out one --jobs 2 --quiet >/dev/null 2>&1
"$gd" run sd.yaml --out sd --shard 0/2 --quiet >/dev/null 2>&1 &
"$gd" run sd.yaml --out sd --shard 1/2 --quiet >/dev/null 2>&1
wait $!
"$gd" merge sd --quiet >/dev/null 2>&1
rc=$?
same=$here/scale/same_summary.sh
check "a shared design in 2 shards: the merge exits 0 ($rc) with one run's summary" \
  $([ $rc = 0 ] && bash "$same" one/summary.csv sd/summary.csv >/dev/null && echo 0 || echo 1)
check "  and its design.csv and design_gaits.csv" \
  $(cmp -s one/design.csv sd/design.csv && cmp -s one/design_gaits.csv sd/design_gaits.csv && echo 0 || echo 1)
"$gd" merge sd --quiet >/dev/null 2>&1 &
pid=$!
poll eval 'ls -d sd/.stage-* >/dev/null 2>&1'
"$gd" run sd.yaml --out sd --shard 1/2 --quiet >/dev/null 2>shard.err
rc=$?
wait $pid
check "a shard started during a merge: exit 2 ($rc) naming the merge's pid ($pid)" \
  $([ $rc = 2 ] && grep -q "pid $pid" shard.err && echo 0 || echo 1)
# The shard solves its stiff jogging gait for its whole time budget: long enough for the merge
# to start beside it on a loaded machine.
printf 'library: ss\nocp: { time_budget: 4 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, gamma: 1e7 }\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n' >ss.yaml
"$gd" run ss.yaml --out ss --shard 0/2 --quiet >/dev/null 2>&1 &
pid=$!
poll eval '[ "$(cat ss/shards/0-of-2/.gaitdesign.lock 2>/dev/null)" = $pid ]'
"$gd" merge ss --quiet >/dev/null 2>merge.err
rc=$?
check "a merge while a shard runs: exit 2 ($rc), says so, publishes nothing" \
  $([ $rc = 2 ] && grep -q "in use by the shards running there" merge.err && [ ! -e ss/current ] && echo 0 || echo 1)
"$gd" merge ss --wait --quiet >/dev/null 2>&1
rc=$?
check "with --wait the merge runs after the shard ($rc: part 1/2 missing)" \
  $([ $rc = 1 ] && ! kill -0 $pid 2>/dev/null && [ -e ss/current ] && grep -q '^j,' ss/summary.csv && echo 0 || echo 1)
wait $pid

lap "shards and merge"
# A full disk: a run that cannot write publishes nothing and says why.
if mkdir -p disk && mount -t tmpfs -o size=6m tmpfs disk 2>/dev/null; then
  at_exit 'umount "$tmp/disk" 2>/dev/null'
  "$gd" run g100.yaml --out disk/o --quiet >/dev/null 2>&1
  before=$(gen_sums disk/o)
  head -c 8M /dev/zero >disk/fill 2>/dev/null
  "$gd" run g150.yaml --out disk/o --quiet >/dev/null 2>full.err
  rc=$?
  check "full disk: the run failed, exit 1 (SPEC 6: 2 is bad input) ($rc)" $([ $rc = 1 ] && echo 0 || echo 1)
  check "full disk: the message names the file and ENOSPC" \
    $(grep -q "disk/o/.*: No space left on device" full.err && echo 0 || echo 1)
  check "full disk: the previous generation is untouched and whole" \
    $([ "$(gen_sums disk/o)" = "$before" ] && whole disk/o && echo 0 || echo 1)
  umount disk
  mount -t tmpfs -o size=64k tmpfs disk
  "$gd" run g100.yaml --out disk/o >/dev/null 2>tiny.err
  rc=$?
  check "an empty 64 KiB disk: exit 1 ($rc), nothing claimed written" \
    $([ $rc = 1 ] && ! grep -q -e "^published" -e "files of [1-9]" tiny.err && grep -q "No space left" tiny.err && echo 0 || echo 1)
  umount disk
else
  echo "skip full-disk checks: cannot mount a tmpfs here (needs root)"
fi

lap "full disk"
finish "reliability"
