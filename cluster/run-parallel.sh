#!/bin/bash
# A gait library as N shards run by GNU parallel, then merged:
#   cluster/run-parallel.sh CONFIG DIR N [JOBS] [parallel options...]
# JOBS shards at a time (default: one per core); further options go to parallel, for
# example --sshloginfile FILE to spread the shards over machines that share DIR. A shard
# that fails is named by the merge; run it again with
#   gaitdesign run CONFIG --out DIR --shard K/N
# and merge again (gaitdesign merge DIR). Exits with the merge's status.
set -uo pipefail
if [ $# -lt 3 ]; then
  echo "usage: run-parallel.sh CONFIG DIR N [JOBS] [parallel options...]" >&2
  exit 2
fi
config=$(realpath "$1")
out=$(realpath -m "$2")
n=$3
jobs=${4:-0}
shift $(($# < 4 ? 3 : 4))
gd=${GAITDESIGN:-gaitdesign}
# One gait at a time per shard (--jobs defaults to every CPU): parallel runs the shards side
# by side.
seq 0 $((n - 1)) | parallel --will-cite --halt never -j "$jobs" "$@" \
  "$gd" run "$config" --out "$out" --shard {}/"$n" --jobs 1 --quiet
exec "$gd" merge "$out"
