#!/usr/bin/env bash
# Command-line contract (SPEC 6, 7): exit status 2 with file, line and key for every bad
# config; the built-in library from any directory; the paper's finding in analysis.csv.
. "$(dirname "$0")/lib.sh"
bad() { # name, key expected in the message, yaml
  printf '%b' "$3" >"$tmp/$1.yaml"
  (cd "$tmp" && "$gd" analyze "$1.yaml" --out "$tmp/out_$1" --quiet) >"$tmp/$1.log" 2>&1
  local rc=$?
  grep -q "$1.yaml:[0-9]*: key '[^']*$2" "$tmp/$1.log"
  local named=$?
  check "bad config $1 exits 2 ($rc) naming $2" $([ $rc = 2 ] && [ $named = 0 ] && echo 0 || echo 1)
}
bad unknown colour 'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100, colour: red }\n'
bad wrongtype alpha 'library: x\ngaits:\n  - { name: w, type: walking, alpha: wide, F_w: 100 }\n'
bad missing F_w 'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4 }\n'
bad mass leg_mass 'library: x\nmodel: { leg_mass: 0 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n'
bad length leg_length 'library: x\nmodel: { leg_length: -2 }\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n'
bad alpha alpha 'library: x\ngaits:\n  - { name: w, type: walking, alpha: 1.7, F_w: 100 }\n'
bad delta delta 'library: x\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 1.2, gamma: 5e4 }\n'
bad sweptmass 'sweep.leg_mass\[1\]' 'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100, sweep: { leg_mass: [5, -5] } }\n'
bad match match_area 'library: x\ngaits:\n  - { name: j, type: jogging, alpha: 0.4, delta: 0.3, match_area: ghost }\n'
# The message names the fix, in our words (exit 2, file, line and key as above).
said() { # name, text the message must hold, yaml
  printf '%b' "$3" >"$tmp/$1.yaml"
  (cd "$tmp" && "$gd" analyze "$1.yaml" --out "$tmp/out_$1" --quiet) >"$tmp/$1.log" 2>&1
  local rc=$?
  grep -qF "$2" "$tmp/$1.log"
  local named=$?
  check "bad config $1 exits 2 ($rc) saying: $2" $([ $rc = 2 ] && [ $named = 0 ] && echo 0 || echo 1)
}
said misspelt "misspelt.yaml:2: key 'model.leg_stifness': unknown key 'leg_stifness'; did you mean \`leg_stiffness\`?" 'library: x\nmodel: { leg_stifness: 100 }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n'
said enumtypo "enumtypo.yaml:3: key 'gaits[0].type': 'running' is not one of walking, jogging, free" 'library: x\ngaits:\n  - { name: w, type: running, alpha: 0.4, F_w: 100 }\n'
said sweepscalar "sweepscalar.yaml:3: key 'gaits[0].sweep.F_w': expected a list of values, got a single value: write \`F_w: [100]\`" 'library: x\ngaits:\n  - { name: w, type: walking, alpha: 0.4, sweep: {F_w: 100} }\n'

(cd "$tmp" && "$gd" analyze nothere.yaml --quiet) >"$tmp/nf.log" 2>&1
check "a missing config file exits 2" $([ $? = 2 ] && echo 0 || echo 1)
(cd "$tmp" && "$gd" analyze --bogus) >/dev/null 2>&1
check "an unknown option exits 2" $([ $? = 2 ] && echo 0 || echo 1)
touch "$tmp/file"
(cd "$tmp" && "$gd" analyze --out "$tmp/file/sub" --quiet) >/dev/null 2>&1
check "an unusable output directory exits 2" $([ $? = 2 ] && echo 0 || echo 1)

# Built-in library from an unrelated directory, default output directory.
mkdir -p "$tmp/elsewhere"
(cd "$tmp/elsewhere" && "$gd" analyze --quiet) >"$tmp/an.txt" 2>"$tmp/an.err"
check "analyze with no argument exits 0" $?
csv="$tmp/elsewhere/outputs/paper-fig1c/analysis.csv"
check "analysis.csv written to outputs/<library>" $([ -f "$csv" ] && echo 0 || echo 1)
check "--quiet keeps stderr empty" $([ ! -s "$tmp/an.err" ] && echo 0 || echo 1)
rows=$(($(wc -l <"$csv") - 1))
check "six gaits listed ($rows)" $([ "$rows" = 6 ] && echo 0 || echo 1)
check "the table on stdout lists six gaits" \
  $([ "$(grep -c -E '^(walk|jog)_F' "$tmp/an.txt")" = 6 ] && echo 0 || echo 1)
# Paper's finding: every walking shift of omega_ql from omega_lin is at least ten times
# every jogging shift.
awk -F, 'NR > 1 { s = ($11 - $10) / $10; if (s < 0) s = -s;
                  if ($2 == "walking") { if (mw == "" || s < mw) mw = s }
                  if ($2 == "jogging") { if (s > mj) mj = s } }
         END { printf "walking shift >= %.4f%%, jogging shift <= %.4f%%\n", 100*mw, 100*mj;
               exit !(mw >= 10 * mj && mj > 0) }' "$csv"
