#!/usr/bin/env bash
# Failure paths (hardening): NaN, inf, huge, negative and zero numbers in every numeric key
# of a config; unreadable configs; unusable output directories; a sweep in which one gait
# fails among good ones. Each must give a clear message, the right exit status, and no
# partial file.
. "$(dirname "$0")/lib.sh"
cd "$tmp"
cat >base.yaml <<'YAML'
library: f
model:
  leg_mass: 10
  leg_length: 1
  gravity: 9.81
  leg_stiffness: 100
  hip_stiffness: 100
  damping: 0.2
contact:
  walking_gamma: 20000
actuation:
  u_max: 500
ocp:
  intervals: 20
  coarse_intervals: 10
  max_iter: 100
  tol: 1e-8
  period_min: 0.3
  period_max: 1.5
  smoothing:
    - sigma_v: 0.05
      sigma_f: 1
control:
  kp: 400
  kd: 40
  k_phase: 8
  k_freq: 8
  k_effort: 2
  rate: 1000
  delay: 0.001
  noise:
    angle: 0.001
    velocity: 0.01
  quantum: 0.001
  seed: 3
gaits:
  - name: w
    type: walking
    alpha: 0.4
    F_w: 100
    u_max: 500
    max_iter: 100
  - name: j
    type: jogging
    alpha: 0.4
    delta: 0.3
    gamma: 50000
YAML
"$gd" analyze base.yaml --out base_out --quiet >/dev/null 2>&1
check "the base config is valid" $?
# Zero is a legal value for these keys; every other bad value of every key is an error.
zero_ok=" gravity leg_stiffness hip_stiffness damping max_iter kp kd k_freq k_effort coarse_intervals rate delay angle velocity quantum seed "
bad=0 n=0
for key in leg_mass leg_length gravity leg_stiffness hip_stiffness damping walking_gamma \
           intervals u_max max_iter tol period_min period_max sigma_v sigma_f kp kd k_phase \
           k_freq k_effort alpha F_w delta gamma coarse_intervals rate delay angle velocity \
           quantum seed; do
  for v in .nan nan .inf -.inf inf 1e308 -1e308 1e30 -1 0 1e3x; do
    n=$((n + 1))
    # The first line holding the key gets the value (per-gait keys: the first gait's).
    awk -v k="$key" -v v="$v" '!d && $0 ~ "^ *(- )?"k":" { sub(k": .*", k": "v); d = 1 } { print }' \
      base.yaml >t.yaml
    line=$(grep -n "$key: $v\$" t.yaml | head -1 | cut -d: -f1)
    rm -rf out
    "$gd" analyze t.yaml --out out --quiet >/dev/null 2>e.txt
    rc=$?
    if [ "$v" = 0 ] && [[ $zero_ok == *" $key "* ]]; then
      [ $rc = 0 ] || { echo "  $key: 0 should be accepted (exit $rc): $(cat e.txt)"; bad=$((bad + 1)); }
    elif [ $rc != 2 ] || ! grep -q "^gaitdesign: t.yaml:$line: key '[^']*$key'" e.txt || [ -e out ]; then
      echo "  $key: $v gave exit $rc: $(cat e.txt)"
      bad=$((bad + 1))
    fi
  done
done
check "$n bad numbers: each exit 2 naming file, line and key, nothing written ($bad wrong)" $bad

# An amplitude below the smallest one the tool resolves (1e-6 rad) is refused; 1e-6 is not.
sed 's/alpha: 0.4/alpha: 1e-7/' base.yaml >tiny.yaml
"$gd" analyze tiny.yaml --out tiny_out --quiet >/dev/null 2>e.txt
rc=$?
line=$(grep -n 'alpha: 1e-7' tiny.yaml | head -1 | cut -d: -f1)
check "alpha 1e-7: exit 2 ($rc) naming file, line and key" \
  $([ $rc = 2 ] && grep -q "^gaitdesign: tiny.yaml:$line: key 'gaits\[0\].alpha': must lie in \[1e-6" e.txt && [ ! -e tiny_out ] && echo 0 || echo 1)
sed 's/alpha: 0.4/alpha: 1e-6/' base.yaml >small.yaml
"$gd" analyze small.yaml --out small_out --quiet >/dev/null 2>&1
check "alpha 1e-6 is accepted ($?)" $?

