#!/usr/bin/env bash
# The library CONFIG as 4 shards under GNU parallel (cluster/run-parallel.sh), merged: the
# summary must equal REF (the same library with --jobs 2; all columns but the timings);
# nothing it started outlives it.
# usage: parallel_test.sh GAITDESIGN CONFIG REF_DIR CLUSTER_DIR
set -u
gd=$1 cfgfile=$2 ref=$3 cluster=$4
same=$(dirname "$0")/scale/same_summary.sh
command -v parallel >/dev/null || { echo "SKIP: GNU parallel not installed"; exit 77; }
tmp=$(mktemp -d)
# Whatever this run starts (parallel, its shards, the merge) carries GD_PARALLEL_TEST=$tmp in
# its environment; on any exit, and by the guard if this shell is killed outright (a ctest
# timeout), what still runs with it is killed and $tmp removed.
cat >"$tmp/cleanup.sh" <<'SH'
bash "$GD_KILL_MARKED" "GD_PARALLEL_TEST=$1" "$1" "$2"
SH
. "$(dirname "$0")/guard.sh"
gd_guard "$tmp"
GD_PARALLEL_TEST=$tmp GAITDESIGN=$gd "$cluster/run-parallel.sh" "$cfgfile" "$tmp/lib" 4 2 \
  >/dev/null 2>"$tmp/err" &
wait $!
rc=$?
[ $rc = 0 ] || cat "$tmp/err"
echo "$([ $rc = 0 ] && echo ok || echo FAIL)   4 shards under GNU parallel and the merge exit 0 ($rc)"
"$same" "$ref/summary.csv" "$tmp/lib/summary.csv"
same=$?
echo "$([ $same = 0 ] && echo ok || echo FAIL)   the merged summary equals --jobs 2 on one machine"
[ $rc = 0 ] && [ $same = 0 ]
