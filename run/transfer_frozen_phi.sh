#!/usr/bin/env bash
# Transfer on a frozen Phi (the paper's appendix) at the small profile (NOT the paper's setting):
# PaCo (K = 3) on reach, door-open and drawer-open, then each new task learned as a new w on the
# frozen sets (and, with GROW, also with GROW - 3 new trainable sets appended), against a fresh
# single-task SAC on that task given the same env steps; each merged checkpoint re-evaluates the
# old tasks.
# Usage: run/transfer_frozen_phi.sh [SRC_STEPS] [NEW_STEPS] [THREADS] [NEW_TASKS] [EVAL_EVERY] [GROW]
#   NEW_TASKS: comma-separated (default drawer-close, the paper's example); GROW: K' > 3 or empty.
set -euo pipefail
cd "$(dirname "$0")/.."
src_steps="${1:-600000}"
new_steps="${2:-100000}"
threads="${3:-1}"
new_tasks="${4:-drawer-close}"
eval_every="${5:-10000}"
grow="${6:-}"
make -s
# The source: Phi (K = 3) and w on the three old tasks; skipped when its run already finished.
if [ ! -f runs/tf-source/ckpt/latest ]; then
  ./paco_mt10 train --preset paco-k3 --benchmark reach,door-open,drawer-open --profile small \
    --env-steps "$src_steps" --eval-every 50000 --threads "$threads" --run-dir runs/tf-source
fi
src=$(cat runs/tf-source/ckpt/latest)
case "$src" in /*) ;; *) src="runs/tf-source/ckpt/$src" ;; esac
./paco_mt10 eval --ckpt "$src" --threads "$threads" --json runs/tf-source/eval_source.json
IFS=',' read -r -a tasks <<< "$new_tasks"
for task in "${tasks[@]}"; do
  # The new task as a new w (and alpha) on the frozen sets, then the merged checkpoint's old tasks.
  ./paco_mt10 transfer --from "$src" --task "$task" --env-steps "$new_steps" \
    --eval-every "$eval_every" --threads "$threads" --run-dir "runs/tf-transfer-$task"
  ./paco_mt10 eval --ckpt "runs/tf-transfer-$task/merged.ckpt" --threads "$threads" \
    --json "runs/tf-transfer-$task/eval_merged.json"
  # The same with new trainable sets appended to the frozen ones.
  if [ -n "$grow" ]; then
    ./paco_mt10 transfer --from "$src" --task "$task" --grow "$grow" --env-steps "$new_steps" \
      --eval-every "$eval_every" --threads "$threads" --run-dir "runs/tf-grow$grow-$task"
    ./paco_mt10 eval --ckpt "runs/tf-grow$grow-$task/merged.ckpt" --threads "$threads" \
      --json "runs/tf-grow$grow-$task/eval_merged.json"
  fi
  # The baseline: a fresh single-task SAC with the same env steps.
  ./paco_mt10 train --preset single-task-sac --benchmark "$task" --profile small \
    --env-steps "$new_steps" --eval-every "$eval_every" --threads "$threads" \
    --run-dir "runs/tf-single-$task"
done
