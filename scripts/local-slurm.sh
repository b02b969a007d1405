#!/bin/sh
# A one-node Slurm cluster on this machine, for the sweep's Slurm test: munged,
# slurmctld and slurmd from Debian 12's munge and slurm-wlm packages, run as root
# without systemd (proctrack/linuxproc, task/none), with every file under one folder.
#
#   scripts/local-slurm.sh start   # prints: export SLURM_CONF=/tmp/formation-slurm/slurm.conf
#   scripts/local-slurm.sh stop
#   scripts/local-slurm.sh status
#
# FORMATION_SLURM_DIR chooses the folder (default /tmp/formation-slurm). The clients
# (sbatch, squeue) find the cluster through SLURM_CONF=$FORMATION_SLURM_DIR/slurm.conf.
set -eu
dir=${FORMATION_SLURM_DIR:-/tmp/formation-slurm}
conf=$dir/slurm.conf
host=$(hostname -s)

# Stops the daemons and waits until they are gone (they remove their pid files as they go).
stop() {
  for d in slurmd slurmctld munged; do
    [ -f "$dir/$d.pid" ] || continue
    pid=$(cat "$dir/$d.pid")
    kill "$pid" 2>/dev/null || continue
    i=0
    while kill -0 "$pid" 2>/dev/null && [ $i -lt 100 ]; do
      sleep 0.1
      i=$((i + 1))
    done
    kill -9 "$pid" 2>/dev/null || true
    rm -f "$dir/$d.pid"
  done
}

case "${1:-}" in
start)
  command -v slurmctld >/dev/null && command -v munged >/dev/null ||
    { echo "local-slurm: needs slurm-wlm and munge: apt-get install -y slurm-wlm munge" >&2; exit 1; }
  stop
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  # munge: a key of our own, its socket and state in the folder.
  [ -s "$dir/munge/munge.key" ] || { dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 2>/dev/null; }
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munged.log" --seed-file="$dir/munge/munge.seed"
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ {print int($2 / 1024 / 2)}' /proc/meminfo)
  cat > "$conf" <<EOT
ClusterName=formation
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
ReturnToService=2
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOT
  export SLURM_CONF=$conf
  slurmctld -f "$conf"
  slurmd -f "$conf"
  # Ready when the node answers as idle (or mixed/allocated), at most 30 s.
  i=0
  until sinfo -h -o %T 2>/dev/null | grep -Eq 'idle|mix|alloc'; do
    i=$((i + 1))
    [ $i -lt 30 ] || { echo "local-slurm: the node did not come up; see $dir/*.log" >&2; exit 1; }
    sleep 1
  done
  echo "export SLURM_CONF=$conf"
  ;;
stop) stop ;;
status) SLURM_CONF=$conf sinfo ;;
*) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
