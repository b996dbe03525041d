#!/usr/bin/env bash
# A throw-away one-node Slurm cluster on this machine (for tests and trying submit.sh):
# munged, slurmctld and slurmd with their config, state, sockets and logs in DIR, on ports
# derived from DIR, no systemd, all daemons as the current user. Needs Debian's slurm-wlm
# and munge.
# usage: local-cluster.sh start DIR   # then: export SLURM_CONF=DIR/slurm.conf
#        local-cluster.sh stop DIR
set -euo pipefail
cmd=$1 dir=$(mkdir -p "$2" && cd "$2" && pwd)
stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill "$(cat "$dir/$p.pid")" 2>/dev/null || true
  done
  sleep 1
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] && kill -9 "$(cat "$dir/$p.pid")" 2>/dev/null || true
    rm -f "$dir/$p.pid" "$dir/$p.real.pid"
  done
}
case $cmd in
stop) stop; exit 0 ;;
start) ;;
*) echo "usage: $0 start|stop DIR" >&2; exit 2 ;;
esac
for b in munged slurmctld slurmd sbatch; do
  command -v $b >/dev/null || { echo "local-cluster: $b not found (apt install slurm-wlm munge)" >&2; exit 2; }
done
mkdir -p "$dir/state" "$dir/spool" "$dir/log"
host=$(hostname -s)
port=$((20000 + $(echo "$dir" | cksum | cut -d' ' -f1) % 20000))
[ -f "$dir/munge.key" ] || { head -c 1024 /dev/urandom >"$dir/munge.key"; chmod 400 "$dir/munge.key"; }
# Daemons run in the foreground under setsid, so the pids recorded here are theirs.
setsid munged --foreground --force --socket="$dir/munge.sock" --key-file="$dir/munge.key" \
  --pid-file="$dir/munged.real.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge.seed" \
  </dev/null >>"$dir/log/munged.out" 2>&1 &
echo $! >"$dir/munged.pid"
for _ in $(seq 20); do [ -S "$dir/munge.sock" ] && break; sleep 0.2; done
# Array tasks start only at the main scheduler's passes (a finished task's core waits for the
# next one), so sched_interval is the shortest there is, 1 s: at 2 s, tasks of 0.2 s ran at
# 2 s each per core. MinJobAge keeps finished tasks' records for a day, a precaution: in a
# 500-shape run aftercorr tasks were cancelled 5-7 min after their predecessors succeeded,
# and purged records (default 300 s) are the suspect, not confirmed (docs/design.md#slurm).
cat >"$dir/slurm.conf" <<CONF
ClusterName=bonnet$port
SlurmctldHost=$host
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$dir/munge.sock
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.real.pid
SlurmdPidFile=$dir/slurmd.real.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerParameters=sched_interval=1
MinJobAge=86400
ReturnToService=2
MaxArraySize=1001
NodeName=$host CPUs=$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc) RealMemory=1000 State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$dir/slurm.conf
setsid slurmctld -D -i </dev/null >>"$dir/log/slurmctld.out" 2>&1 &
echo $! >"$dir/slurmctld.pid"
sleep 1
setsid slurmd -D </dev/null >>"$dir/log/slurmd.out" 2>&1 &
echo $! >"$dir/slurmd.pid"
for _ in $(seq 30); do
  sinfo -h -o %T 2>/dev/null | grep -q idle && { echo "local-cluster: up (SLURM_CONF=$SLURM_CONF)"; exit 0; }
  sleep 1
done
echo "local-cluster: the node did not come up; see $dir/log" >&2
stop
exit 1
