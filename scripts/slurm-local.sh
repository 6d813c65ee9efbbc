#!/usr/bin/env bash
# A real one-node Slurm on this machine, from Debian's packages (slurmctld, slurmd, slurm-client,
# munge), for the `slurm` tests and for trying the study harness's Slurm backend.
#   scripts/slurm-local.sh start    write /etc/slurm/slurm.conf, start munged, slurmctld, slurmd
#   scripts/slurm-local.sh stop     stop them by their pid files (never by process name)
#   scripts/slurm-local.sh status   what is up
# Needs root (the daemons run as root, munge and slurm). No cgroups, no accounting database:
# per-task state comes from squeue/scontrol and the jobcomp log.
set -euo pipefail

conf=/etc/slurm/slurm.conf
ctld_pid=/run/slurmctld.pid
slurmd_pid=/run/slurmd.pid
munge_pid=/run/munge/munged.pid
node=$(hostname -s)

need_root() { [ "$(id -u)" -eq 0 ] || { echo "slurm-local: needs root (the daemons run as munge and slurm)" >&2; exit 1; }; }
alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
wait_for() {  # wait_for SECONDS what command...
  local limit=$1 what=$2; shift 2
  for _ in $(seq $((limit * 10))); do "$@" >/dev/null 2>&1 && return 0; sleep 0.1; done
  echo "slurm-local: $what did not come up in ${limit}s" >&2
  return 1
}

write_conf() {
  local cpus mem
  cpus=$(nproc)
  mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
  mkdir -p /etc/slurm /var/lib/slurm/ctld /var/lib/slurm/d /var/log/slurm
  chown slurm:slurm /var/lib/slurm/ctld /var/log/slurm
  cat > "$conf" <<CONF
# Written by Kerb's scripts/slurm-local.sh: one node on loopback.
ClusterName=kerb-local
SlurmctldHost=$node
AuthType=auth/munge
CredType=cred/munge
SlurmUser=slurm
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=batch_sched_delay=0
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/filetxt
JobCompLoc=/var/log/slurm/jobcomp.log
ReturnToService=2
MinJobAge=300
KillWait=5
StateSaveLocation=/var/lib/slurm/ctld
SlurmdSpoolDir=/var/lib/slurm/d
SlurmctldPidFile=$ctld_pid
SlurmdPidFile=$slurmd_pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=$node NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  need_root
  command -v slurmctld >/dev/null || { echo "slurm-local: slurmctld is not installed; run scripts/install-deps.sh" >&2; exit 1; }
  write_conf
  mkdir -p /run/munge
  chown munge:munge /run/munge
  if [ ! -f /etc/munge/munge.key ]; then
    mungekey --create
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
  fi
  alive "$munge_pid" || runuser -u munge -- /usr/sbin/munged
  wait_for 10 munged test -S /run/munge/munge.socket.2
  alive "$ctld_pid" || /usr/sbin/slurmctld
  wait_for 20 slurmctld sh -c 'scontrol ping | grep -q UP'
  alive "$slurmd_pid" || /usr/sbin/slurmd
  wait_for 20 "slurmd ($node idle)" sh -c "sinfo -h -n $node -o %t | grep -Eq '^(idle|mix|alloc)'"
  echo "slurm-local: up: node $node, $(nproc) CPUs, partition local"
}

stop_one() {  # stop_one PIDFILE NAME
  local pid
  alive "$1" || return 0
  pid=$(cat "$1")
  kill -TERM "$pid"
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  echo "slurm-local: $2 ignored SIGTERM for 10s; SIGKILL" >&2
  kill -KILL "$pid" 2>/dev/null || true
}

stop() {
  need_root
  stop_one "$slurmd_pid" slurmd
  stop_one "$ctld_pid" slurmctld
  stop_one "$munge_pid" munged
  echo "slurm-local: stopped"
}

status() {
  local up=0
  for p in "$munge_pid:munged" "$ctld_pid:slurmctld" "$slurmd_pid:slurmd"; do
    if alive "${p%%:*}"; then echo "${p#*:}: running (pid $(cat "${p%%:*}"))"; else echo "${p#*:}: stopped"; up=1; fi
  done
  [ $up -eq 0 ] && sinfo -h -o "partition %P: %D node(s) %t" 2>/dev/null
  return $up
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