check "walking shift is at least ten times the jogging shift" $?
# Provenance (SPEC 9.6): the built-in library's config.yaml is its embedded text, the copy
# of configs/paper.yaml.
cmp -s "$tmp/elsewhere/outputs/paper-fig1c/config.yaml" "$(dirname "$0")/../configs/paper.yaml"
check "analyze: config.yaml is the built-in configs/paper.yaml" $?
# A second analyze replaces the file whole and leaves no temporary behind.
(cd "$tmp/elsewhere" && "$gd" analyze --quiet >/dev/null 2>&1)
left=$(ls -a "$tmp/elsewhere/outputs/paper-fig1c" | grep -c gd-tmp)
check "no temporary files left ($left)" $([ "$left" = 0 ] && echo 0 || echo 1)

# The runs below check the command line, not the analyses: without the stages they do not
# look at (Floquet multipliers, animations; the resonance curve short or off), which cost
# most of a run.
light='analysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\n'

# A failed solve is a row with its status, the other gaits still run, exit status 1. (The
# other gait's Floquet multipliers are kept: this is the sanitizer pass's run of them.)
printf 'library: f\nanalysis: { resonance: { points: 0 } }\nanimation: { cycles: 0 }\ngaits:\n  - { name: short, type: walking, alpha: 0.4, F_w: 100, max_iter: 1 }\n  - { name: free, type: free, alpha: 0.4 }\n' >"$tmp/fail.yaml"
(cd "$tmp" && "$gd" run fail.yaml --out "$tmp/fail" --quiet) >"$tmp/fail.log" 2>&1
check "a failed gait makes run exit 1" $([ $? = 1 ] && echo 0 || echo 1)
grep -q '^short,.*,ipopt:Maximum_Iterations_Exceeded,' "$tmp/fail/summary.csv"
check "the failed gait's row names its Ipopt status" $?
grep -q '^free,.*,ok,' "$tmp/fail/summary.csv"
check "the other gait still ran" $?

# Weak springs: the exact model slides; the run must finish and say so, not hang.
printf "library: weak\n$light"'model: { leg_stiffness: 0, hip_stiffness: 10 }\ngaits:\n  - { name: weak, type: walking, alpha: 0.4, F_w: 150 }\n' >"$tmp/weak.yaml"
(cd "$tmp" && timeout 120 "$gd" run weak.yaml --out "$tmp/weak" --quiet) >"$tmp/weak.log" 2>&1
rc=$?
check "a sliding gait's run finishes with exit 0 or 1 ($rc)" $([ $rc = 0 ] || [ $rc = 1 ] && echo 0 || echo 1)
# (its optimum also sits on the period bracket: the status says that first)
grep -Eq '^weak,.*,(sliding|ocp:period_at_bound),' "$tmp/weak/summary.csv"
check "its row says why it failed" $?

# --jobs 2 gives the same rows as --jobs 1, in the config's order (solve_ms, column 19,
# is a wall time and differs from run to run). The resonance curve is short (5 points), so
# that its plot and its columns are there.
par_gaits='gaits:\n  - { name: walk, type: walking, alpha: 0.4, F_w: 100, sweep: { F_w: [90, 110, 130] } }\n  - { name: jog, type: jogging, alpha: 0.4, delta: 0.3, match_area: walk }\n  - { name: free, type: free, alpha: 0.4 }\n'
printf 'library: par\nanalysis: { resonance: { points: 5 }, floquet: false }\nanimation: { cycles: 0 }\n'"$par_gaits" >"$tmp/par.yaml"
(cd "$tmp" && "$gd" run par.yaml --out "$tmp/j1" --jobs 1 --quiet >/dev/null 2>&1)
r1=$?
(cd "$tmp" && "$gd" run par.yaml --out "$tmp/j2" --jobs 2 --quiet >/dev/null 2>&1)
r2=$?
check "run --jobs 1 and --jobs 2 exit 0 ($r1, $r2)" $([ $r1 = 0 ] && [ $r2 = 0 ] && echo 0 || echo 1)
cmp -s <(cut -d, -f1-18,20- "$tmp/j1/summary.csv") <(cut -d, -f1-18,20- "$tmp/j2/summary.csv")
check "--jobs 2 summary rows are byte-identical to --jobs 1 (but solve_ms)" $?
check "seven gaits in config order" $([ "$(cut -d, -f1 "$tmp/j2/summary.csv" | tr '\n' ' ')" = "gait walk_F_w90 walk_F_w110 walk_F_w130 jog_F_w90 jog_F_w110 jog_F_w130 free " ] && echo 0 || echo 1)
cmp -s "$tmp/j1/walk_F_w110.csv" "$tmp/j2/walk_F_w110.csv"
check "a gait's trajectory file is identical too" $?
cmp -s "$tmp/par.yaml" "$tmp/j2/config.yaml"
check "run: config.yaml is the config file byte for byte" $?
grep -q '^command: \[.*"--jobs", "2",' "$tmp/j2/run.yaml" && grep -q '^shard: all$' "$tmp/j2/run.yaml" &&
  grep -q '^status: finished$' "$tmp/j2/run.yaml" && grep -q '^end: ' "$tmp/j2/run.yaml"
