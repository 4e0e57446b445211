#!/usr/bin/env bash
# The Slurm launcher on a real single-node Slurm of its own (test/slurm_cluster.sh: munged,
# slurmctld and slurmd with a temporary configuration, spool and munge key, on free ports; all of
# it ended when the test ends): a tiny sweep of 2 presets x 2 seeds submitted as one array job;
# one element is sent SIGTERM (as Slurm does before the time limit or on preemption) after its
# first checkpoint, checkpoints and requeues itself, and resumes when the job runs again; every
# point finishes. Skipped (exit 77) where Slurm or munge is not installed or we are not root.
# Usage: sweep_slurm_test.sh PACO_MT10_BINARY REPO_ROOT       (ctest: sweep_slurm)
set -uo pipefail
bin=$1
root=$2
suite=sweep_slurm
source "$root/test/slurm_cluster.sh"
why=$(slurm_missing)
if [ -n "$why" ]; then
  echo "SKIP (sweep_slurm): $why"
  exit 77
fi
tmp=$(mktemp -d /tmp/paco_test_slurm_XXXXXX)
# whatever happens: the jobs and daemons end, the folder goes
scancel_pid=""
cleanup() {
  [ -n "$scancel_pid" ] && kill "$scancel_pid" 2>/dev/null
  slurm_stop
  [ -n "${PACO_KEEP_TEST_DIRS:-}" ] || rm -rf "$tmp"
}
trap cleanup EXIT
trap 'exit 1' INT TERM


# two CPUs: two elements at a time, one thread each
slurm_start "$tmp/cluster" 2 || fail "the test's Slurm did not start"

cat > "$tmp/plan.json" <<EOF
{"dir": "$tmp/sweep",
 "base": {"profile": "tiny", "ckpt_every": 200, "eval_every": 1000},
 "grid": {"preset": ["paco", "mt-sac"], "seed": [1, 2]},
 "slurm": {"cpus_per_task": 1, "signal_s": 60, "time": "00:10:00"}}
EOF
out=$("$bin" sweep --plan "$tmp/plan.json" --launcher slurm 2>&1) || fail "submit: $out"
echo "$out"
job=$(echo "$out" | sed -n 's/.*submitted Slurm job \([0-9]*\):.*/\1/p')
[ -n "$job" ] || fail "no job id in: $out"
script=$tmp/sweep/slurm/sweep.sbatch
for line in "#SBATCH --array=0-3" "#SBATCH --requeue" "#SBATCH --signal=B:TERM@60" \
            "#SBATCH --cpus-per-task=1" "#SBATCH --time=00:10:00"; do
  grep -qxF -- "$line" "$script" || fail "$script has no line '$line'"
done
grep -q '^#SBATCH --mem=[0-9]*M$' "$script" || fail "$script: no --mem from the memory plan"

# element 0 (paco-s1): SIGTERM to its batch step after its first checkpoint, as Slurm sends it
wait_for 90 test -f "$tmp/sweep/runs/paco-s1/ckpt/latest" || fail "paco-s1 never checkpointed"
# (slurm 22.05's scancel delivers it at once, then, the job being requeued meanwhile, answers "Job
# can not be altered now" and keeps retrying: it would signal the element again once it runs
# again. So it runs in the background and is ended by pid once the requeue is seen)
scancel --batch --signal=TERM "${job}_0" >/dev/null 2>&1 &
scancel_pid=$!
requeued() { grep -q '"requeues": 1' "$tmp/sweep/runs/paco-s1/point.json"; }
wait_for 60 requeued || fail "paco-s1 was not requeued"
kill "$scancel_pid" 2>/dev/null
wait "$scancel_pid" 2>/dev/null
scancel_pid=""
# (the requeued element starts again by itself after the cluster's cred_expire, 5 s)

# every element to its end
all_done() { [ -z "$(squeue -h -j "$job" -o %i 2>/dev/null)" ]; }
wait_for 150 all_done || fail "the job did not end in 150 s"

# the run folders: every point finished at the tiny profile's 2000 env steps
/usr/bin/python3 - "$tmp/sweep" <<'PYEOF' || fail "the run folders are not as expected"
import csv, json, sys
s = sys.argv[1]
for point, method, seed in (("paco-s1", "paco", 1), ("paco-s2", "paco", 2),
                            ("mt-sac-s1", "mt-sac", 1), ("mt-sac-s2", "mt-sac", 2)):
    j = json.load(open(f"{s}/runs/{point}/point.json"))
    assert j["point"] == point and j["method"] == method and j["seed"] == seed, j
    assert j["state"] == "finished" and j["env_steps"] == 2000, j
    assert j["relaunches"] == 0 and j["seeds_tried"] == [seed], j
    assert j["requeues"] == (1 if point == "paco-s1" else 0), j
    rows = list(csv.DictReader(open(f"{s}/runs/{point}/eval.csv")))
    assert [int(float(r["env_steps"])) for r in rows] == [1000, 2000], (point, rows)
    c = json.load(open(f"{s}/runs/{point}/config.json"))
    assert c["seed"] == seed and c["profile"] == "tiny" and c["threads"] == 1, c
print("run folders: ok")
PYEOF
# the stopped point resumed from its checkpoint (once), the others ran straight through
# (the sweep heads each attempt's part of output.log with its command)
[ "$(grep -c '^\[sweep\] .* train --resume ' "$tmp/sweep/runs/paco-s1/output.log")" = 1 ] ||
  fail "paco-s1 did not resume once"
[ "$(grep -c '^\[sweep\] ' "$tmp/sweep/runs/mt-sac-s2/output.log")" = 1 ] || fail "mt-sac-s2 ran more than once"
grep -q "requeued as job ${job}_0" "$tmp/sweep/slurm/${job}_0.out" || fail "element 0's log does not say it requeued"
status=$("$bin" sweep --status --dir "$tmp/sweep") || fail "sweep --status failed"
echo "$status"
echo "$status" | grep -q "4 points: 4 finished" || fail "status does not show 4 finished"
echo "$status" | grep -q "paco-s1    finished at 2000 env steps \[requeued 1 x\]" || fail "status: paco-s1"
scontrol show job "${job}_0" | grep -q "Restarts=1 " || fail "Slurm does not count one restart of ${job}_0"

# a summary where the binary has one (summarize), else the files above were the check
if "$bin" summarize --help >/dev/null 2>&1; then
  "$bin" summarize "$tmp/sweep" > "$tmp/summarize.log" 2>&1 || { cat "$tmp/summarize.log"; fail "summarize failed"; }
  /usr/bin/python3 - "$tmp/sweep" <<'PYEOF' || fail "summary.json"
import glob, json, sys
f = glob.glob(f"{sys.argv[1]}/**/summary.json", recursive=True)
assert f, "no summary.json"
m = json.load(open(f[0]))["methods"]
for name in ("paco", "mt-sac"):
    assert m[name]["runs"] == 2 and m[name]["finished"] == 2, m[name]
print("summary: ok")
PYEOF
else
  echo "summarize: not in this binary (point.json and eval.csv checked directly)"
fi

# submitting again: nothing left to run
again=$("$bin" sweep --dir "$tmp/sweep" --launcher slurm 2>&1) || fail "second submit: $again"
echo "$again" | grep -q "nothing to submit" || fail "second submit: $again"
echo "sweep_slurm: ok"
