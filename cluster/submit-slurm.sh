#!/bin/bash
# Submits a gait library to Slurm as N shards (one job array) and a merge job that starts
# when every shard has succeeded:
#   cluster/submit-slurm.sh CONFIG DIR N [sbatch options...]
# DIR must be on a file system every node sees. The options (for example --partition,
# --time, --cpus-per-task, --output) go to both jobs. Prints the two job ids.
set -euo pipefail
if [ $# -lt 3 ]; then
  echo "usage: submit-slurm.sh CONFIG DIR N [sbatch options...]" >&2
  exit 2
fi
here=$(cd "$(dirname "$0")" && pwd)
config=$(realpath "$1")
out=$(realpath -m "$2")
n=$3
shift 3
array=$(sbatch --parsable "$@" --array=0-$((n - 1)) "$here/gaitdesign-shard.sbatch" "$config" "$out" "$n")
merge=$(sbatch --parsable "$@" --dependency=afterok:"${array%%;*}" "$here/gaitdesign-merge.sbatch" "$out")
echo "array ${array%%;*} merge ${merge%%;*}"
