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

# ---- 3. Shard parts checked, not trusted ----
# forge FILE WHERE OFFSET HEX [keep]: writes the bytes at OFFSET of a part's header (WHERE
# h) or of its record WHERE, then puts that checksum right (FNV-1a 64) unless "keep" (and
# with a sixth argument drops the last 8 bytes). The
# layout: a header of 112 bytes and its checksum, then each record (gait, failed, the row
# of row_size bytes, at header offset 88) and its checksum; a row's status is its last
# 192 bytes.
forge() {
  perl -e '
    use strict; use integer;
    my ($file, $where, $off, $hex, $keep) = @ARGV;
    open(my $f, "+<:raw", $file) or die "$file: $!";
    local $/; my $d = <$f>;
    my $H = 112;
    my $R = 8 + unpack("l<", substr($d, 88, 4));
    sub fnv { my $h = -3750763034362895579; $h = ($h ^ $_) * 1099511628211 for unpack("C*", $_[0]); $h }
    my ($start, $len) = $where eq "h" ? (0, $H) : ($H + 8 + $where * ($R + 8), $R);
    my $b = pack("H*", $hex);
    substr($d, $start + $off, length $b) = $b;
    substr($d, $start + $len, 8) = pack("q<", fnv(substr($d, $start, $len))) unless $keep;
    $d = substr($d, 0, length($d) - 8) if @ARGV > 5;
    seek($f, 0, 0); print $f $d; truncate($f, length $d); close $f;' "$@"
}
"$gd" run tiny.yaml --out p3 --shard 0/2 --quiet >/dev/null 2>&1
"$gd" run tiny.yaml --out p3 --shard 1/2 --quiet >/dev/null 2>&1
rs=$(od -An -t d4 -j 88 -N 4 p3/shards/0-of-2/rows.bin 2>/dev/null | tr -d ' ')
rs=${rs:-1256}
status_at=$((8 + rs - 192))
# refused CASE WHERE OFFSET HEX [keep]: a fresh copy of the parts, part 0 forged, merged:
# exit 2 naming part 0's rows.bin (and the record when WHERE is one), nothing published.
refused() {
  local case=$1 where=$2
  shift 2
  rm -rf "f3_$case" && mkdir "f3_$case" && cp -a p3/shards "f3_$case/"
  forge "f3_$case/shards/0-of-2/rows.bin" "$where" "$@"
  "$gd" merge "f3_$case" --quiet >"f3_$case.out" 2>"f3_$case.err"
  local rc=$? named=1
  if [ "$where" = h ]; then
    grep -q "shards/0-of-2/rows.bin: .*refused" "f3_$case.err" && named=0
  else
    grep -q "shards/0-of-2/rows.bin: record $where: .*refused" "f3_$case.err" && named=0
  fi
  check "3: $case: exit 2 ($rc) naming part and record, nothing published ($(head -1 "f3_$case.err" | cut -c 1-160))" \
    $([ $rc = 2 ] && [ $named = 0 ] && [ ! -e "f3_$case/current" ] && echo 0 || echo 1)
}
refused "a status without its NUL" 0 $status_at "$(printf '41%.0s' $(seq 192))"
refused "a flipped bit in a number" 0 152 01 keep
refused "a comma in the status" 0 $status_at 6f6b2c78797a00
refused "a newline in the gait type" 0 136 77616c6b0a00
refused "a header claiming 0 rows" h 104 00000000
refused "a header claiming -1 rows" h 104 ffffffff
refused "a record claiming another shard's gait" 0 0 01000000
refused "a part of another build (its commit)" h 12 "$(printf 'ff%.0s' $(seq 8))"
refused "a part of another format version" h 8 01000000
refused "a truncated part" h 0 67 keep truncate
# A complete merge, then a part lost: the next merge does not publish the partial one.
rm -rf c3 && mkdir c3 && cp -a p3/shards c3/
"$gd" merge c3 --quiet >/dev/null 2>&1
rm c3/shards/1-of-2/rows.bin
"$gd" merge c3 --quiet >/dev/null 2>c3.err
rc=$?
check "3: a partial merge over a complete one: exit 2 ($rc), the complete summary kept" \
  $([ $rc = 2 ] && [ "$(status_count c3/summary.csv ok)" = 2 ] && echo 0 || echo 1)
