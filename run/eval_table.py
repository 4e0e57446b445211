#!/usr/bin/python3
"""A markdown table of per-task success from `paco_mt10 eval` JSON files.

    /usr/bin/python3 run/eval_table.py runs/A/eval_final.json runs/A/eval_final_genuine.json ...
    /usr/bin/python3 run/eval_table.py --out table.md FILE...

One row per file: its label (the file name, or LABEL=FILE), the scenes it was evaluated on
(`assets`) and trained on, the episodes per task, mean success and success per task (the MT10
tasks in MT10 order; files of other benchmarks: the tasks in their benchmark order, from
`task_order`, those of later files that the first lacks after them).
Standard library only (Debian's /usr/bin/python3).
"""
import argparse
import json
import os
import sys

TASKS = ["reach", "push", "pick-place", "door-open", "drawer-open", "drawer-close",
         "button-press-topdown", "peg-insert-side", "window-open", "window-close"]


def scenes(value):
    # "ours", or an assets folder: the genuine Meta-World scenes; "?" in files of older binaries
    if value is None:
        return "?"
    return "ours" if value in ("", "ours") else "genuine"


def task_order(d):
    # the benchmark's order (task_order, or the task vectors' order), else the names as stored
    if isinstance(d.get("task_order"), list):
        return d["task_order"]
    tv = d.get("task_vectors")
    if isinstance(tv, dict) and isinstance(tv.get("tasks"), list):
        return tv["tasks"]
    return list(d["tasks"])


def columns(rows):
    # MT10's ten in MT10 order when every file has only MT10 tasks, else every file's in order
    names = []
    for _, d in rows:
        names += [t for t in task_order(d) if t not in names]
    return TASKS if all(t in TASKS for t in names) else names


def load(arg):
    label, _, path = arg.rpartition("=") if "=" in arg else ("", "", arg)
    with open(path) as f:
        d = json.load(f)
    if "tasks" not in d or "success_mean" not in d:
        sys.exit(f"{path}: not a paco_mt10 eval JSON (no 'tasks' / 'success_mean')")
    return label or os.path.basename(path), d


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("files", nargs="+", help="eval JSON files (LABEL=FILE to name a row)")
    p.add_argument("--out", help="also write the table here")
    a = p.parse_args()
    rows = [load(f) for f in a.files]
    tasks = columns(rows)
    head = ["run", "evaluated on", "trained on", "episodes/task", "mean"] + tasks
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * 4 + "---:|" * (1 + len(tasks))]
    for label, d in rows:
        cells = [label, scenes(d.get("assets")), scenes(d.get("trained_on_assets")),
                 str(d.get("episodes_per_task", "?")), f"{d['success_mean']:.3f}"]
        cells += [f"{d['tasks'][t]['success']:.2f}" if t in d["tasks"] else "-" for t in tasks]
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
