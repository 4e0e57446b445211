#!/usr/bin/env bash
# The peers (run/peers/, ctest: peers). Without the peers' venv: the bad-input paths of the peer
# hooks and scripts give one-line errors (exit 2, or 3 for a missing venv), then the rest is
# skipped with the reason. With it (run/peers/setup.sh, or PEERS_VENV=DIR): the Meta-World 3
# cross-check on one short episode of three MT10 tasks and of two further MT50 tasks must be
# within the targets (reward 1e-4, success identical, observation 1e-5) on every step apart from
# the listed exceptions, and the EnvPool peer must report a rate.
# Usage: peers_test.sh PACO_MT10_BINARY REPO_ROOT
set -euo pipefail
bin=$1
root=$2
tmp=$(mktemp -d /tmp/paco_test_peers_XXXXXX)
trap 'rm -rf "$tmp"' EXIT

# expect_error CODE CMD...: CMD fails with exit CODE and one line on stderr
expect_error() {
  local want=$1; shift
  local rc=0
  "$@" > "$tmp/out" 2> "$tmp/err" || rc=$?
  if [[ $rc != "$want" ]]; then
    echo "expected exit $want, got $rc: $*"; cat "$tmp/out" "$tmp/err"; exit 1
  fi
  if [[ $(wc -l < "$tmp/err") != 1 ]]; then
    echo "expected one line on stderr: $*"; cat "$tmp/err"; exit 1
  fi
}

# bad input, venv or not
expect_error 2 "$bin" bench update --peer torch3
expect_error 2 "$bin" bench env --peer gym
expect_error 2 "$bin" replay-states --states "$tmp/none.jsonl" --assets "$tmp"
expect_error 2 "$bin" replay-states --assets "$tmp"
echo '{"metaworld": "x"}' > "$tmp/bad.jsonl"
echo 'not json' >> "$tmp/bad.jsonl"
expect_error 2 "$bin" replay-states --states "$tmp/bad.jsonl" --assets "$tmp"
expect_error 2 "$bin" act-server --ckpt "$tmp/none.bin"
# every MT50 task's stored reset quantities are mapped to Meta-World's attributes
"$bin" replay-states --check-layouts | grep -q "layouts of all 50 tasks fit" ||
  { echo "replay-states --check-layouts failed"; "$bin" replay-states --check-layouts; exit 1; }
expect_error 2 bash "$root/run/peers/crosscheck_metaworld.sh" --json "$tmp/x.json"
expect_error 2 bash "$root/run/peers/crosscheck_metaworld.sh" --episodes 1 --json "$tmp/x.json" \
  --benchmark MT25
PEERS_VENV="$tmp/no-venv" expect_error 3 bash "$root/run/peers/crosscheck_metaworld.sh" \
  --episodes 1 --json "$tmp/x.json"
expect_error 2 bash "$root/run/peers/setup.sh" --bogus

venv="${PEERS_VENV:-$root/.venv-peers}"
if [[ ! -x "$venv/bin/python" ]] ||
   ! "$venv/bin/python" -c "import metaworld, mujoco" 2>/dev/null; then
  echo "SKIP (peers): no peers venv with Meta-World at $venv (make it with run/peers/setup.sh);"
  echo "  the bad-input checks above passed, the cross-check and the env peers were not run"
  exit 0
fi
# a missing venv makes the bench hooks fail in one line; here it exists, so they reach the peers

# the cross-check: one 80-step episode of three MT10 tasks that exercise the listed differences
# (pick-place: caging margins on the live pads; button: v3's success threshold; window-close: the
# stale first observation) and of two further MT50 tasks (bin-picking: a margin v3 sets at its
# first step; stick-pull: two stored quantities and v3's own caging), in one run (MT1 per task);
# the full tables are run/peers/crosscheck_metaworld.sh --episodes N [--benchmark MT50]
tasks=pick-place-v3,button-press-topdown-v3,window-close-v3,bin-picking-v3,stick-pull-v3
PACO_BINARY="$bin" bash "$root/run/peers/crosscheck_metaworld.sh" --episodes 1 --max-steps 80 \
  --benchmark MT50 --tasks "$tasks" \
  --json "$tmp/cc.json" > "$tmp/cc.log" 2>&1 || { cat "$tmp/cc.log"; exit 1; }
"$venv/bin/python" - "$tmp/cc.json" "$tasks" <<'EOF' || { cat "$tmp/cc.log"; exit 1; }
import json, sys
r = json.load(open(sys.argv[1]))
names = sys.argv[2].split(",")
assert r["metaworld"] == "3.1.1", r["metaworld"]
assert sorted(r["tasks"]) == sorted(names), list(r["tasks"])
for name, t in r["tasks"].items():
    assert t["steps"] == 81, (name, t["steps"])
    assert t["max_reward_diff"] <= 1e-4, (name, t)
    assert t["success_mismatches"] == 0, (name, t)
    assert t["max_obs_diff"] <= 1e-5, (name, t)
# the documented differences were met and explained, not absent
ex = {name: " ".join(t["exceptions"]) for name, t in r["tasks"].items()}
assert "first observation" in ex["window-close-v3"], ex["window-close-v3"]
assert "stick_init_pos" in ex["stick-pull-v3"], ex["stick-pull-v3"]
assert r["within_targets"] is True
print(f"cross-check: {len(names)} tasks within the targets")
EOF

# the EnvPool env peer reports a rate on 10 vector steps (the Meta-World one builds the whole MT10
# benchmark first, minutes on a busy machine: bench env --peer metaworld shows it)
for p in envpool; do
  "$venv/bin/python" "$root/run/peers/env_peers.py" --peer "$p" --steps 10 --threads 1 \
    > "$tmp/$p.log" 2>&1 || { cat "$tmp/$p.log"; exit 1; }
  grep -q "^RESULT peer=$p threads=1 env_steps_per_s=" "$tmp/$p.log" ||
    { cat "$tmp/$p.log"; exit 1; }
done
echo "env peers: envpool reports a rate"
