#!/bin/bash
# The merge of a sharded gait library, after its array job (see submit-slurm.sh):
#   sbatch --dependency=afterok:ARRAY_JOB cluster/gaitdesign-merge.sbatch DIR
# Exits 1 when a gait failed or a shard is missing (both named in the job's output).
#SBATCH --job-name=gaitdesign-merge
set -u
if [ $# != 1 ]; then
  echo "usage: sbatch gaitdesign-merge.sbatch DIR" >&2
  exit 2
fi
exec "${GAITDESIGN:-gaitdesign}" merge "$1"
