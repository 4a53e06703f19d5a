#!/usr/bin/env bash
# A one-node SLURM cluster on this machine, for trying profiles/slurm (and testing it) without a real one:
#   profiles/slurm/local-cluster.sh up       install the Debian packages if missing (root), write slurm.conf for
#                                            this host, start munged, slurmctld and slurmd, wait until the node is idle
#   profiles/slurm/local-cluster.sh down     stop them again, by the process ids `up` recorded
#   profiles/slurm/local-cluster.sh env      print the line that points SLURM's commands at this cluster
# Needs no systemd, no cgroups and no database: processes are tracked by /proc (proctrack/linuxproc), tasks
# are not confined (task/none), a job's memory is watched by polling (jobacct_gather/linux, OverMemoryKill), and
# each finished job is written to the scheduler's own job log (jobcomp/filetxt, DIR/jobcomp.log), since sacct
# has nothing without slurmdbd: Snakemake polls with squeue (MinJobAge 300 s keeps a finished job listed).
# State, logs and pid files live in DIR = $BUBBLEREP_SLURM_DIR (default .slurm-local/ here, git-ignored).
set -euo pipefail
DIR="$(mkdir -p "${BUBBLEREP_SLURM_DIR:-$PWD/.slurm-local}" && cd "${BUBBLEREP_SLURM_DIR:-$PWD/.slurm-local}" && pwd)"
CONF="$DIR/slurm.conf"
HOST="$(hostname -s)"
# srun inside a job reads the default /etc/slurm/slurm.conf (the executor clears SLURM_* from a job's
# environment, SLURM_CONF with them): `up` links it to this cluster's, where no other slurm.conf is there
SYSTEM_CONF=/etc/slurm/slurm.conf

install_packages() {
  local missing=()
  for cmd in slurmctld slurmd munged sbatch; do command -v "$cmd" > /dev/null || missing+=("$cmd"); done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ "$(id -u)" != 0 ]; then echo "local-cluster: ${missing[*]} missing, and installing them needs root" >&2; exit 3; fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q slurm-wlm slurmctld slurmd munge > "$DIR/apt.log" 2>&1 ||
    { apt-get update -q >> "$DIR/apt.log" 2>&1 && apt-get install -y -q slurm-wlm slurmctld slurmd munge >> "$DIR/apt.log" 2>&1; } ||
    { echo "local-cluster: apt-get could not install slurm-wlm, slurmctld, slurmd and munge (its log: $DIR/apt.log)" >&2; exit 4; }
}

write_conf() {
  local cpus memory
  cpus="$(nproc)"
  # what slurmd measures, less 5 % for the daemons (RealMemory must not exceed it)
  memory="$(slurmd -C | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p')"
  memory=$(( memory * 95 / 100 ))
  mkdir -p "$DIR/ctld" "$DIR/spool" "$DIR/log"
  cat > "$CONF" <<CONF
# written by profiles/slurm/local-cluster.sh for $HOST: one node, one partition
ClusterName=bubblerep-local
SlurmctldHost=$HOST
SlurmUser=$(id -un)
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$DIR/ctld
SlurmdSpoolDir=$DIR/spool
SlurmctldPidFile=$DIR/slurmctld.pid
SlurmdPidFile=$DIR/slurmd.pid
SlurmctldLogFile=$DIR/log/slurmctld.log
SlurmdLogFile=$DIR/log/slurmd.log
SlurmctldPort=6817
SlurmdPort=6818
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/linux
JobAcctGatherFrequency=task=5
JobAcctGatherParams=OverMemoryKill
JobCompType=jobcomp/filetxt
JobCompLoc=$DIR/jobcomp.log
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
MinJobAge=300
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
NodeName=$HOST CPUs=$cpus RealMemory=$memory State=UNKNOWN
PartitionName=local Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
CONF
}

start_munge() {
  # the Debian package writes a key on install; make one if it is not there
  [ -s /etc/munge/munge.key ] || { mungekey --create --force > /dev/null 2>&1 || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 2> /dev/null; }
  chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge && chown munge:munge /run/munge
  if [ -s "$DIR/munged.pid" ] && kill -0 "$(cat "$DIR/munged.pid")" 2> /dev/null; then return 0; fi
  # munged daemonises and writes its pid as the munge user, into its own folder: copied where `down` reads it
  rm -f /run/munge/bubblerep-munged.pid
  runuser -u munge -- munged --pid-file=/run/munge/bubblerep-munged.pid 2> "$DIR/log/munged.err"
  for _ in $(seq 50); do [ -s /run/munge/bubblerep-munged.pid ] && break; sleep 0.1; done
  cp /run/munge/bubblerep-munged.pid "$DIR/munged.pid"
}

link_system_conf() {
  if [ -e "$SYSTEM_CONF" ] && ! { [ -L "$SYSTEM_CONF" ] && head -1 "$SYSTEM_CONF" | grep -q "local-cluster.sh"; }; then
    echo "local-cluster: $SYSTEM_CONF is another cluster's; not replacing it" >&2; exit 5
  fi
  mkdir -p "$(dirname "$SYSTEM_CONF")" && ln -sfn "$CONF" "$SYSTEM_CONF"
}

up() {
  install_packages
  write_conf
  link_system_conf
  start_munge
  export SLURM_CONF="$CONF"
  slurmctld -f "$CONF"   # each daemon daemonises and writes its own pid file (SlurmctldPidFile, SlurmdPidFile)
  slurmd -f "$CONF"
  for _ in $(seq 120); do
    if [ "$(sinfo -h -n "$HOST" -o %T 2> /dev/null)" = "idle" ]; then
      echo "local cluster up: node $HOST idle ($(nproc) CPUs); export SLURM_CONF=$CONF"
      return 0
    fi
    sleep 0.5
  done
  echo "local-cluster: the node did not become idle in 60 s; see $DIR/log/" >&2
  sinfo -N -l >&2 || true
  exit 4
}

stop_pid() {  # stop the process whose pid the file holds (never by name), waiting up to 10 s
  local file="$1" pid
  [ -s "$file" ] || return 0
  pid="$(cat "$file")"
  if kill -0 "$pid" 2> /dev/null; then
    kill "$pid"
    for _ in $(seq 100); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && kill -9 "$pid"
  fi
  rm -f "$file"
}

down() {
  stop_pid "$DIR/slurmd.pid"
  stop_pid "$DIR/slurmctld.pid"
  stop_pid "$DIR/munged.pid"
  # the link `up` made, if it still points here
  if [ -L "$SYSTEM_CONF" ] && [ "$(readlink "$SYSTEM_CONF")" = "$CONF" ]; then rm -f "$SYSTEM_CONF"; fi
  echo "local cluster down"
}

case "${1:-}" in
  up) up ;;
  down) down ;;
  env) echo "export SLURM_CONF=$CONF" ;;
  *) sed -n '2,11p' "$0" | sed 's/^# \{0,1\}//'; exit 2 ;;
esac