rm -rf h3 && mkdir h3 && cp -a p3/shards h3/ && mkdir h3/shards/0-of-2147483647
timeout 20 "$gd" merge h3 --quiet >/dev/null 2>h3.err
rc=$?
check "3: a stray part 0-of-2147483647: exit 2 ($rc) at once, named" \
  $([ $rc = 2 ] && grep -q "0-of-2147483647" h3.err && echo 0 || echo 1)

# ---- 4. analyze beside a run's results ----
"$gd" run tiny.yaml --out a4 --quiet >/dev/null 2>&1
"$gd" analyze tiny.yaml --out a4 --quiet >/dev/null 2>a4.err
rc=$?
check "4: analyze into a run's directory: exit 0 ($rc), summary.csv and the gait files kept" \
  $([ $rc = 0 ] && [ "$(status_count a4/summary.csv ok)" = 2 ] && [ -s a4/w.csv ] && [ -s a4/f.csv ] &&
    echo 0 || echo 1)
check "4: its own files in DIR/analyze" \
  $([ -s a4/analyze/analysis.csv ] && cmp -s a4/analyze/config.yaml tiny.yaml && echo 0 || echo 1)
# analyze --wait queued behind a run: it runs after the run has published, beside its results.
"$gd" run slow.yaml --out a4w --jobs 2 --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s a4w/.gaitdesign.lock ] && break; sleep 0.02; done
"$gd" analyze tiny.yaml --out a4w --wait --quiet >/dev/null 2>&1 &
apid=$!
kill_workers $pid # its gaits end (crashed, not run): it publishes, then analyze runs
wait $pid
wait $apid
rc=$?
check "4: analyze --wait behind a run: exit 0 ($rc), the run's summary kept" \
  $([ $rc = 0 ] && [ -e a4w/summary.csv ] && [ -s a4w/analyze/analysis.csv ] && echo 0 || echo 1)

# ---- 5. Publishing removes and replaces only what the tool wrote ----
mkdir -p o5/gen-7-notes && echo mine >o5/gen-7-notes/n.txt && echo mine >o5/gen-99.bak &&
  echo mine >o5/.stage-notes && echo mine >o5/notes.txt
"$gd" run tiny.yaml --out o5 --quiet >/dev/null 2>&1
"$gd" run tiny.yaml --out o5 --quiet >/dev/null 2>&1
rc=$?
check "5: unknown names in DIR (gen-7-notes/, gen-99.bak, .stage-notes) left alone (exit $rc)" \
  $([ $rc = 0 ] && [ -f o5/gen-7-notes/n.txt ] && [ -f o5/gen-99.bak ] && [ -f o5/.stage-notes ] &&
    [ -f o5/notes.txt ] && echo 0 || echo 1)
for f in config.yaml index.html; do
  rm -rf "u5$f" && mkdir "u5$f" && echo mine >"u5$f/$f"
  "$gd" run tiny.yaml --out "u5$f" --quiet >/dev/null 2>u5.err
  rc=$?
  check "5: a user's own $f in DIR: exit 2 ($rc) naming it, kept, nothing published" \
    $([ $rc = 2 ] && grep -q "u5$f/$f" u5.err && [ "$(cat "u5$f/$f")" = mine ] &&
      [ ! -e "u5$f/current" ] && echo 0 || echo 1)
done
printf 'library: g5\nocp: { intervals: 20 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: gen-5, type: free, alpha: 0.4 }\n' >g5.yaml
for _ in 1 2 3; do "$gd" run g5.yaml --out g5 --quiet >/dev/null 2>&1; done
check "5: a gait named gen-5 keeps its links after three runs" \
  $([ -s g5/gen-5.csv ] && [ -s g5/gen-5_track.csv ] && echo 0 || echo 1)
mkdir -p o5m && "$gd" run tiny.yaml --out o5m --quiet >/dev/null 2>&1
ln -sfn gen-9223372036854775807 o5m/current
"$gd" run tiny.yaml --out o5m --quiet >/dev/null 2>o5m.err
rc=$?
check "5: current -> gen-9223372036854775807: exit 2 ($rc) naming it, no overflow" \
  $([ $rc = 2 ] && grep -q "o5m/current" o5m.err && echo 0 || echo 1)

