"""Records Meta-World 3.x MT10 or MT50 episodes driven by its own scripted policies, for the cross-check.

Run with the peers' venv (run/peers/setup.sh); run/peers/crosscheck_metaworld.sh calls it. For each
task of the benchmark, N episodes on the tasks of metaworld.MT10(seed) or metaworld.MT50(seed)
(--tasks: metaworld.MT1(name, seed) per named task instead; V2 reward,
reward_function_version="v2"), one JSON line per episode:
  {"task": "reach-v3", "episode": i, "rand_vec": [...], "state": {attr: value} (what the reset
   stored: _target_pos, obj_init_pos, init_tcp, ...), "body_pos": {body: [x, y, z]} (bodies the reset
   moved in the model), "steps": [{"qpos", "qvel", "mocap_pos", "mocap_quat", "action" (null at
   the reset), "obs", "reward", "success", "obj_to_target"}, ...]}; the reset's entry also has
   "obs_forward": the observation an mj_forward after the reset would give (v3 observes the reset
   without one, so its first observation can show positions from before the reset's last moves).
The first line is a header: {"metaworld": VERSION, "mujoco": VERSION, "assets": DIR}.
Usage: python metaworld_record.py --episodes N --out FILE [--max-steps 500] [--seed 0]
           [--benchmark MT10|MT50] [--tasks reach-v3,...]
       python metaworld_record.py --print-assets        # the packaged assets folder
"""
import argparse
import copy
import importlib.metadata as md
import json
import os
import sys

import numpy as np

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--episodes", type=int, default=1)
ap.add_argument("--max-steps", type=int, default=500, help="steps per episode (<= 500)")
ap.add_argument("--seed", type=int, default=0, help="seed of the benchmark")
ap.add_argument("--benchmark", default="MT10", help="MT10 or MT50 (the tasks --tasks may name)")
ap.add_argument("--tasks", default="", help="comma-separated v3 task names (default: all of the benchmark)")
ap.add_argument("--out", default="")
ap.add_argument("--print-assets", action="store_true")
args = ap.parse_args()

import metaworld  # noqa: E402
import mujoco  # noqa: E402
from metaworld.policies import ENV_POLICY_MAP  # noqa: E402

ASSETS = os.path.join(os.path.dirname(metaworld.__file__), "assets")
if args.print_assets:
    print(ASSETS)
    sys.exit(0)
if args.episodes < 1 or not 1 <= args.max_steps <= 500 or not args.out:
    sys.exit("metaworld_record.py: needs --episodes >= 1, --max-steps in [1, 500] and --out FILE")
if args.benchmark not in ("MT10", "MT50"):
    sys.exit(f"metaworld_record.py: --benchmark is MT10 or MT50, not '{args.benchmark}'")

# attributes a task's reset may store (those a task has are recorded)
# (_target_to_obj_init: bin-picking's, None until its first step)
STATE_ATTRS = ["_target_pos", "obj_init_pos", "init_tcp", "init_left_pad", "init_right_pad",
               "peg_head_pos_init", "window_handle_pos_init", "_obj_to_target_init", "maxDist",
               "_handle_init_pos", "_lever_pos_init", "dial_push_position", "stick_init_pos",
               "_target_to_obj_init"]


def as_list(x):
    return [float(v) for v in np.asarray(x, dtype=np.float64).ravel()]


def snapshot(env):
    d = env.data
    return {"qpos": as_list(d.qpos), "qvel": as_list(d.qvel), "mocap_pos": as_list(d.mocap_pos[0]),
            "mocap_quat": as_list(d.mocap_quat[0])}


def forward_frame(env):
    # the current frame (18,) as an mj_forward would show it, on a copy of the data (the episode
    # itself goes on from the data as v3 left it)
    live = env.data
    env.data = copy.copy(live)
    try:
        mujoco.mj_forward(env.model, env.data)
        return np.asarray(env._get_curr_obs_combined_no_goal(), dtype=np.float64)
    finally:
        env.data = live


def moved_bodies(env, default_model):
    # bodies whose model position the reset changed (drawer, box, window, door, ...)
    out = {}
    for b in range(env.model.nbody):
        if not np.array_equal(env.model.body_pos[b], default_model.body_pos[b]):
            out[mujoco.mj_id2name(env.model, mujoco.mjtObj.mjOBJ_BODY, b)] = as_list(env.model.body_pos[b])
    return out


# the benchmark: MT10 or MT50 for all its tasks; MT1 per task for a subset (cheaper: it samples
# the 50 variations of the named tasks only)
from metaworld import env_dict  # noqa: E402
NAMES = list((env_dict.MT10_V3 if args.benchmark == "MT10" else env_dict.MT50_V3).keys())
wanted = [s for s in args.tasks.split(",") if s]
unknown = [w for w in wanted if w not in NAMES]
if unknown:
    sys.exit(f"metaworld_record.py: not an {args.benchmark} task: {unknown[0]}")
benchmarks = {}
if not wanted:
    bench_all = (metaworld.MT10 if args.benchmark == "MT10" else metaworld.MT50)(seed=args.seed)
    wanted = list(bench_all.train_classes.keys())
    benchmarks = {name: bench_all for name in wanted}
else:
    benchmarks = {name: metaworld.MT1(name, seed=args.seed) for name in wanted}
with open(args.out, "w") as f:
    f.write(json.dumps({"metaworld": md.version("metaworld"), "mujoco": md.version("mujoco"),
                        "assets": ASSETS, "seed": args.seed, "benchmark": args.benchmark}) + "\n")
    for name in wanted:
        bench = benchmarks[name]
        env = bench.train_classes[name](reward_function_version="v2")
        tasks = [t for t in bench.train_tasks if t.env_name == name]
        policy = ENV_POLICY_MAP[name]()
        default_model = mujoco.MjModel.from_xml_path(env.model_name)
        for ep in range(args.episodes):
            env.set_task(tasks[ep % len(tasks)])
            obs, _ = env.reset()
            state = {a: as_list(getattr(env, a)) for a in STATE_ATTRS
                     if getattr(env, a, None) is not None}
            rec = {"task": name, "episode": ep, "rand_vec": as_list(env._last_rand_vec),
                   "state": state, "body_pos": moved_bodies(env, default_model), "steps": []}
            first = snapshot(env)
            fresh = forward_frame(env)
            first.update(action=None, obs=as_list(obs), reward=0.0, success=False, obj_to_target=0.0,
                         obs_forward=as_list(np.hstack((fresh, fresh, obs[36:39]))))
            rec["steps"].append(first)
            for _ in range(args.max_steps):
                act = np.asarray(policy.get_action(obs), dtype=np.float64)
                obs, reward, _, truncated, info = env.step(act)
                s = snapshot(env)
                s.update(action=as_list(act), obs=as_list(obs), reward=float(reward),
                         success=bool(info["success"]), obj_to_target=float(info["obj_to_target"]))
                rec["steps"].append(s)
                if truncated:
                    break
            f.write(json.dumps(rec) + "\n")
        print(f"metaworld_record.py: {name}: {args.episodes} episodes", file=sys.stderr)
