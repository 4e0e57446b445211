#!/usr/bin/env bash
# Slurm's own stop signals on the sweep's Slurm launcher, on a real single-node Slurm of the
# test's own (test/slurm_cluster.sh; everything it starts is ended when the test ends). One tiny
# point (paco, seed 1, 2000 env steps) as a one-element array job; the signal comes from
# slurmctld itself, never from the test:
#   timelimit (ctest sweep_slurm_timelimit): the element asks for --time=1 (a minute, Slurm's
#     least) and --signal=B:TERM@20; slurmctld sends the warning at its periodic time-limit check,
#     the first one within 20 + 30 s of the end. It checks every 30 s from its start (measured on
#     slurm-wlm 22.05; slurm.conf(5) has no option for it): here the first check, ~27 s after the
#     element starts, so this suite takes ~45 s.
#   preempt (ctest sweep_slurm_preempt): the element runs in partition "low"; a job in partition
#     "high" (PriorityTier 2) that needs the whole node preempts it (PreemptMode=REQUEUE,
#     GraceTime 30 s, preempt_send_user_signal: the element's own B:TERM at once).
#   preempt-nosignal (ctest sweep_slurm_preempt_nosignal): the same preemption on a cluster without
#     preempt_send_user_signal, as most are: at the start of GraceTime Slurm sends SIGTERM to the
#     job's steps only, never to the batch shell (the element); the element's signal step (an
#     srun of `sweep --relay-term-to`) hears it and relays it to the element.
#   preempt-nograce (ctest sweep_slurm_preempt_nograce): the same cluster with GraceTime 0 and
#     KillWait 30 s: the preemption is the kill at once (SIGTERM to the batch shell and the steps,
#     SIGKILL KillWait seconds later) and Slurm requeues the job itself; the element checkpoints
#     within KillWait and finds its job already pending again.
# In all, the element forwards SIGTERM to its trainer, which checkpoints; the element records the
# point as pending and requeues itself (or finds Slurm did); Slurm starts it again (after the cluster's cred_expire), it
# resumes from that checkpoint and finishes; its eval.csv is byte-equal to an uninterrupted run of the same point (a local sweep of
# the same plan), as resume is bit-identical. So that the run is still running when the signal
# comes on any machine, the test pauses the trainer (SIGSTOP, after its first checkpoint) until the
# element has received Slurm's signal, then lets it go on (SIGCONT): the signal handling itself is
# untouched. Skipped (exit 77) where Slurm or munge is not installed or we are not root.
# Usage: sweep_slurm_signals_test.sh PACO_MT10_BINARY REPO_ROOT timelimit|preempt|preempt-nosignal|preempt-nograce
set -uo pipefail
bin=$1
root=$2
mode=${3:-}
suite=sweep_slurm_${mode//-/_}
case "$mode" in
  timelimit | preempt | preempt-nosignal | preempt-nograce) ;;
  *) echo "usage: $0 PACO_MT10_BINARY REPO_ROOT timelimit|preempt|preempt-nosignal|preempt-nograce"; exit 2 ;;
esac
source "$root/test/slurm_cluster.sh"
why=$(slurm_missing)
if [ -n "$why" ]; then
  echo "SKIP ($suite): $why"
  exit 77
