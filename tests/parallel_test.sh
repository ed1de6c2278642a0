#!/usr/bin/env bash
# The library CONFIG as 4 shards under GNU parallel (cluster/run-parallel.sh), merged: the
# summary must equal REF (the same library with --jobs 2; all columns but the timings).
# usage: parallel_test.sh GAITDESIGN CONFIG REF_DIR CLUSTER_DIR
set -u
gd=$1 cfgfile=$2 ref=$3 cluster=$4
same=$(dirname "$0")/scale/same_summary.sh
command -v parallel >/dev/null || { echo "SKIP: GNU parallel not installed"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
GAITDESIGN=$gd "$cluster/run-parallel.sh" "$cfgfile" "$tmp/lib" 4 2 >/dev/null 2>"$tmp/err"
rc=$?
[ $rc = 0 ] || cat "$tmp/err"
echo "$([ $rc = 0 ] && echo ok || echo FAIL)   4 shards under GNU parallel and the merge exit 0 ($rc)"
"$same" "$ref/summary.csv" "$tmp/lib/summary.csv"
same=$?
echo "$([ $same = 0 ] && echo ok || echo FAIL)   the merged summary equals --jobs 2 on one machine"
[ $rc = 0 ] && [ $same = 0 ]
