#!/usr/bin/env bash
# The paper's 3-task policy-subspace study (§5.4, Fig. 3) at the small profile (NOT the paper's
# setting): paco-subspace (K = 2, w on the unit circle) on reach, push and peg-insert-side, then
# the subspace sweep on its last checkpoint and clips of the learned peg-insert-side policy and
# two sampled ones. Usage: run/subspace_3task.sh [ENV_STEPS] [THREADS] [ANGLE_A] [ANGLE_B]
# (resumable: rerun it)
set -euo pipefail
cd "$(dirname "$0")/.."
steps="${1:-1000000}"
threads="${2:-1}"
dir=runs/subspace-3task-s1
out=run/results/subspace_3task
make -s
if [ -f "$dir/ckpt/latest" ]; then
  ./paco_mt10 train --resume "$dir" --threads "$threads" --env-steps "$steps"
else
  ./paco_mt10 train --preset paco-subspace --benchmark reach,push,peg-insert-side \
    --profile small --env-steps "$steps" --eval-every 50000 --ckpt-every 50000 \
    --threads "$threads" --run-dir "$dir"
fi
./paco_mt10 subspace --run "$dir" --samples 36 --episodes 10 --threads "$threads" --out "$out"
# clips: the learned peg-insert-side policy, and the policies at two sampled angles A and B
# (degrees; the README says which were picked from the sweep and why)
a="${3:-0}"
b="${4:-180}"
clip() {  # clip NAME [--w X,Y]
  local name=$1
  shift
  ./paco_mt10 render --run "$dir" --task peg-insert-side --size 240x240 --stride 2 --fps 40 \
    --threads "$threads" "$@" --out "$out/$name.mp4"
}
wof() { /usr/bin/python3 -c "import math,sys; d=math.radians(float(sys.argv[1])); print(f'{math.cos(d):.6f},{math.sin(d):.6f}')" "$1"; }
clip peg_learned
clip "peg_sampled_${a}deg" --w "$(wof "$a")"
clip "peg_sampled_${b}deg" --w "$(wof "$b")"