fi
tmp=$(mktemp -d "/tmp/paco_test_slurm_${mode}_XXXXXX")
run=$tmp/sweep/runs/paco-s1
# whatever happens: the paused trainer goes on (so it can end), the reference run, the jobs and
# the daemons end, the folder goes
frozen=""
ref_pid=""
cleanup() {
  [ -n "$frozen" ] && kill -CONT "$frozen" 2>/dev/null
  [ -n "$ref_pid" ] && { kill "$ref_pid" 2>/dev/null; wait "$ref_pid" 2>/dev/null; }
  slurm_stop
  [ -n "${PACO_KEEP_TEST_DIRS:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# the plan: one tiny point; the element's resources as the mode needs them
if [ "$mode" = timelimit ]; then
  slurm='{"cpus_per_task": 1, "time": "00:01:00", "signal_s": 20}'
else
  slurm='{"cpus_per_task": 1, "time": "00:10:00", "signal_s": 60, "partition": "low"}'
fi
write_plan() {
  cat > "$1" <<EOF
{"dir": "$2",
 "base": {"profile": "tiny", "ckpt_every": 200, "eval_every": 1000},
 "grid": {"preset": ["paco"], "seed": [1]},
 "slurm": $slurm}
EOF
}
write_plan "$tmp/plan.json" "$tmp/sweep"
write_plan "$tmp/ref_plan.json" "$tmp/ref"
# the uninterrupted run of the same point, beside the test (the same binary and thread count)
"$bin" sweep --plan "$tmp/ref_plan.json" --launcher local --threads 1 > "$tmp/ref.log" 2>&1 &
ref_pid=$!

# two CPUs: the element takes one; the preempting job asks for both
cluster=preempt
case "$mode" in
  preempt-nosignal) cluster=preempt-nosignal ;;
  preempt-nograce) cluster=preempt-nosignal; export SLURM_TEST_GRACE_S=0 SLURM_TEST_KILLWAIT_S=30 ;;
esac
slurm_start "$tmp/cluster" 2 "$cluster" || fail "the test's Slurm did not start"
if [ "$cluster" = preempt-nosignal ]; then
  scontrol show config | grep -q preempt_send_user_signal && fail "the cluster has preempt_send_user_signal"
fi
out=$("$bin" sweep --plan "$tmp/plan.json" --launcher slurm 2>&1) || fail "submit: $out"
echo "$out"
job=$(echo "$out" | sed -n 's/.*submitted Slurm job \([0-9]*\):.*/\1/p')
[ -n "$job" ] || fail "no job id in: $out"
element=${job}_0
element_log=$tmp/sweep/slurm/${element}.out

# the trainer paused after its first checkpoint (its pid is in its run folder's lock), unless
# Slurm's signal came first (a machine so slow that the trainer took half a minute to start)
signalled() { grep -q "Terminated: stopping" "$element_log" 2>/dev/null; }
wait_for 90 test -f "$run/ckpt/latest" || fail "paco-s1 never checkpointed"
trainer=$(cat "$run/.lock" 2>/dev/null)
if ! signalled && [ -n "$trainer" ] && kill -STOP "$trainer" 2>/dev/null; then
  frozen=$trainer
  echo "paused the trainer (pid $trainer) at $(date +%T)"
elif ! signalled; then
  fail "the trainer (pid '$trainer') ended before Slurm's signal"
fi

if [ "$mode" != timelimit ]; then
  # the preemptor: both CPUs of the node, from the higher partition
  high=$(sbatch --parsable -p high -c 2 -o "$tmp/high.out" --wrap 'echo "high job ran"') ||
    fail "could not submit the preempting job"
  echo "submitted the preempting job $high at $(date +%T)"
fi
# Slurm's signal reaches the element (it says so in its log); then the trainer goes on
wait_for 90 signalled || fail "the element never got Slurm's SIGTERM"
echo "the element got Slurm's SIGTERM at $(date +%T)"
# Slurm's record: the element was chosen for preemption (its grace time started), or not; with
# no grace time Slurm has requeued it at once (its record is checked below)
if [ "$mode" = preempt-nograce ]; then
  :
elif [ "$mode" != timelimit ]; then
  scontrol show job "$element" | grep -Eq "PreemptTime=[0-9]" || fail "Slurm shows no preemption of $element"
else
  scontrol show job "$element" | grep -q "PreemptTime=None" || fail "Slurm shows a preemption of $element"
fi
[ -n "$frozen" ] && kill -CONT "$frozen" 2>/dev/null
frozen=""

requeued() { grep -q '"requeues": 1' "$run/point.json"; }
wait_for 60 requeued || fail "paco-s1 was not requeued"
# the requeued element starts again by itself after the cluster's cred_expire (5 s); for the time
# limit, the rest of the run gets room (a real run gets its whole --time again)
if [ "$mode" = timelimit ]; then
  scontrol update JobId="$element" TimeLimit=10 || fail "could not raise the time limit of $element"
