#!/usr/bin/python3
"""Load an actor written by `paco_mt10 export` (safetensors) with numpy alone and act with it.

    from load_actor import Actor
    actor = Actor("actor.safetensors")
    a = actor.act(obs, "reach")          # obs (39,) or (n, 39) -> deterministic action(s) in [-1, 1]

As a program it checks the loader against the actions the C++ program took:

    /usr/bin/python3 run/load_actor.py actor.safetensors --check recorded.csv [--tol 1e-5]

prints the largest difference and exits 1 when it exceeds the tolerance.
"""
import argparse
import csv
import json
import struct
import sys

import numpy as np


def read_safetensors(path):
    """(tensors as float32 arrays by name, metadata dict) of a safetensors file."""
    with open(path, "rb") as f:
        raw = f.read()
    (n,) = struct.unpack("<Q", raw[:8])
    header = json.loads(raw[8:8 + n].decode("utf-8"))
    meta = header.pop("__metadata__", {})
    data = raw[8 + n:]
    tensors = {}
    for name, t in header.items():
        if t["dtype"] != "F32":
            raise ValueError(f"{path}: tensor {name} is {t['dtype']}, expected F32")
        b, e = t["data_offsets"]
        tensors[name] = np.frombuffer(data[b:e], dtype="<f4").reshape(t["shape"])
    return tensors, meta


class Actor:
    """The deterministic policy of an exported actor: tanh of the mean head."""

    def __init__(self, path):
        self.tensors, meta = read_safetensors(path)
        self.info = json.loads(meta["paco"])
        self.tasks = list(self.info["tasks"])
        self.layers = self.info["layers"]

    def act(self, obs, task):
        """Deterministic action(s) for obs (obs_dim,) or (n, obs_dim) of one task (name or index)."""
        t = self.tasks.index(task) if isinstance(task, str) else int(task)
        x = np.atleast_2d(np.asarray(obs, dtype=np.float32))
        if self.info["append_task_id"]:
            onehot = np.zeros((x.shape[0], len(self.tasks)), dtype=np.float32)
            onehot[:, t] = 1
            x = np.concatenate([x, onehot], axis=1)
        for layer in self.layers:
            l = layer["index"]
            w = self.tensors[f"actor.layer{l}.weight"][t]
            b = self.tensors[f"actor.layer{l}.bias"][t]
            x = x @ w + b
            if layer["activation"] == "relu":
                x = np.maximum(x, 0)
        a = np.tanh(x[:, : self.info["act_dim"]])
        return a[0] if np.ndim(obs) == 1 else a


def check(actor, csv_path):
    """Largest |our action - recorded action| over the rows of a --record CSV."""
    worst = 0.0
    rows = 0
    with open(csv_path) as f:
        reader = csv.reader(f)
        head = next(reader)
        n_obs = sum(1 for h in head if h.startswith("obs"))
        for row in reader:
            obs = np.array(row[1:1 + n_obs], dtype=np.float32)
            want = np.array(row[1 + n_obs:], dtype=np.float64)
            got = actor.act(obs, row[0]).astype(np.float64)
            worst = max(worst, float(np.max(np.abs(got - want))))
            rows += 1
    return worst, rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("actor")
    p.add_argument("--check", required=True, help="CSV written by paco_mt10 export --record")
    p.add_argument("--tol", type=float, default=1e-5)
    a = p.parse_args()
    try:
        actor = Actor(a.actor)
        worst, rows = check(actor, a.check)
    except (OSError, ValueError, KeyError) as e:
        print(f"load_actor: error: {e}", file=sys.stderr)
        return 2
    print(f"load_actor: {rows} rows, largest action difference {worst:.3g} (tolerance {a.tol:g})")
    return 0 if worst <= a.tol else 1


if __name__ == "__main__":
    sys.exit(main())