# ---- 6. Integers in decimal, no hexadecimal floats, one document ----
refused_config() { # name, key, expected message part, yaml (printf %b)
  printf '%b' "$4" >"$1.yaml"
  "$gd" analyze "$1.yaml" --out "o6_$1" --quiet >/dev/null 2>"$1.err"
  local rc=$?
  check "6: $1: exit 2 ($rc) naming file, line, key ($(head -1 "$1.err"))" \
    $([ $rc = 2 ] && grep -q "^gaitdesign: $1.yaml:[0-9]*: key '[^']*$2'.*$3" "$1.err" &&
      [ ! -e "o6_$1" ] && echo 0 || echo 1)
}
base6='library: n6\nocp: { intervals: 20 }\nanalysis: { resonance: { points: 3 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n'
refused_config octal_points points 'leading zero' "$(printf '%s' "$base6" | sed 's/points: 3/points: 010/')"
refused_config octal_08 points 'leading zero' "$(printf '%s' "$base6" | sed 's/points: 3/points: 08/')"
refused_config octal_intervals intervals 'leading zero' "$(printf '%s' "$base6" | sed 's/intervals: 20/intervals: 0200/')"
refused_config hex_float alpha 'hexadecimal' "$(printf '%s' "$base6" | sed 's/alpha: 0.4/alpha: 0x1p-1/')"
refused_config two_documents '(document)' 'second YAML document' "$base6---\\n$base6"

# ---- 7. Limits that fail fast ----
{ printf 'library: deep\ngaits: '; head -c 200000 /dev/zero | tr '\0' '['; head -c 200000 /dev/zero | tr '\0' ']'; echo; } >deep.yaml
timeout 20 "$gd" analyze deep.yaml --out o7d --quiet >/dev/null 2>o7d.err
rc=$?
check "7: nesting 200,000 deep: exit 2 ($rc) at once, naming file, line, key" \
  $([ $rc = 2 ] && grep -q "^gaitdesign: deep.yaml:2: key '(document)': nested more than" o7d.err && echo 0 || echo 1)
# 20 entries of a 100 x 100 sweep: 200,000 gaits from a small file.
big() { # entries, values per key
  echo 'library: big'
  echo 'analysis: { resonance: { points: 0 }, floquet: false }'
  echo 'gaits:'
  for e in $(seq "$1"); do
    echo "  - { name: g$e, type: walking, alpha: 0.4, F_w: 100, sweep: { F_w: [$(seq -s, 1 "$2")], u_max: [$(seq -s, 1 "$2")] } }"
  done
}
big 20 100 >big.yaml
timeout 60 "$gd" run big.yaml --out o7b --quiet >/dev/null 2>o7b.err
rc=$?
check "7: a small file expanding to 200,000 gaits: exit 2 ($rc) naming the limit" \
  $([ $rc = 2 ] && grep -q "^gaitdesign: big.yaml:[0-9]*: key 'gaits\[1\].sweep': .*more than 10000 gaits.*max_gaits" o7b.err &&
    [ ! -e o7b ] && echo 0 || echo 1)
# Loaded and run as a part that holds none of its 4,000 chains: the load alone.
{ big 2 100; echo 'limits: { max_gaits: 20000 }'; } >big2.yaml
"$gd" run big2.yaml --out o7c --shard 99998/99999 >/dev/null 2>o7c.err
rc=$?
check "7: limits: { max_gaits: 20000 } lets 20,000 gaits load (exit $rc)" \
  $([ $rc = 0 ] && echo 0 || echo 1)
check "7: the expansion says how far it has come ($(head -1 o7c.err))" \
  $(grep -q "^expanding the library: 10000 gaits" o7c.err && grep -q "^expanding the library: 20000 gaits" o7c.err &&
    echo 0 || echo 1)
{ big 1 2; echo 'limits: { max_gaits: 0 }'; } >big0.yaml
"$gd" analyze big0.yaml --out o7z --quiet >/dev/null 2>o7z.err
rc=$?
check "7: limits.max_gaits 0: exit 2 ($rc) naming the key" \
  $([ $rc = 2 ] && grep -q "key 'limits.max_gaits'" o7z.err && echo 0 || echo 1)

# ---- 8. Streams: a closed pipe, closed descriptors, a full stdout ----
# 30 gaits (no solve: max_iter 0): a table longer than a pipe's buffer of stdio.
cat >many.yaml <<'YAML'
library: many
ocp: { intervals: 20, max_iter: 0 }
analysis: { resonance: { points: 0 }, floquet: false }
animation: { cycles: 0 }
gaits:
  - { name: m, type: free, alpha: 0.4, sweep: { alpha: [0.20, 0.21, 0.22, 0.23, 0.24, 0.25, 0.26, 0.27, 0.28, 0.29, 0.30, 0.31, 0.32, 0.33, 0.34, 0.35, 0.36, 0.37, 0.38, 0.39, 0.40, 0.41, 0.42, 0.43, 0.44, 0.45, 0.46, 0.47, 0.48, 0.49] } }
