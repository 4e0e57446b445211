"""Policy interop: a checkpoint trained by paco_mt10, evaluated inside Meta-World 3 (Python).

Run with the peers' venv (run/peers/setup.sh). The actions come from the checkpoint's own actor,
served by `paco_mt10 act-server --ckpt FILE` over a pipe (deterministic: tanh of the mean, the
code `eval` runs); the environment is Meta-World 3's MT10 (V2 reward, reward_function_version="v2",
goal observable), the ten tasks in MT10 order, `--episodes` episodes each of 150 steps (PaCo's
limit), success = success at any step (as our eval). Episode e of a task uses task variation e of
the 50 that metaworld.MT10(seed) made for it.
Usage: python interop_metaworld.py --ckpt FILE [--episodes 10] [--seed 0] [--json OUT]
       [--compare NAME=EVAL.json ...]   # our `eval` JSONs of the same checkpoint, for the table
"""
import argparse
import importlib.metadata as md
import json
import os
import subprocess
import sys

import numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--ckpt", required=True)
ap.add_argument("--episodes", type=int, default=10)
ap.add_argument("--steps", type=int, default=150)
ap.add_argument("--seed", type=int, default=0, help="seed of metaworld.MT10")
ap.add_argument("--binary", default=os.path.join(os.path.dirname(__file__), "..", "..", "paco_mt10"))
ap.add_argument("--json", default="")
ap.add_argument("--compare", nargs="*", default=[], help="NAME=FILE: our eval JSON of the checkpoint")
args = ap.parse_args()
if not os.path.isfile(args.ckpt):
    sys.exit(f"interop_metaworld.py: no checkpoint at {args.ckpt}")
if args.episodes < 1 or not 1 <= args.steps <= 500:
    sys.exit("interop_metaworld.py: --episodes >= 1 and --steps in [1, 500]")

import metaworld  # noqa: E402

# our MT10 order (the checkpoint's task indices) in Meta-World 3's names
MT10 = ["reach", "push", "pick-place", "door-open", "drawer-open", "drawer-close",
        "button-press-topdown", "peg-insert-side", "window-open", "window-close"]

server = subprocess.Popen([args.binary, "act-server", "--ckpt", args.ckpt],
                          stdin=subprocess.PIPE, stdout=subprocess.PIPE)


def actions(obs):  # obs (10, 39) of tasks 0..9 -> (10, 4)
    n = obs.shape[0]
    server.stdin.write(np.int32(n).tobytes() + np.arange(n, dtype=np.int32).tobytes()
                       + obs.astype(np.float32).tobytes())
    server.stdin.flush()
    raw = server.stdout.read(n * 4 * 4)
    if len(raw) != n * 16:
        sys.exit(f"interop_metaworld.py: act-server ended (exit {server.poll()})")
    return np.frombuffer(raw, dtype=np.float32).reshape(n, 4)


# the ten envs, one per task, stepped in lockstep
mt10 = metaworld.MT10(seed=args.seed)
envs, variations = [], []
for name in MT10:
    envs.append(mt10.train_classes[name + "-v3"](reward_function_version="v2"))
    variations.append([t for t in mt10.train_tasks if t.env_name == name + "-v3"])
successes = np.zeros((len(MT10), args.episodes), dtype=bool)
returns = np.zeros((len(MT10), args.episodes))
for e in range(args.episodes):
    obs = []
    for i, env in enumerate(envs):
        env.set_task(variations[i][e % len(variations[i])])
        obs.append(env.reset()[0])
    obs = np.stack(obs)
    for _ in range(args.steps):
        act = actions(obs)
        nxt = []
        for i, env in enumerate(envs):
            o, r, _, _, info = env.step(act[i].astype(np.float64))
            successes[i, e] |= bool(info["success"])
            returns[i, e] += r
            nxt.append(o)
        obs = np.stack(nxt)
server.stdin.close()
server.wait()

rates = successes.mean(axis=1)
out = {"metaworld": md.version("metaworld"), "mujoco": md.version("mujoco"),
       "checkpoint": os.path.abspath(args.ckpt), "episodes_per_task": args.episodes,
       "episode_length": args.steps, "reward_function_version": "v2", "deterministic": True,
       "success_mean": float(rates.mean()),
       "tasks": {n: {"success": float(rates[i]), "return": float(returns[i].mean())}
                 for i, n in enumerate(MT10)}}
if args.json:
    with open(args.json, "w") as f:
        json.dump(out, f, indent=2)
        f.write("\n")

# the table: Meta-World 3 beside our eval JSONs of the same checkpoint
cols = [("Meta-World " + out["metaworld"], out)]
for c in args.compare:
    name, _, path = c.partition("=")
    with open(path) as f:
        cols.append((name, json.load(f)))
print("| task | " + " | ".join(n for n, _ in cols) + " |")
print("|---|" + "---:|" * len(cols))
for n in MT10:
    print(f"| {n} | " + " | ".join(f"{100 * j['tasks'][n]['success']:.0f} %" for _, j in cols) + " |")
print("| **mean** | " + " | ".join(f"**{100 * j['success_mean']:.1f} %**" for _, j in cols) + " |")
