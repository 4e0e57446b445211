#!/usr/bin/env bash
# Cross-check of our task code against Meta-World 3 itself: Meta-World 3.1.1 (V2 reward) drives
# each MT10 (or MT50) task with its own scripted policy and records every step's MuJoCo state and
# its observation, reward and success (metaworld_record.py); our binary, loaded on the same scene
# files (Meta-World's packaged assets), is set to each state and computes the same three
# (paco_mt10 replay-states). Writes per task the largest differences and the exceptions that
# spec §6.1 explains.
# Usage: run/peers/crosscheck_metaworld.sh --episodes N --json F [--max-steps S] [--seed SEED]
#        [--benchmark MT10|MT50] [--tasks reach-v3,...] [--keep-states FILE]
# Needs the peers' venv (run/peers/setup.sh): exit 3 with one line when it is missing.
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="${PEERS_VENV:-$repo/.venv-peers}"
binary="${PACO_BINARY:-$repo/paco_mt10}"
episodes="" json="" max_steps=500 seed=0 tasks="" keep="" benchmark=MT10

# flags
while [[ $# -gt 0 ]]; do
  case "$1" in
    --episodes) episodes="$2"; shift 2 ;;
    --json) json="$2"; shift 2 ;;
    --max-steps) max_steps="$2"; shift 2 ;;
    --seed) seed="$2"; shift 2 ;;
    --tasks) tasks="$2"; shift 2 ;;
    --benchmark) benchmark="$2"; shift 2 ;;
    --keep-states) keep="$2"; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "crosscheck_metaworld.sh: unknown flag '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[[ "$episodes" =~ ^[1-9][0-9]*$ ]] || { echo "crosscheck_metaworld.sh: --episodes N (N >= 1) is required" >&2; exit 2; }
[[ -n "$json" ]] || { echo "crosscheck_metaworld.sh: --json FILE is required" >&2; exit 2; }
[[ "$benchmark" == MT10 || "$benchmark" == MT50 ]] || {
  echo "crosscheck_metaworld.sh: --benchmark is MT10 or MT50, not '$benchmark'" >&2; exit 2; }
[[ -x "$venv/bin/python" ]] || {
  echo "crosscheck_metaworld.sh: no peers venv at $venv (run run/peers/setup.sh)" >&2; exit 3; }
[[ -x "$binary" ]] || { echo "crosscheck_metaworld.sh: no binary at $binary (run make)" >&2; exit 2; }

# record with Meta-World, then replay with ours on Meta-World's own scene files
states="${keep:-$(mktemp /tmp/crosscheck_states.XXXXXX)}"
[[ -n "$keep" ]] || trap 'rm -f "$states"' EXIT
"$venv/bin/python" "$repo/run/peers/metaworld_record.py" --episodes "$episodes" \
  --max-steps "$max_steps" --seed "$seed" --benchmark "$benchmark" --tasks "$tasks" --out "$states"
assets="$("$venv/bin/python" "$repo/run/peers/metaworld_record.py" --print-assets)"
"$binary" replay-states --states "$states" --assets "$assets" --json "$json"
