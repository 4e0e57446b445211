#!/usr/bin/python3
"""A markdown table of per-task success from `paco_mt10 eval` JSON files.

    /usr/bin/python3 run/eval_table.py runs/A/eval_final.json runs/A/eval_final_genuine.json ...
    /usr/bin/python3 run/eval_table.py --out table.md FILE...

One row per file: its label (the file name, or LABEL=FILE), the scenes it was evaluated on
(`assets`) and trained on, the episodes per task, mean success and success per task.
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
    head = ["run", "evaluated on", "trained on", "episodes/task", "mean"] + TASKS
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * 4 + "---:|" * (1 + len(TASKS))]
    for label, d in rows:
        cells = [label, scenes(d.get("assets")), scenes(d.get("trained_on_assets")),
                 str(d.get("episodes_per_task", "?")), f"{d['success_mean']:.3f}"]
        cells += [f"{d['tasks'][t]['success']:.2f}" if t in d["tasks"] else "-" for t in TASKS]
        lines.append("| " + " | ".join(cells) + " |")
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)


if __name__ == "__main__":
    main()
