#!/usr/bin/env bash
# Transfer on a frozen Phi (the paper's appendix) at the small profile (NOT the paper's setting):
# PaCo (K = 3) on reach, door-open and drawer-open, then drawer-close learned as a new w on the
# frozen sets, against a fresh single-task SAC on drawer-close given the same env steps; the
# merged checkpoint re-evaluates the old tasks. Usage: run/transfer_frozen_phi.sh [SRC_STEPS]
# [NEW_STEPS] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
src_steps="${1:-600000}"
new_steps="${2:-100000}"
threads="${3:-1}"
make -s
./paco_mt10 train --preset paco-k3 --benchmark reach,door-open,drawer-open --profile small \
  --env-steps "$src_steps" --eval-every 50000 --threads "$threads" --run-dir runs/tf-source
src=$(cat runs/tf-source/ckpt/latest)
case "$src" in /*) ;; *) src="runs/tf-source/ckpt/$src" ;; esac
./paco_mt10 transfer --from "$src" --task drawer-close --env-steps "$new_steps" \
  --eval-every 10000 --threads "$threads" --run-dir runs/tf-transfer
./paco_mt10 train --preset single-task-sac --benchmark drawer-close --profile small \
  --env-steps "$new_steps" --eval-every 10000 --threads "$threads" --run-dir runs/tf-single
./paco_mt10 eval --ckpt "$src" --threads "$threads" --json runs/tf-source/eval_source.json
./paco_mt10 eval --ckpt runs/tf-transfer/merged.ckpt --threads "$threads" \
  --json runs/tf-transfer/eval_merged.json
