#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying `tcbench slurm` and for CI (.ci/slurm):
# installs slurm-wlm and munge from Debian when missing, writes a slurm.conf for this host (all its
# CPUs, cores as the consumable resource, task/affinity so that a task sees only its CPUs), starts
# munged, slurmctld and slurmd, and waits until the node is idle. Everything but the packages and
# munge's own key lives in one state directory; `stop` ends the daemons it started.
#
#   bash tools/local-slurm.sh start [STATE_DIR]   # default /tmp/tcbench-slurm; prints `export SLURM_CONF=...`
#   bash tools/local-slurm.sh stop  [STATE_DIR]
#
# Needs root (as on a fresh Debian 12 machine). Clients (sbatch, squeue) find the cluster through
# SLURM_CONF=STATE_DIR/slurm.conf.
set -euo pipefail
action=${1:?usage: $0 start|stop [STATE_DIR]}
state=${2:-/tmp/tcbench-slurm}

say() { echo "local-slurm: $*" >&2; }

stop_pid_file() {
  local file=$1 pid
  [[ -f $file ]] || return 0
  pid=$(cat "$file")
  if [[ -n $pid ]] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

if [[ $action == stop ]]; then
  stop_pid_file "$state/slurmd.pid"
  stop_pid_file "$state/slurmctld.pid"
  stop_pid_file "$state/munged.pid"  # only when this script started munged
  say "stopped the daemons of $state"
  exit 0
fi
[[ $action == start ]] || { say "unknown action '$action' (start or stop)"; exit 2; }

missing=()
for p in slurm-wlm munge; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ $status == *"install ok installed"* ]] || missing+=("$p")
done
if [[ ${#missing[@]} -gt 0 ]]; then
  say "installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" > /dev/null
fi

mkdir -p "$state"/{spool-ctld,spool-d,log} /run/munge
# munged refuses to run as root; its key comes with the package.
chown munge: /run/munge
chown -R munge: /var/log/munge /var/lib/munge /etc/munge
if ! munge -n 2>/dev/null | unmunge > /dev/null 2>&1; then
  su -s /bin/sh munge -c munged
  cp /run/munge/munged.pid "$state/munged.pid" 2>/dev/null || pgrep -u munge -x munged > "$state/munged.pid"
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge > /dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge > /dev/null || { say "munged does not answer"; exit 1; }

host=$(hostname -s)
# slurmd -C prints this node's line (CPUs, sockets, cores, threads, memory) as Slurm sees it.
node=$(slurmd -C | sed -n 's/^\(NodeName=.*\)$/\1/p')
[[ -n $node ]] || { say "slurmd -C printed no NodeName line"; exit 1; }
cat > "$state/slurm.conf" <<CONF
ClusterName=tcbench-local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
StateSaveLocation=$state/spool-ctld
SlurmdSpoolDir=$state/spool-d
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/log/slurmctld.log
SlurmdLogFile=$state/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=3600
$node State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$state/slurm.conf
slurmctld
slurmd
for _ in $(seq 100); do
  [[ $(sinfo -h -o %t 2>/dev/null || true) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo -h -o %t 2>/dev/null || true) == idle ]] || { say "the node did not become idle; see $state/log"; exit 1; }
say "one-node cluster up: $(sinfo -h -o '%P %D %c %t')"
echo "export SLURM_CONF=$SLURM_CONF"
