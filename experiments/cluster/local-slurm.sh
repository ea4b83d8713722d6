#!/bin/bash
# experiments/cluster/local-slurm.sh: a one-node Slurm cluster on localhost,
# in one scratch folder, to try the cluster path (batch.slurm) on a laptop
# and to test it (tests/experiments/cluster/). It owns the folder's layout,
# the generated slurm.conf and the daemons' lives (docs/cluster.md, "A
# Slurm on this machine").
#
#   experiments/cluster/local-slurm.sh start DIR   # munged, slurmctld, slurmd
#   export SLURM_CONF=DIR/slurm.conf               # then sbatch, srun, squeue
#   experiments/cluster/local-slurm.sh stop DIR    # cancels the jobs, ends all
#
# start writes DIR/slurm.conf for this machine (its cores and memory, as
# `slurmd -C` prints them; one node named after the host, at 127.0.0.1),
# a munge key DIR/munge/munge.key, and runs the three daemons with their
# state, spool, sockets, logs and pid files in DIR. It returns when the
# node is idle and a one-task job has run on it, or fails naming the log to
# read (and stops what it started). stop cancels every job of this cluster,
# waits for them (at most 60 s), ends the daemons by their pid files and
# then every process of this cluster still there (slurmstepd, the jobs'
# tasks), found by its environment (marked_pids below); it is safe to run
# twice and after a failed start.
#
# Environment: LIFETIME=SECONDS runs stop after that long even if nobody
# does (a watchdog process; and each daemon runs under `timeout` 30 s
# longer): a test's bound, whatever happens to the test (default: none). PORTS="CTLD
# SLURMD" chooses the two TCP ports (default: two free ones). Slurm's daemons
# and srun listen on those ports (and srun on a free one) on every
# interface; the cluster only ever talks to 127.0.0.1. Needs root (slurmd
# starts jobs as their user) and Debian's slurm-wlm and munge packages.
set -euo pipefail
# The marker is the daemons' only: the watchdog's stop inherits it, and
# /proc/PID/environ shows what a process was started with, so this script
# starts again without it (or its subshells would count as the cluster's).
[[ -z ${SBB_LOCAL_SLURM:-} ]] || exec env -u SBB_LOCAL_SLURM bash "$0" "$@"

