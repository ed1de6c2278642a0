#!/usr/bin/env bash
# A real single-node Slurm (slurm-wlm + munge), brought up in a scratch directory: the
# library CONFIG as a 4-task job array (cluster/submit-slurm.sh) with its dependent merge
# job, whose summary must equal REF (the same library run with --jobs 2; all columns but
# the timings). Own munge socket and free ports, so that nothing on the machine is shared;
# on any exit the jobs are cancelled and every daemon and job process started here ends.
# usage: slurm_test.sh GAITDESIGN CONFIG REF_DIR CLUSTER_DIR
set -u
gd=$1 cfgfile=$2 ref=$3 cluster=$4
same=$(dirname "$0")/scale/same_summary.sh
for p in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$p" >/dev/null || { echo "SKIP: $p not installed (slurm-wlm, munge)"; exit 77; }
done
[ "$(id -u)" = 0 ] || { echo "SKIP: the daemons run as root here"; exit 77; }

s=$(mktemp -d /tmp/gd-slurm.XXXXXX)
# Run on any exit, and by the guard below if this shell is killed outright (a ctest
# timeout): the jobs cancelled, the daemons stopped by their pid files, then anything left
# that carries this cluster's SLURM_CONF in its environment (job steps, their gaitdesign
# processes, a daemon that did not stop) killed, and the scratch directory removed.
cat >"$s/cleanup.sh" <<'SH'
s=$1 test_pid=$2
mark=SLURM_CONF=$s/slurm.conf
if [ -f "$s/slurmctld.pid" ] && kill -0 "$(cat "$s/slurmctld.pid")" 2>/dev/null; then
  ids=$(SLURM_CONF=$s/slurm.conf squeue -h -o %A 2>/dev/null)
  [ -z "$ids" ] || SLURM_CONF=$s/slurm.conf scancel $ids 2>/dev/null
  for _ in $(seq 50); do
    [ -z "$(SLURM_CONF=$s/slurm.conf squeue -h 2>/dev/null)" ] && break
    sleep 0.2
  done
fi
for p in slurmd slurmctld munged; do
  [ -f "$s/$p.pid" ] || continue
  pid=$(cat "$s/$p.pid")
  kill "$pid" 2>/dev/null || continue
  for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  kill -9 "$pid" 2>/dev/null
done
unset SLURM_CONF
bash "$GD_KILL_MARKED" "$mark" "$s" "$test_pid"
SH
. "$(dirname "$0")/guard.sh"
gd_guard "$s"
fails=0
check() { # description, condition result
  if [ "$2" = 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fails=$((fails + 1)); fi
}
free_port() { # a port nothing listens on, from $1 up, with the next one free as well
  local p=$1
  while (exec 3<>/dev/tcp/127.0.0.1/$p) 2>/dev/null || (exec 3<>/dev/tcp/127.0.0.1/$((p + 1))) 2>/dev/null; do
    p=$((p + 2))
  done
  echo $p
}
t0=$(date +%s)
host=$(hostname -s)
port=$(free_port $((20000 + $$ % 20000)))
mkdir -p "$s/state" "$s/spool"
cat >"$s/slurm.conf" <<CONF
ClusterName=gdtest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$s/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SchedulerParameters=defer_batch
StateSaveLocation=$s/state
SlurmdSpoolDir=$s/spool
SlurmctldPidFile=$s/slurmctld.pid
SlurmdPidFile=$s/slurmd.pid
SlurmctldLogFile=$s/slurmctld.log
SlurmdLogFile=$s/slurmd.log
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=gd Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$s/slurm.conf
munged --force --socket="$s/munge.socket" --pid-file="$s/munged.pid" --log-file="$s/munged.log" \
  --seed-file="$s/munge.seed" 2>/dev/null
check "munged starts" $?
munge -S "$s/munge.socket" -n | unmunge -S "$s/munge.socket" | grep -q "Success"
check "munge credentials round-trip" $?
slurmctld -f "$s/slurm.conf" && slurmd -f "$s/slurm.conf"
check "slurmctld and slurmd start" $?
for _ in $(seq 100); do sinfo -h -o %T 2>/dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %T | grep -q idle
check "the node is idle" $?

# A failed task cancels the merge at once (its dependency can no longer be met), so that a
# failure empties the queue instead of waiting out the loop below.
ids=$(GAITDESIGN=$gd "$cluster/submit-slurm.sh" "$cfgfile" "$s/lib" 4 --output="$s/job-%A_%a.out" \
  --kill-on-invalid-dep=yes)
check "the array and the merge job are submitted ($ids)" $?
array=$(echo "$ids" | awk '{print $2}') merge=$(echo "$ids" | awk '{print $4}')
for _ in $(seq 600); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.25; done
check "every job has left the queue" $([ -z "$(squeue -h)" ] && echo 0 || echo 1)
state=$(scontrol show job "$merge" 2>/dev/null | sed -n 's/.*JobState=\([A-Z]*\).*/\1/p')
check "the merge job completed ($state)" $([ "$state" = COMPLETED ] && echo 0 || echo 1)
parts=$(ls -d "$s"/lib/shards/*-of-4 2>/dev/null | wc -l)
tasks=$(grep -l "^shard: [0-3]/4" "$s"/lib/shards/*/run.yaml 2>/dev/null | wc -l)
check "four parts, each recorded by its task ($parts, $tasks)" $([ "$parts" = 4 ] && [ "$tasks" = 4 ] && echo 0 || echo 1)
"$same" "$ref/summary.csv" "$s/lib/summary.csv"
check "the merged summary equals --jobs 2 on one machine" $?
[ $fails = 0 ] || tail -n 5 "$s"/job-*.out "$s/slurmctld.log"
echo "slurm test: $(($(date +%s) - t0)) s (array $array, merge $merge)"
[ $fails = 0 ] && echo "all Slurm checks passed" || { echo "$fails Slurm checks failed"; exit 1; }
