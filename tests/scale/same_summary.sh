#!/usr/bin/env bash
# same_summary.sh A.csv B.csv: exit 0 when the two summaries agree in every column but the
# timings (headers ending in _ms), byte for byte; else print the first difference.
set -u
for f in "$1" "$2"; do # two missing files would strip to the same nothing
  [ -s "$f" ] || { echo "no summary: $f"; exit 1; }
done
strip() { # drops the timing columns
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /_ms$/ }
           { out = ""; for (i = 1; i <= NF; i++) if (keep[i]) out = out (out == "" ? "" : ",") $i; print out }' "$1"
}
diff <(strip "$1") <(strip "$2") | head -5
[ "${PIPESTATUS[0]}" = 0 ]
