#!/bin/bash
# One shard of a gait library per task of a Slurm job array (SPEC 9.6):
#   sbatch --array=0-$((N-1)) cluster/gaitdesign-shard.sbatch CONFIG DIR N
# N is given, not read from the array, so that one task can be run again on its own
# (sbatch --array=K ... CONFIG DIR N). A shard whose gaits failed has finished (its rows say
# why) and exits 0, so that the merge job still starts; a crash or a bad config fails the
# task. GAITDESIGN names the binary (default: gaitdesign on PATH); each task runs
# SLURM_CPUS_PER_TASK worker processes (sbatch --cpus-per-task).
#SBATCH --job-name=gaitdesign-shard
#SBATCH --cpus-per-task=1
set -u
if [ $# != 3 ] || [ -z "${SLURM_ARRAY_TASK_ID:-}" ]; then
  echo "usage: sbatch --array=0-\$((N-1)) gaitdesign-shard.sbatch CONFIG DIR N" >&2
  exit 2
fi
"${GAITDESIGN:-gaitdesign}" run "$1" --out "$2" --shard "$SLURM_ARRAY_TASK_ID/$3" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}"
rc=$?
[ $rc = 1 ] && exit 0
exit $rc
