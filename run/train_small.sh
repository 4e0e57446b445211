#!/usr/bin/env bash
# The small profile (NOT the paper's setting: 3x128 nets, batch 320 = 32 per task, 1M env steps)
# for PaCo and MT-SAC, seeds 1 and 2, one run after the other, then the success summary.
# Usage: run/train_small.sh [THREADS]      (runs/small-<preset>-s<seed>/, resumable)
set -euo pipefail
cd "$(dirname "$0")/.."
threads="${1:-2}"
make -s
for preset in paco mt-sac; do
  for seed in 1 2; do
    dir="runs/small-${preset}-s${seed}"
    if [ -f "$dir/ckpt/latest" ]; then
      ./paco_mt10 train --resume "$dir" --threads "$threads"
    else
      ./paco_mt10 train --preset "$preset" --profile small --seed "$seed" --threads "$threads" \
        --run-dir "$dir"
    fi
  done
done
./paco_mt10 summarize runs/small-paco-s1 runs/small-paco-s2 runs/small-mt-sac-s1 \
  runs/small-mt-sac-s2 --out runs/small_summary