YAML
"$gd" run many.yaml --out p8 --shard 0/1 --quiet >/dev/null 2>&1
"$gd" merge p8 --quiet 2>p8.err | :
rc=${PIPESTATUS[0]}
check "8: merge | (a reader gone): publishes, no staging left, exit 1 ($rc) saying so" \
  $([ $rc = 1 ] && [ -s p8/summary.csv ] && ! ls -a p8 | grep -q '^\.stage-' &&
    grep -q "cannot write to stdout" p8.err && echo 0 || echo 1)
"$gd" run many.yaml --out r8 --quiet 2>r8.err | :
rc=${PIPESTATUS[0]}
check "8: run | (a reader gone): publishes, exit 1 ($rc) saying so" \
  $([ $rc = 1 ] && [ -s r8/summary.csv ] && grep -q "cannot write to stdout" r8.err && echo 0 || echo 1)
# stderr closed: the lock would be descriptor 2 and get the progress lines.
"$gd" run tiny.yaml --out c8 >/dev/null 2>&-
rc=$?
"$gd" run tiny.yaml --out c8all <&- >&- 2>&-
rc_all=$?
check "8: stderr closed, and 0-2 closed: exit 0 ($rc, $rc_all), each lock holds the pid alone" \
  $([ $rc = 0 ] && [ $rc_all = 0 ] && grep -qx '[0-9]*' c8/.gaitdesign.lock &&
    grep -qx '[0-9]*' c8all/.gaitdesign.lock && echo 0 || echo 1)
if [ -w /dev/full ]; then
  "$gd" analyze tiny.yaml --out f8 --quiet >/dev/full 2>f8.err
  rc=$?
  check "8: stdout on a full disk (/dev/full): exit 1 ($rc), said" \
    $([ $rc = 1 ] && grep -q "cannot write to stdout: No space left" f8.err && echo 0 || echo 1)
fi

# ---- 9. Litter, budget rows, --wait ----
# What a shard killed with -9 leaves in its part: a temporary under its (dead) pid.
rm -rf l9 && mkdir l9 && cp -a p3/shards l9/
echo half >l9/shards/0-of-2/.gd-tmp-999999-rows.bin
echo half >l9/shards/1-of-2/.gd-tmp-999999-w.csv
"$gd" run tiny.yaml --out l9 --shard 0/2 --quiet >/dev/null 2>&1
check "9: a re-run of the shard removes its part's temporaries" \
  $([ ! -e l9/shards/0-of-2/.gd-tmp-999999-rows.bin ] && echo 0 || echo 1)
"$gd" merge l9 --quiet >/dev/null 2>&1
check "9: a merge removes the temporaries of the parts it joins" \
  $([ ! -e l9/shards/1-of-2/.gd-tmp-999999-w.csv ] && echo 0 || echo 1)
printf 'library: budget\nocp: { intervals: 20, time_budget: 1e-6 }\nanalysis: { resonance: { points: 0 }, floquet: false }\nanimation: { cycles: 0 }\ngaits:\n  - { name: w, type: walking, alpha: 0.4, F_w: 100 }\n' >budget.yaml
"$gd" run budget.yaml --out b9 --quiet >/dev/null 2>&1
cols=$(awk -F, 'NR == 1 { for (c = 1; c <= NF; c++) k[$c] = c }
                NR == 2 { print $k["status"], $k["omega_opt"], $k["T_opt"], $k["effort_rms"] }' b9/summary.csv)
check "9: a row over its time budget has no results ($cols)" \
  $([ "$cols" = "ocp:time_budget nan nan nan" ] && echo 0 || echo 1)
"$gd" run slow.yaml --out w9 --jobs 2 --quiet >/dev/null 2>&1 &
pid=$!
for _ in $(seq 100); do [ -s w9/.gaitdesign.lock ] && break; sleep 0.02; done
"$gd" run tiny.yaml --out w9 --wait >/dev/null 2>w9.err &
wpid=$!
kill_workers $pid
wait $pid
wait $wpid
check "9: --wait says whom it waits for (pid $pid)" \
  $(grep -q "waiting for w9: in use by another run (pid $pid," w9.err && echo 0 || echo 1)

finish security