# Configs that cannot be read.
"$gd" analyze nothere.yaml --quiet 2>e.txt
rc=$?
check "a missing config: exit 2 ($rc), named" $([ $rc = 2 ] && grep -q "nothere.yaml: cannot read the config" e.txt && echo 0 || echo 1)
mkdir adir
"$gd" analyze adir --quiet 2>e.txt
rc=$?
check "a directory as config: exit 2 ($rc), said so" $([ $rc = 2 ] && grep -q "adir: cannot read the config: it is a directory" e.txt && echo 0 || echo 1)
timeout 20 "$gd" analyze /dev/zero --quiet 2>e.txt
rc=$?
check "an endless config (/dev/zero): exit 2 ($rc), said so" $([ $rc = 2 ] && grep -q "larger than 16 MiB" e.txt && echo 0 || echo 1)
printf '\xff\xfe\x00\x01 binary' >bin.yaml
"$gd" analyze bin.yaml --quiet 2>e.txt
rc=$?
check "a binary config: exit 2 ($rc), named" $([ $rc = 2 ] && grep -q "^gaitdesign: bin.yaml:" e.txt && echo 0 || echo 1)

# Output directories that cannot be used: exit 2 before any work.
touch afile
for out in /proc/gd-out afile afile/sub; do
  start=$(date +%s%N)
  "$gd" run base.yaml --out "$out" --quiet >/dev/null 2>e.txt
  rc=$?
  ms=$((($(date +%s%N) - start) / 1000000))
  check "output directory $out: exit 2 ($rc) in $ms ms, named" \
    $([ $rc = 2 ] && grep -q "$out" e.txt && [ $ms -lt 2000 ] && echo 0 || echo 1)
done

# A sweep with one failing gait among good ones: the good ones finish, exit 1, the failed
# row says why, and it has no trajectory file.
cat >sweep.yaml <<'YAML'
library: s
ocp: { intervals: 20 }
gaits:
  - { name: w, type: walking, alpha: 0.4, F_w: 100, sweep: { u_max: [500, 0.5, 400] } }
YAML
"$gd" run sweep.yaml --out s_out --quiet >/dev/null 2>e.txt
rc=$?
check "sweep with a failing gait: exit 1 ($rc)" $([ $rc = 1 ] && echo 0 || echo 1)
check "its row names the Ipopt status" $(grep -q '^w_u_max0.5,.*,ipopt:Infeasible_Problem_Detected,' s_out/summary.csv && echo 0 || echo 1)
check "the good gaits are ok" $([ "$(grep -c '^w_u_max[0-9]*,.*,ok,' s_out/summary.csv)" = 2 ] && echo 0 || echo 1)
check "the failed gait has no trajectory files" $([ ! -e s_out/w_u_max0.5.csv ] && [ ! -e s_out/w_u_max0.5_track.csv ] && echo 0 || echo 1)
check "the good ones have theirs" $([ -s s_out/w_u_max500.csv ] && [ -s s_out/w_u_max400_track.csv ] && echo 0 || echo 1)
left=$(ls -a s_out | grep -c gd-tmp)
check "no temporary file left ($left)" $([ "$left" = 0 ] && echo 0 || echo 1)

# gnuplot failing while it draws beside the run: one that complains once and draws the rest
# (exit 1 at the end) and one whose input is cut off after 1500 bytes, inside the first block
# of every process (the header is 0.5 kB, a block 2 kB; it ends with blocks
# unanswered). The run still succeeds; no plot is kept, not even those drawn whole, the
# page says the plots failed, no temporary file is left. The animations, drawn by libgd
# beside gnuplot, are kept (two gaits, two each).
if command -v gnuplot >/dev/null; then
  real=$(command -v gnuplot)
  mkdir -p badgp/complains badgp/cut
  # gnuplot stays the run's own child (exec), as an installed one is: a wrapper's pipeline
  # would leave it an orphan, still drawing after the run has gone.
  printf '#!/bin/bash\nexec %s < <(echo no_such_command; cat)\n' "$real" >badgp/complains/gnuplot
  printf '#!/bin/bash\nexec %s < <(dd bs=1 count=1500 2>/dev/null)\n' "$real" >badgp/cut/gnuplot
  chmod +x badgp/complains/gnuplot badgp/cut/gnuplot
  printf 'library: p\nocp: { intervals: 20 }\nanalysis: { resonance: { points: 3 }, floquet: false }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: w }\n' >plots.yaml
  for how in complains cut; do
    PATH="$tmp/badgp/$how:$PATH" "$gd" run plots.yaml --out "p_$how" >/dev/null 2>e.txt
    rc=$?
    images=$(ls "p_$how/current" | grep -c -e '\.png$')
    gifs=$(ls "p_$how/current" | grep -c -e '\.gif$')
    left=$(find "p_$how" -name '.gd-tmp-*' | wc -l)
    check "gnuplot that $how: exit 0 ($rc), said, $images plots and $gifs animations kept, $left temporaries" \
      $([ $rc = 0 ] && grep -q 'plots not drawn: gnuplot failed' e.txt && [ "$images" = 0 ] && [ "$gifs" = 4 ] &&
        [ "$left" = 0 ] && grep -q 'gnuplot failed' "p_$how/index.html" && echo 0 || echo 1)
  done
fi

finish "failure-path"
