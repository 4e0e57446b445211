#!/usr/bin/env bash
# A single-node Slurm of its own for the tests (sourced): munged, slurmctld and slurmd as root on
# this machine, with a temporary slurm.conf, spool, state and munge key under one folder, on free
# ports. slurm_start DIR starts it (exports SLURM_CONF); slurm_stop ends every job and daemon it
# started (by pid) and is safe to call twice; fail and wait_for are the tests' shared helpers.
# Needs root and Debian's slurm-wlm + munge.

# a TCP port nobody listens on, from a range away from the usual services
slurm_free_port() {
  local p
  for _ in $(seq 1 200); do
    p=$(( 20000 + RANDOM % 20000 ))
    if ! ss -Hltn "sport = :$p" 2>/dev/null | grep -q .; then echo "$p"; return 0; fi
  done
  return 1
}

# why this machine cannot run the test's Slurm ("" when it can)
slurm_missing() {
  [ "$(id -u)" -eq 0 ] || { echo "not root (slurmd runs jobs as root here)"; return; }
  local b
  for b in munged slurmctld slurmd sbatch squeue scontrol scancel ss; do
    command -v "$b" >/dev/null 2>&1 || { echo "$b not installed (apt-get install slurm-wlm munge)"; return; }
  done
  echo ""
}

# slurm_start DIR CPUS [preempt|preempt-nosignal]: a cluster named after DIR's pid-unique path,
# one node with CPUS cpus and its partition "test". With "preempt": partition-priority preemption
# as well, two more partitions on the same node: "low" (PriorityTier 1; its jobs are requeued
# when preempted, after a GraceTime of SLURM_TEST_GRACE_S seconds, default 30, in which they get
# their --signal) and "high" (PriorityTier 2, never preempted). "preempt-nosignal": the same
# without preempt_send_user_signal, as most clusters run: at the start of GraceTime Slurm sends
# SIGCONT and SIGTERM to the job's steps only, not to the batch shell. KillWait (the time from
# the kill's SIGTERM to SIGKILL) is SLURM_TEST_KILLWAIT_S seconds, default 5
slurm_start() {
  SLURM_TEST_DIR=$1
  local cpus=$2 d=$1 preempt=${3:-}
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log"
  chmod 700 "$d/munge"
  # the munge key: 1024 random bytes, readable by root only
  dd if=/dev/urandom of="$d/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$d/munge/munge.key"
  munged --force --socket="$d/munge/munge.sock" --key-file="$d/munge/munge.key" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/log/munged.log" \
    --seed-file="$d/munge/munged.seed" || return 1
  local ctl_port node_port mem_mb
  ctl_port=$(slurm_free_port) && node_port=$(slurm_free_port) || return 1
  while [ "$node_port" = "$ctl_port" ]; do node_port=$(slurm_free_port); done
  # half the machine's memory, so slurmd never finds less than configured
  mem_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 2048 ))
  # AuthInfo's cred_expire is also how long a requeued job waits before it starts again (120 s
  # by default). Releasing it earlier (scontrol update StartTime=now) raced slurmd, which refused
  # the new launch while the old run's revoked credential stood ("Job credential revoked"). A
  # job whose begin time passes starts at the next full scheduling pass: sched_interval (60 s by
  # default) 2 s here
  cat > "$d/slurm.conf" <<CONF
ClusterName=pacotest$$
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctl_port
SlurmdPort=$node_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$d/munge/munge.sock,cred_expire=5
CredType=cred/munge
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool/slurmd-%n
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MaxArraySize=1000
KillWait=${SLURM_TEST_KILLWAIT_S:-5}
MinJobAge=300
PlugStackConfig=$d/plugstack.conf
NodeName=pacotestnode NodeHostname=$(hostname) NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=test Nodes=pacotestnode Default=YES MaxTime=INFINITE State=UP
CONF
  if [ "$preempt" = preempt ] || [ "$preempt" = preempt-nosignal ]; then
    # preempt_send_user_signal: a preempted job gets its own --signal (B:TERM to the batch shell,
    # the sweep element) at the start of GraceTime. Without it the batch shell hears nothing
    # until the end of GraceTime, then SIGTERM with the kill (KillWait s before SIGKILL); the
    # job's steps get SIGCONT and SIGTERM at the start of GraceTime (measured, slurm-wlm 22.05)
    cat >> "$d/slurm.conf" <<CONF