usage() { echo "usage: $0 start|stop|status DIR" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
action=$1
[[ $action != start ]] || mkdir -p "$2"
[[ -d "$2" ]] || { echo "local-slurm: no folder $2" >&2; exit 1; }
dir=$(cd "$2" && pwd)
self=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

die() { echo "local-slurm: $*" >&2; exit 1; }

# This script and its parents (the watchdog's timeout, when it runs stop).
ancestors=" "
p=$$
while [[ $p -gt 1 ]]; do ancestors+="$p "; p=$(awk '{print $4}' "/proc/$p/stat" 2>/dev/null || echo 1); done

# Whether process $1 is this script or one of its subshells or children.
mine() {
  local p=$1
  while [[ $p -gt 1 ]]; do
    [[ $p -ne $$ ]] || return 0
    p=$(awk '{print $4}' "/proc/$p/stat" 2>/dev/null || echo 1)
  done
  return 1
}

# The pids of this cluster's processes: those with the marker
# SBB_LOCAL_SLURM=DIR (the daemons and what they start) and the jobs'
# (SLURM_CONF=DIR/slurm.conf and a SLURM_JOB_ID), but for this script, its
# parents and its children.
marked_pids() {
  local p
  {
    grep -lzxF "SBB_LOCAL_SLURM=$dir" /proc/[0-9]*/environ || true
    { grep -lzxF "SLURM_CONF=$conf" /proc/[0-9]*/environ || true; } | xargs -r grep -lz '^SLURM_JOB_ID=' || true
  } 2>/dev/null | while read -r e; do
    p=${e#/proc/}; p=${p%/environ}
    [[ "$ancestors" == *" $p "* || ! -d /proc/$p ]] || mine "$p" || echo "$p"
  done | sort -un
}

# Sends TERM to the daemon in pid file $1, waits up to 10 s, then KILL.
end_daemon() {
  local file=$1 pid
  [[ -s "$file" ]] || return 0
  pid=$(cat "$file")
  if [[ "$ancestors" != *" $pid "* ]] && kill -0 "$pid" 2>/dev/null; then
    kill -TERM "$pid" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  fi
  rm -f "$file"
}

stop() {
  if [[ -s "$dir/pids/slurmctld" ]] && kill -0 "$(cat "$dir/pids/slurmctld")" 2>/dev/null; then
    scancel --partition=local >/dev/null 2>&1 || true
    for _ in $(seq 60); do
      [[ -z "$(squeue --noheader --format=%i 2>/dev/null || true)" ]] && break
      sleep 1
    done
  fi
  # The watchdog (unless this is it), slurmd, the controller, then munge
  # (both use it).
  end_daemon "$dir/pids/watchdog"
  end_daemon "$dir/pids/slurmd"
  end_daemon "$dir/pids/slurmctld"
  end_daemon "$dir/pids/munged"
  local left
  left=$(marked_pids)
  if [[ -n "$left" ]]; then
    kill -TERM $left 2>/dev/null || true
    sleep 1
    left=$(marked_pids)
    [[ -z "$left" ]] || kill -KILL $left 2>/dev/null || true
    sleep 0.5
  fi
  left=$(marked_pids)
  [[ -z "$left" ]] || die "processes of $dir survived SIGKILL: $(ps -o pid=,ppid=,args= -p "${left//$'\n'/,}")"
}

# Two free TCP ports (both held open while asked for, so they differ).
free_ports() {
  /usr/bin/python3 -c 'import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))'
}

# Runs daemon "$name" in the foreground (its own session, so a terminal's
# Ctrl-C does not reach it) with the marker SBB_LOCAL_SLURM=DIR, under
# `timeout` if LIFETIME is set; records its pid (timeout's, which passes
# TERM on, and ends the daemon 30 s after the watchdog's stop should have).
launch() {
  local name=$1; shift
  local pid
  if [[ -n "${LIFETIME:-}" ]]; then
    SBB_LOCAL_SLURM=$dir setsid timeout --kill-after=10 "$((LIFETIME + 30))" "$@" \
      >> "$dir/log/$name.out" 2>&1 < /dev/null &
  else
    SBB_LOCAL_SLURM=$dir setsid "$@" >> "$dir/log/$name.out" 2>&1 < /dev/null &
  fi
  pid=$!
  echo "$pid" > "$dir/pids/$name"
}

start() {
  [[ $(id -u) -eq 0 ]] || die "needs root: slurmd starts each job as its user"
  for tool in munged slurmctld slurmd sbatch srun scontrol; do
    command -v "$tool" > /dev/null || die "$tool not found: install Debian's slurm-wlm and munge (.ci/setup)"
  done
  if [[ -s "$dir/pids/slurmctld" ]] && kill -0 "$(cat "$dir/pids/slurmctld")" 2>/dev/null; then
    die "a cluster already runs in $dir (stop it first)"
  fi
  # Unix socket paths are at most 107 bytes; the longest in DIR is a job
  # step's, DIR/spool/NODE_JOBID.STEPID (a batch step's id has 10 digits,
  # job ids up to 6 here).
  local node
  node=$(hostname -s)
  (( ${#dir} + ${#node} + 25 <= 107 )) \
    || die "$dir is too long for the sockets inside it (at most $((82 - ${#node})) characters here)"
  rm -rf "$dir/state" "$dir/spool" "$dir/log" "$dir/pids" "$dir/munge" "$dir/tmp"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log" "$dir/pids" "$dir/munge" "$dir/tmp"
  chmod 1777 "$dir/tmp"
  chmod 755 "$dir/munge"   # the socket: every user submits; the key is 0400
  trap 'echo "local-slurm: start failed; stopping what it started" >&2; stop' ERR
  if [[ -n "${LIFETIME:-}" ]]; then
    [[ $LIFETIME =~ ^[0-9]+$ ]] || die "LIFETIME is '$LIFETIME', not a number of seconds"
    # The watchdog: `stop` after LIFETIME seconds (jobs, steps, daemons).
    launch watchdog bash -c 'sleep "$1"; exec bash "$2" stop "$3"' watchdog "$LIFETIME" "$self" "$dir"
  fi

  # munge: a fresh key, a socket, pid, seed and log in DIR/munge.
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  local sock="$dir/munge/munge.socket"
  launch munged munged --foreground --force --key-file="$dir/munge/munge.key" --socket="$sock" \
    --pid-file="$dir/munge/munged.pid" --seed-file="$dir/munge/munged.seed" \
    --log-file="$dir/log/munged.log"
  for _ in $(seq 100); do [[ -S "$sock" ]] && break; sleep 0.1; done
  [[ -S "$sock" ]] || die "munged did not start: see $dir/log/munged.log and $dir/log/munged.out"

  # slurm.conf: this machine as one node (slurmd -C: its CPUs, boards,
  # sockets, cores, threads and memory).
  local ports ctld_port slurmd_port hw
  ports=${PORTS:-$(free_ports)}
  read -r ctld_port slurmd_port <<< "$ports"
  hw=$(slurmd -C | head -1 | sed -e 's/^NodeName=[^ ]* //')
  cat > "$conf" <<EOF
# Generated by experiments/cluster/local-slurm.sh for $node: one node, on
# 127.0.0.1, everything in $dir.
ClusterName=sbblocal
SlurmctldHost=$node(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
# The node's temporary folder (srun --mpi=pmix's files; mpi.conf: its clients').
TmpFS=$dir/tmp
SlurmctldPidFile=$dir/pids/slurmctld.own
SlurmdPidFile=$dir/pids/slurmd.own
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# No cgroups (a laptop's or a container's may not be delegated): process
# groups track a job's processes.
ProctrackType=proctrack/pgid
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobRequeue=1
# Seconds between SIGTERM and SIGKILL at a time limit or scancel.
KillWait=30
InactiveLimit=0
MinJobAge=600
NodeName=$node NodeAddr=127.0.0.1 NodeHostname=$node $hw State=UNKNOWN
PartitionName=local Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF

  echo "PMIxCliTmpDirBase=$dir/tmp" > "$dir/mpi.conf"

  launch slurmctld slurmctld -D -i -f "$conf"
  launch slurmd slurmd -D -N "$node" -f "$conf"

  # Ready when the node is idle and a job step runs on it.
  local state=""
  for _ in $(seq 60); do
    state=$(sinfo --noheader --format=%T 2>/dev/null || true)
    [[ "$state" == idle* ]] && break
    for d in slurmctld slurmd munged; do
      kill -0 "$(cat "$dir/pids/$d")" 2>/dev/null || die "$d ended: see $dir/log/$d.log and $dir/log/$d.out"
    done
    sleep 1
  done
  [[ "$state" == idle* ]] || die "the node is '$state', not idle, after 60 s: see $dir/log/slurmctld.log and slurmd.log"
  local got
  got=$(timeout 60 srun --ntasks=1 --time=1 echo local-slurm-ok 2>&1) \
    || die "a test job failed ($got): see $dir/log/slurmd.log"
  [[ "$got" == *local-slurm-ok* ]] || die "a test job printed '$got'"
  trap - ERR
  echo "local-slurm: node $node up ($(sinfo --noheader --format='%c CPUs, %m MB')); export SLURM_CONF=$conf"
}

case $action in
  start) start ;;
  stop) stop ;;
  status) sinfo; squeue ;;
  *) usage ;;
esac
