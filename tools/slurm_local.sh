#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for trying `celkit farm slurm` and for the suite's farm
# test: munged, slurmctld and slurmd on localhost with their key, config, state and logs in DIR, on
# ports of their own, ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroups needed).
# Runs as root (slurmd launches the jobs). Debian packages slurm-wlm and munge (tools/setup.sh).
#
#   tools/slurm_local.sh start DIR   # prints the SLURM_CONF to export; fails, saying why, if a daemon does not come up
#   tools/slurm_local.sh stop DIR    # cancels every job, stops the daemons
set -euo pipefail

usage() { echo "usage: $0 start|stop DIR" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1
dir=$(realpath -m "$2")

fail() {
  echo "slurm_local: $*" >&2
  for log in "$dir"/munged.log "$dir"/slurmctld.log "$dir"/slurmd.log; do
    [ -f "$log" ] && { echo "--- tail of $log" >&2; tail -n 15 "$log" >&2; }
  done
  exit 1
}

stop() {
  export SLURM_CONF="$dir/slurm.conf"
  if [ -f "$dir/slurm.conf" ] && command -v scancel > /dev/null; then scancel --quiet --user "$(id -un)" 2> /dev/null || true; fi
  for daemon in slurmd slurmctld munged; do
    local pidfile="$dir/$daemon.pid"
    [ -f "$pidfile" ] || continue
    local pid
    pid=$(cat "$pidfile")
    kill "$pid" 2> /dev/null || true
    for _ in $(seq 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2> /dev/null || true
    rm -f "$pidfile"
  done
}

case $action in
  stop) stop; exit 0 ;;
  start) ;;
  *) usage ;;
esac

for tool in munged slurmctld slurmd sbatch squeue; do
  command -v "$tool" > /dev/null || fail "$tool is not installed (Debian slurm-wlm and munge: tools/setup.sh)"
done
[ "$(id -u)" -eq 0 ] || fail "runs as root: slurmd starts the jobs (here: $(id -un))"
mkdir -p "$dir/state" "$dir/spool"
chmod 700 "$dir"

# A port pair no one listens on (bash's /dev/tcp connects only where something does).
port=$((20000 + RANDOM % 20000))
while (echo > "/dev/tcp/127.0.0.1/$port") 2> /dev/null || (echo > "/dev/tcp/127.0.0.1/$((port + 1))") 2> /dev/null; do
  port=$((20000 + RANDOM % 20000))
done

head -c 1024 /dev/urandom > "$dir/munge.key"
chmod 400 "$dir/munge.key"
munged --force --key-file="$dir/munge.key" --socket="$dir/munge.sock" --pid-file="$dir/munged.pid" \
  --log-file="$dir/munged.log" --seed-file="$dir/munged.seed" || fail "munged did not start"
for _ in $(seq 50); do [ -S "$dir/munge.sock" ] && break; sleep 0.1; done
[ -S "$dir/munge.sock" ] || fail "munged made no socket"

node=$(hostname -s)
cat > "$dir/slurm.conf" << CONF
ClusterName=celkit-local
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge.sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/jobcomp.log
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$dir/slurm.conf"
slurmctld -f "$SLURM_CONF" -i || fail "slurmctld did not start"
slurmd -f "$SLURM_CONF" -N "$node" || fail "slurmd did not start"
for _ in $(seq 100); do
  state=$(sinfo -h -n "$node" -o %t 2> /dev/null || true)
  [ "$state" = idle ] && break
  sleep 0.2
done
[ "$state" = idle ] || fail "node $node is '${state:-unknown}', not idle, 20 s after the daemons started"
echo "export SLURM_CONF=$SLURM_CONF"