PreemptType=preempt/partition_prio
PreemptMode=REQUEUE
PartitionName=low Nodes=pacotestnode MaxTime=INFINITE State=UP PriorityTier=1 PreemptMode=REQUEUE GraceTime=${SLURM_TEST_GRACE_S:-30}
PartitionName=high Nodes=pacotestnode MaxTime=INFINITE State=UP PriorityTier=2 PreemptMode=OFF
CONF
    [ "$preempt" = preempt ] && echo "SlurmctldParameters=preempt_send_user_signal" >> "$d/slurm.conf"
  fi
  : > "$d/plugstack.conf"
  export SLURM_CONF=$d/slurm.conf
  slurmctld -f "$d/slurm.conf" || return 1
  slurmd -f "$d/slurm.conf" -N pacotestnode || return 1
  # the node comes up idle within a few seconds
  local i
  for i in $(seq 1 60); do
    if sinfo -h -n pacotestnode -o '%t' 2>/dev/null | grep -Eq '^(idle|mix|alloc)'; then return 0; fi
    sleep 0.5
  done
  echo "slurm_start: the node did not come up; slurmctld/slurmd logs:" >&2
  tail -n 20 "$d/log/slurmctld.log" "$d/log/slurmd.log" >&2
  return 1
}

# end every job, then the daemons (by their pid files), then any job process of this cluster
# still alive (found by its SLURM_CONF, which names this test's folder)
slurm_stop() {
  local d=${SLURM_TEST_DIR:-}
  [ -n "$d" ] || return 0
  # the controller alive: every job of this cluster killed and cancelled first (bounded waits: a
  # client retries a dead controller for a long time)
  if [ -f "$d/slurmctld.pid" ] && kill -0 "$(cat "$d/slurmctld.pid")" 2>/dev/null; then
    timeout 20 scancel --user=root >/dev/null 2>&1 || true
    for _ in $(seq 1 40); do
      [ -z "$(timeout 5 squeue -h -o %i 2>/dev/null)" ] && break
      sleep 0.25
    done
  fi
  local f pid
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$d/$f" ] || continue
    pid=$(cat "$d/$f" 2>/dev/null)
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
  done
  for f in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$d/$f" ] || continue
    pid=$(cat "$d/$f" 2>/dev/null)
    for _ in $(seq 1 40); do kill -0 "$pid" 2>/dev/null || break; sleep 0.25; done
    kill -9 "$pid" 2>/dev/null
    rm -f "$d/$f"
  done
  # slurmstepd and job processes left behind: their environment names this cluster's conf (the
  # scan's own tr and grep run with SLURM_CONF emptied, so they never match)
  local p
  for p in /proc/[0-9]*; do
    { SLURM_CONF= tr '\0' '\n' < "$p/environ"; } 2>/dev/null |
      SLURM_CONF= grep -qx "SLURM_CONF=$d/slurm.conf" || continue
    [ "${p#/proc/}" = "$$" ] && continue
    kill -9 "${p#/proc/}" 2>/dev/null
  done
  SLURM_TEST_DIR=""
}

# the tests' failure report (needs $suite, $bin, $tmp): the message, the sweep's status, the
# queue, the tail of every job output and of both daemons' logs; exits 1
fail() {
  echo "FAIL ($suite): $*"
  echo "--- sweep status"; "$bin" sweep --status --dir "$tmp/sweep" 2>&1
  echo "--- squeue"; squeue 2>&1
  for f in "$tmp"/sweep/slurm/*.out "$tmp"/*.out; do [ -f "$f" ] && { echo "--- $f"; tail -n 30 "$f"; }; done
  echo "--- slurmctld.log"; tail -n 30 "$tmp/cluster/log/slurmctld.log" 2>/dev/null
  echo "--- slurmd.log"; tail -n 30 "$tmp/cluster/log/slurmd.log" 2>/dev/null
  exit 1
}

# wait_for SECONDS COMMAND...: until COMMAND succeeds; a failure after SECONDS (never hangs)
wait_for() {
  local limit=$1 t=0
  shift
  until "$@"; do
    sleep 0.2
    t=$((t + 1))
    [ $t -ge $((limit * 5)) ] && return 1
  done
  return 0
}