fi

all_done() { [ -z "$(squeue -h -o %i 2>/dev/null)" ]; }
wait_for 150 all_done || fail "the jobs did not end in 150 s"
wait "$ref_pid" || { cat "$tmp/ref.log"; fail "the uninterrupted reference run failed"; }
ref_pid=""

# where the element stopped: its log's requeue line and its resume
cat "$element_log"
stopped_at=$(sed -n 's/.*paco-s1: stopped by Slurm (signal 15) at \([0-9]*\) env steps; requeued as job .*/\1/p' "$element_log")
[ -n "$stopped_at" ] || fail "the element's log does not say it was stopped by Slurm and requeued"
[ "$stopped_at" -gt 0 ] && [ "$stopped_at" -lt 2000 ] || fail "stopped at $stopped_at env steps"
grep -q "paco-s1: resuming at $stopped_at env steps" "$element_log" || fail "no resume at $stopped_at"
if [ "$mode" = preempt-nograce ]; then
  # Slurm preempted the element at once and requeued it itself before the element's SIGTERM came
  # (slurm-wlm 22.05): the element's scontrol requeue found the job pending again
  grep -q "DUE TO PREEMPTION" "$element_log" || fail "Slurm did not preempt the element"
  grep -Eq "preempted JobId=${element}\(.*has been requeued" "$tmp/cluster/log/slurmctld.log" ||
    fail "slurmctld.log has no requeue of $element for preemption"
  grep -q "paco-s1: stopped by Slurm (signal 15) at $stopped_at env steps; Slurm requeued job $element\$" "$element_log" ||
    fail "the element did not find its job requeued by Slurm"
  ! grep -q "scontrol requeue .* failed" "$element_log" || fail "the element's requeue failed"
else
  # the element ended its first run itself: Slurm neither timed it out nor killed it for preemption
  ! grep -q "DUE TO TIME LIMIT\|DUE TO PREEMPTION" "$element_log" || fail "Slurm ended the element itself"
fi
[ "$(grep -c '^\[sweep\] .* train --resume ' "$run/output.log")" = 1 ] || fail "paco-s1 did not resume once"
# Slurm's own count of the element's restarts
scontrol show job "$element" | grep -q "Restarts=1 " || fail "Slurm does not count one restart"
if [ "$mode" != timelimit ]; then
  grep -qx "high job ran" "$tmp/high.out" || fail "the preempting job did not run"
fi
# without preempt_send_user_signal the SIGTERM came to the job's steps: the signal step relayed it
if [ "$mode" = preempt-nosignal ]; then
  grep -q "signal step: SIGTERM to the job's steps: relayed to the element" "$element_log" ||
    fail "the element's signal step did not relay Slurm's SIGTERM"
fi

/usr/bin/python3 - "$tmp/sweep" "$tmp/ref" <<'PYEOF' || fail "the run folders are not as expected"
import json, sys
s, ref = sys.argv[1], sys.argv[2]
j = json.load(open(f"{s}/runs/paco-s1/point.json"))
assert j["state"] == "finished" and j["env_steps"] == 2000, j
assert j["requeues"] == 1 and j["relaunches"] == 0 and j["seeds_tried"] == [1], j
r = json.load(open(f"{ref}/runs/paco-s1/point.json"))
assert r["state"] == "finished" and r["requeues"] == 0, r
# the stopped and resumed run is the uninterrupted one (resume is bit-identical)
a = open(f"{s}/runs/paco-s1/eval.csv").read()
b = open(f"{ref}/runs/paco-s1/eval.csv").read()
assert a == b, (a, b)
assert [l.split(",")[0] for l in a.splitlines()[1:]] == ["1000", "2000"], a
print("run folders: ok (eval.csv equal to the uninterrupted run's)")
PYEOF
status=$("$bin" sweep --status --dir "$tmp/sweep") || fail "sweep --status failed"
echo "$status"
echo "$status" | grep -q "paco-s1  finished at 2000 env steps \[requeued 1 x\]" || fail "status: paco-s1"
echo "$suite: ok"
