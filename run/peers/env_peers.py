"""Env peers of `paco_mt10 bench env`: env-steps/s of EnvPool's and Meta-World 3's MT10 envs.

Run with the peers' venv (run/peers/setup.sh); `bench env --peer envpool,metaworld` calls it.
Both step the ten MT10 tasks, one env per task, with uniform random actions in [-1, 1] for
--steps vector steps (after a tenth of that as warm-up) and report env-steps/s = steps x 10 / s:
  * metaworld: gymnasium.make_vec("Meta-World/MT10", vector_strategy="sync") of Meta-World 3
    (V2 reward, 500-step episodes with its auto-reset); one Python thread, whatever --threads is;
  * envpool: one EnvPool pool per task (MetaWorld/<Task>-v3, num_envs 1, one worker thread each,
    goal observable); all ten are sent a step before any is received, so the pools overlap on the
    cores the process may use.
--threads T pins the process to T cores (os.sched_setaffinity), the same budget our VecEnv gets.
Output: `RESULT peer=NAME threads=T env_steps_per_s=X` (the line `bench env` parses).
"""
import argparse
import importlib.metadata as md
import os
import sys
import time

import numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--peer", choices=["envpool", "metaworld"], required=True)
ap.add_argument("--steps", type=int, default=1000, help="vector steps timed")
ap.add_argument("--threads", type=int, default=1, help="cores the process may use")
ap.add_argument("--seed", type=int, default=1)
args = ap.parse_args()

# the core budget: the first T cores this process may run on
cores = sorted(os.sched_getaffinity(0))
if args.threads < 1 or args.threads > len(cores) or args.steps < 10:
    sys.exit(f"env_peers.py: --threads must be in [1, {len(cores)}] and --steps >= 10")
os.sched_setaffinity(0, set(cores[: args.threads]))

MT10_V3 = ["reach-v3", "push-v3", "pick-place-v3", "door-open-v3", "drawer-open-v3",
           "drawer-close-v3", "button-press-topdown-v3", "peg-insert-side-v3", "window-open-v3",
           "window-close-v3"]
rng = np.random.default_rng(args.seed)


def actions(n_steps, n_envs):  # (steps, envs, 4), drawn before timing
    return rng.uniform(-1.0, 1.0, size=(n_steps, n_envs, 4)).astype(np.float32)


if args.peer == "metaworld":
    import gymnasium as gym
    import metaworld  # noqa: F401  (registers Meta-World/MT10)

    envs = gym.make_vec("Meta-World/MT10", vector_strategy="sync", seed=args.seed)
    envs.reset(seed=args.seed)
    n = envs.num_envs

    def run(acts):
        for a in acts:
            envs.step(a)
    version = "metaworld " + md.version("metaworld") + ", mujoco " + md.version("mujoco")
    threads_used = 1
else:
    import envpool

    def camel(name):  # reach-v3 -> MetaWorld/Reach-v3
        base, ver = name.rsplit("-", 1)
        return "MetaWorld/" + "".join(p[:1].upper() + p[1:] for p in base.split("-")) + "-" + ver

    pools = [envpool.make_gymnasium(camel(t), num_envs=1, batch_size=1, num_threads=1,
                                    seed=args.seed + i) for i, t in enumerate(MT10_V3)]
    for p in pools:
        p.async_reset()
    for p in pools:
        p.recv()
    n = len(pools)
    env_id = np.zeros(1, dtype=np.int32)

    def run(acts):
        for a in acts:
            for i, p in enumerate(pools):
                p.send(a[i: i + 1], env_id)
            for p in pools:
                p.recv()
    version = "envpool " + md.version("envpool")
    threads_used = args.threads

run(actions(max(args.steps // 10, 1), n))  # warm-up
acts = actions(args.steps, n)
t0 = time.perf_counter()
run(acts)
rate = args.steps * n / (time.perf_counter() - t0)
print(f"# {version}; {n} envs; {args.steps} vector steps; cores {cores[: args.threads]}")
print(f"RESULT peer={args.peer} threads={threads_used} env_steps_per_s={rate:.1f}")
