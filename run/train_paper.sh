#!/usr/bin/env bash
# PaCo on MT10-rand with the paper's settings (K = 5, 3x400, batch 1280, lr 3e-4, gamma 0.99,
# epsilon 3e3, 150-step episodes, 20M env steps). Usage: run/train_paper.sh [SEED] [extra flags]
# Resume an interrupted run with: ./paco_mt10 train --resume runs/paper-paco-s<SEED>
set -euo pipefail
cd "$(dirname "$0")/.."
seed="${1:-1}"
shift || true
make -s
exec ./paco_mt10 train --preset paco --profile paper --seed "$seed" --threads "${THREADS:-2}" \
  --run-dir "runs/paper-paco-s${seed}" "$@"
