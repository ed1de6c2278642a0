#!/usr/bin/env bash
# Shards and merge (SPEC 9.6): N = 1, 3 and 7 parts of one library merge to the summary of a
# single run (all columns but the timings) and to the same analysis, per-gait and plot
# data files; a killed shard is named by the merge, which exits 1 with the rows it has; re-
# running that shard replaces only its part and completes the library.
. "$(dirname "$0")/lib.sh"
cfgfile=$2
same=$tests_dir/scale/same_summary.sh
bg=
at_exit '[ -z "$bg" ] || kill $bg 2>/dev/null'
# The data files a merge writes besides summary.csv, compared byte for byte.
same_data() {
  local a=$1 b=$2 f
  for f in "$a"/*.csv; do
    [ "$(basename "$f")" = summary.csv ] && continue
    cmp -s "$f" "$b/$(basename "$f")" || { echo "  differs: $(basename "$f")"; return 1; }
  done
}

"$gd" run "$cfgfile" --out "$tmp/ref" --jobs 2 --quiet >/dev/null
check "single run exits 0" $?

for n in 1 3 7; do
  seq 0 $((n - 1)) | xargs -P 2 -I{} "$gd" run "$cfgfile" --out "$tmp/n$n" --shard {}/$n --quiet >/dev/null
  check "$n shards exit 0" $?
  "$gd" merge "$tmp/n$n" --quiet >/dev/null 2>"$tmp/merge$n.err"
  check "merge of $n shards exits 0 ($(cat "$tmp/merge$n.err"))" $?
  "$same" "$tmp/ref/summary.csv" "$tmp/n$n/summary.csv"
  check "merge of $n shards: the single run's summary" $?
  same_data "$tmp/ref" "$tmp/n$n"
  check "merge of $n shards: the single run's data files" $?
done

# A shard killed mid-run: its old rows are gone at its start, so the merge sees no rows.
for k in 0 2; do cp "$tmp/n3/shards/$k-of-3/rows.bin" "$tmp/rows$k.bin"; done
"$gd" run "$cfgfile" --out "$tmp/n3" --shard 1/3 --quiet >/dev/null 2>&1 &
bg=$!
for _ in $(seq 200); do [ -f "$tmp/n3/shards/1-of-3/rows.bin" ] || break; sleep 0.05; done
kill -9 $bg 2>/dev/null
wait $bg 2>/dev/null
bg=
# Its workers end with it (PDEATHSIG), a moment later: until then they hold DIR's shared lock
# and a merge is refused as "in use" (seen under ASan), which is not what is checked here.
for _ in $(seq 200); do pgrep -f -- "--out $tmp/n3 --shard 1/3" >/dev/null || break; sleep 0.05; done
# Over the complete generation of the first merge it publishes nothing (exit 2); the same
# parts alone in a directory of their own are merged, the missing part named.
"$gd" merge "$tmp/n3" --quiet >/dev/null 2>"$tmp/over.err"
rc=$?
check "merge with a killed shard over a complete generation: exit 2 ($rc), nothing published" \
  $([ $rc = 2 ] && grep -q "not published over it" "$tmp/over.err" &&
    ! grep -q ',shard:missing,' "$tmp/n3/summary.csv" && echo 0 || echo 1)
mkdir "$tmp/n3k" && cp -a "$tmp/n3/shards" "$tmp/n3k/"
"$gd" merge "$tmp/n3k" --quiet >/dev/null 2>"$tmp/killed.err"
rc=$?
check "merge with a killed shard exits 1 ($rc)" $([ $rc = 1 ] && echo 0 || echo 1)
grep -q "shard 1/3 started but did not finish" "$tmp/killed.err"
check "the merge names the killed shard ($(head -1 "$tmp/killed.err"))" $?
missing=$(grep -c ',shard:missing,' "$tmp/n3k/summary.csv")
rows=$(($(wc -l <"$tmp/n3k/summary.csv") - 1))
theirs=$(sed -n 's/^gaits: //p' "$tmp/n3k/shards/1-of-3/run.yaml")
check "the summary keeps every row, $missing of $rows marked shard:missing (the shard's $theirs)" \
  $([ "$rows" = 15 ] && [ "$missing" = "$theirs" ] && [ "$missing" -gt 0 ] && echo 0 || echo 1)

"$gd" run "$cfgfile" --out "$tmp/n3" --shard 1/3 --quiet >/dev/null
check "re-running the shard exits 0" $?
for k in 0 2; do cmp -s "$tmp/rows$k.bin" "$tmp/n3/shards/$k-of-3/rows.bin" || k=bad; done
check "re-running a shard leaves the other parts alone" $([ "$k" = 2 ] && echo 0 || echo 1)
"$gd" merge "$tmp/n3" --quiet >/dev/null
check "merge after the re-run exits 0" $?
"$same" "$tmp/ref/summary.csv" "$tmp/n3/summary.csv"
check "merge after the re-run: the single run's summary" $?

# run --merge takes the config and checks that the parts ran it.
"$gd" run "$cfgfile" --out "$tmp/n7" --merge --quiet >/dev/null
check "run --merge exits 0" $?
printf 'library: other\ngaits:\n  - { name: w, type: free, alpha: 0.4 }\n' >"$tmp/other.yaml"
"$gd" run "$tmp/other.yaml" --out "$tmp/n7" --merge --quiet >/dev/null 2>"$tmp/other.err"
rc=$?
check "run --merge with another config exits 2 ($rc)" $([ $rc = 2 ] && grep -q "not the config of the shards" "$tmp/other.err" && echo 0 || echo 1)
"$gd" merge "$tmp/ref" --quiet >/dev/null 2>&1
check "merge of a directory without shards exits 2" $([ $? = 2 ] && echo 0 || echo 1)
"$gd" run "$cfgfile" --shard 3/3 --out "$tmp/x" >/dev/null 2>&1
check "--shard 3/3 is bad usage (exit 2)" $([ $? = 2 ] && echo 0 || echo 1)

finish shard