check "run: run.yaml records the command line, the shard and the end" $?

# Plots: valid PNG files when gnuplot is present; the data and script when it is not.
if command -v gnuplot >/dev/null; then
  pngs=0; badpng=0
  for f in "$tmp/j2"/*.png; do
    pngs=$((pngs + 1))
    [ "$(head -c 8 "$f" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] || badpng=$((badpng + 1))
  done
  check "plots drawn ($pngs PNG files, $badpng invalid)" $([ $pngs -ge 15 ] && [ $badpng = 0 ] && echo 0 || echo 1)
  for f in fig1a_angle fig1b_force fig1c_frequencies walk_F_w90_cycle walk_F_w90_track sweep_walk sweep_jog; do
    [ -s "$tmp/j2/$f.png" ] || { echo "missing $f.png"; badpng=1; }
  done
  check "Figure 1(a-c), per-gait and sweep plots present" $badpng
  # The run draws beside its gaits what plots.gp draws: the script redraws every image
  # byte for byte.
  mkdir "$tmp/redraw" && cp "$tmp/j2/current"/* "$tmp/redraw"/
  (cd "$tmp/redraw" && gnuplot -e "prefix='re_'" plots.gp >/dev/null 2>&1)
  same=0; differ=0
  for f in "$tmp/redraw"/*.png; do
    case ${f##*/} in re_*) continue ;; esac
    if cmp -s "$f" "$tmp/redraw/re_${f##*/}"; then same=$((same + 1)); else differ=$((differ + 1)); fi
  done
  check "plots.gp redraws the run's images byte for byte ($same the same, $differ not)" \
    $([ $same -ge 15 ] && [ $differ = 0 ] && echo 0 || echo 1)
  # More jobs than gnuplot processes (at most 16), with more images than that left to draw
  # after the last gait (one-cycle animations), draws the same images as --jobs 2.
  sed 's/cycles: 0/cycles: 1/' "$tmp/par.yaml" >"$tmp/par_anim.yaml"
  for j in 2 20; do
    (cd "$tmp" && "$gd" run par_anim.yaml --out "$tmp/a$j" --jobs $j --quiet >/dev/null 2>&1)
  done
  n2=$(ls "$tmp/a2/current"/*.png "$tmp/a2/current"/*.gif 2>/dev/null | wc -l)
  n20=$(ls "$tmp/a20/current"/*.png "$tmp/a20/current"/*.gif 2>/dev/null | wc -l)
  check "--jobs 20 draws the images --jobs 2 does ($n20 of $n2 PNG and GIF files)" \
    $([ "$n2" -ge 20 ] && [ "$n20" = "$n2" ] && echo 0 || echo 1)
fi
mkdir -p "$tmp/nognu"
for t in cat cut head; do ln -sf "$(command -v $t)" "$tmp/nognu/$t"; done
(cd "$tmp" && PATH="$tmp/nognu" "$gd" run par.yaml --out "$tmp/ng" --jobs 2 >/dev/null 2>"$tmp/ng.err")
rc=$?
n=$(grep -c "gnuplot is not installed" "$tmp/ng.err")
check "without gnuplot: exit $rc, said once ($n), data and script written" \
  $([ $rc = 0 ] && [ "$n" = 1 ] && [ -s "$tmp/ng/plots.gp" ] && [ -s "$tmp/ng/contact_forces.csv" ] && [ -s "$tmp/ng/frequencies.csv" ] && [ -s "$tmp/ng/sweep_walk.csv" ] && ! ls "$tmp/ng"/*.png >/dev/null 2>&1 && echo 0 || echo 1)

# Ctrl-C: a second run interrupted by SIGINT leaves the first run's summary whole, says
# what it did not finish, exits 130, and leaves no temporary file. It runs the library with
# every stage (seconds of work per gait), so that it is still at work when the signal comes.
printf 'library: par\n'"$par_gaits" >"$tmp/par_full.yaml"
before=$(md5sum <"$tmp/j1/summary.csv")
(cd "$tmp" && exec "$gd" run par_full.yaml --out "$tmp/j1" --jobs 2 >/dev/null 2>"$tmp/int.err") &
pid=$!
sleep 0.7
kill -INT $pid
wait $pid
rc=$?
after=$(md5sum <"$tmp/j1/summary.csv")
left=$(ls -a "$tmp/j1" | grep -c gd-tmp)
check "SIGINT: exit 130 ($rc), summary.csv intact, no temporaries ($left)" \
  $([ $rc = 130 ] && [ "$before" = "$after" ] && [ "$left" = 0 ] && echo 0 || echo 1)
grep -q "not finished:" "$tmp/int.err"
check "SIGINT: says which gaits it did not finish" $?

finish cli
