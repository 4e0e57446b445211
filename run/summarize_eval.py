#!/usr/bin/python3
"""Turn runs' eval.csv files into per-task and mean success tables and an SVG plot.

Usage: /usr/bin/python3 run/summarize_eval.py runs/*/eval.csv [--out DIR] [--until ENV_STEPS]
                                             [--label FILE=PRESET,SEED ...]
Runs are grouped by preset (the name in the run's config.json; genuine-scene and bf16 runs apart); seeds of a preset are averaged
(mean and standard deviation over seeds) at each evaluation step they share. Writes DIR/summary.md,
DIR/summary.json, DIR/success.svg (mean success) and DIR/success_tasks.svg (a panel per task);
for each run whose eval.jsonl carries the learned task
vectors (PaCo), also DIR/w_<run>.svg: the cosine similarity of the tasks' w at the last evaluation,
with the w table in summary.md; from the train.csv beside each eval.csv, a table of loss maskout
and w-reset events, env faults and the largest per-task loss J. Standard library only.

A run's files are found beside its eval CSV under the same suffix: eval_s3.csv reads
config_s3.json, train_s3.csv, events_s3.jsonl and eval_s3.jsonl (the names of results committed
from several runs into one folder); eval.csv reads config.json and so on. An eval CSV committed
without its config is grouped by --label FILE=PRESET,SEED (e.g. paco/paper,1), which also
overrides a config's preset and seed.
"""
import argparse
import csv
import json
import math
import os
import sys


# --until: rows, records and events after this env step are ignored (None: all)
UNTIL = None


def within(env_steps):
    return UNTIL is None or int(float(env_steps)) <= UNTIL


# --label: eval CSV path (as given) -> (preset, seed)
LABELS = {}


def sibling(eval_path, base, ext):
    """the file of the same run beside an eval CSV: eval<sfx>.csv -> <base><sfx><ext>"""
    name = os.path.basename(eval_path)
    stem = name[:-len(".csv")] if name.endswith(".csv") else name
    sfx = stem[len("eval"):] if stem.startswith("eval") else ""
    return os.path.join(os.path.dirname(eval_path), base + sfx + ext)


def load_run(path):
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if within(r["env_steps"])]
    cfg_path = sibling(path, "config", ".json")
    preset, seed, cfg = "?", "?", {}
    if os.path.exists(cfg_path):
        with open(cfg_path) as f:
            cfg = json.load(f)
        preset = "%s/%s" % (cfg.get("preset", "?"), cfg.get("profile", "?"))
        # runs on the genuine Meta-World scenes form their own group
        if cfg.get("assets"):
            preset += "/genuine"
        # runs with the opt-in bf16 GEMMs form their own group too
        if cfg.get("sac.precision", "fp32") != "fp32":
            preset += "/" + cfg["sac.precision"]
        seed = cfg.get("seed", "?")
    if path in LABELS:
        preset, seed = LABELS[path]
    tasks = [k[len("success_"):] for k in (rows[0].keys() if rows else [])
             if k.startswith("success_") and k != "success_mean"]
    return {"path": path, "preset": preset, "seed": seed, "rows": rows, "tasks": tasks,
            "maskout": cfg.get("sac.maskout"), "eps": cfg.get("sac.loss_threshold")}


def run_name(path):
    """the run folder's name of an eval.csv path"""
    return os.path.basename(os.path.dirname(os.path.abspath(path)))


def train_stability(eval_path):
    """Maskout/reset totals, env faults and the largest per-task loss J (a log window's mean) from
    the train.csv beside an eval.csv; None when there is no train.csv with rows."""
    path = sibling(eval_path, "train", ".csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if within(r["env_steps"])]
    if not rows:
        return None
    last = rows[-1]
    worst = None  # (J, task, env steps)
    for r in rows:
        for k, v in r.items():
            if not k.startswith("loss_") or v in ("", None):
                continue
            x = float(v)
            if math.isfinite(x) and (worst is None or x > worst[0]):
                worst = (x, k[len("loss_"):], int(float(r["env_steps"])))
    get = lambda k: int(float(last[k])) if last.get(k) not in ("", None) else 0
    # the events.jsonl beside it (runs from before that log have none): J > eps per task
    events = None
    ev_path = sibling(eval_path, "events", ".jsonl")
    if os.path.exists(ev_path):
        events = {}
        with open(ev_path) as f:
            for line in f:
                if not line.strip():
                    continue
                e = json.loads(line)
                if not within(e["env_steps"]):
                    continue
                c = events.setdefault(e["task"], {"events": 0, "masked": 0, "reset": 0,
                                                  "first_env_steps": e["env_steps"]})
                if "summed_updates" in e:
                    # a log window's events past events_per_window, summed into one line
                    c["events"] += e["summed_updates"]
                    c["masked"] += e.get("masked_updates", 0)
                    c["reset"] += e.get("reset_updates", 0)
                else:
                    c["events"] += 1
                    c["masked"] += bool(e.get("masked"))
                    c["reset"] += bool(e.get("reset"))
    return {"env_steps": int(float(last["env_steps"])),
            "events_by_task": events,
            "masked_task_updates": get("total_masked"), "resets": get("total_resets"),
            "env_faults": get("env_faults"),
            "max_window_J": worst[0] if worst else None,
            "max_window_J_task": worst[1] if worst else None,
            "max_window_J_env_steps": worst[2] if worst else None}


def mean_std(xs):
    if not xs:
        return float("nan"), float("nan")
    m = sum(xs) / len(xs)
    v = sum((x - m) ** 2 for x in xs) / len(xs)
    return m, math.sqrt(v)


COLORS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"]


def svg_panel(out, groups, series, x0, y0, w, h, title, xmax, font=12):
    """one plot of success vs env steps into out at (x0, y0), size w x h (axes inside): a line per
    preset from groups[preset][series] (mean, std lists), band = +- std over seeds"""
    ml, mb, mt, mr = 4 * font, 3 * font, 2 * font if title else font, font
    X = lambda st: x0 + ml + (w - ml - mr) * st / xmax
    Y = lambda v: y0 + mt + (h - mt - mb) * (1 - v)
    if title:
        out.append('<text x="%.1f" y="%.1f" text-anchor="middle" font-weight="bold">%s</text>' %
                   (x0 + (ml + w - mr) / 2, y0 + font * 1.2, title))
    for i in range(6):
        v = i / 5
        out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#ddd"/>' %
                   (X(0), Y(v), X(xmax), Y(v)))
        out.append('<text x="%.1f" y="%.1f" text-anchor="end">%d%%</text>' %
                   (X(0) - 4, Y(v) + font / 3, 100 * v))
    for i in range(5):
        st = xmax * i / 4
        out.append('<text x="%.1f" y="%.1f" text-anchor="middle">%.2gM</text>' %
                   (X(st), Y(0) + font * 1.3, st / 1e6))
    for ci, (name, g) in enumerate(sorted(groups.items())):
        c = COLORS[ci % len(COLORS)]
        mean, std = g[series]
        pts = list(zip(g["steps"], mean, std))
        if not pts:
            continue
        band = [(X(st), Y(min(1, m + sd))) for st, m, sd in pts] + \
               [(X(st), Y(max(0, m - sd))) for st, m, sd in reversed(pts)]
        out.append('<polygon points="%s" fill="%s" fill-opacity="0.15"/>' %
                   (" ".join("%.1f,%.1f" % q for q in band), c))
        out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="2"/>' %
                   (" ".join("%.1f,%.1f" % (X(st), Y(m)) for st, m, _ in pts), c))


def svg_legend(out, groups, x, y, font=12):
    for ci, (name, g) in enumerate(sorted(groups.items())):
        out.append('<text x="%d" y="%d" fill="%s">%s (%d seeds)</text>' %
                   (x, y + int(1.4 * font) * ci, COLORS[ci % len(COLORS)], name, g["seeds"]))


def svg_write(out, w, h, path, font=12):
    head = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
            'font-family="sans-serif" font-size="%d">' % (w, h, font),
            '<rect width="100%" height="100%" fill="white"/>']
    with open(path, "w") as f:
        f.write("\n".join(head + out + ["</svg>"]) + "\n")


def svg_plot(groups, path):
    """mean success vs env steps, one line per preset (band = +- std over seeds)"""
    w, h, legend = 640, 400, 200
    xmax = max([st for g in groups.values() for st in g["steps"]] + [1])
    out = []
    svg_panel(out, groups, "mean_std", 0, 0, w - legend, h - 15, "", xmax)
    out.append('<text x="%d" y="%d" text-anchor="middle">env steps</text>' %
               ((w - legend) // 2 + 24, h - 5))
    svg_legend(out, groups, w - legend + 8, 36)
    svg_write(out, w, h, path)


def svg_tasks(groups, tasks, path):
    """per-task success vs env steps: one panel per task (5 per row), a line per preset"""
    cols, pw, ph, legend = 5, 260, 200, 40
    rows = (len(tasks) + cols - 1) // cols
    xmax = max([st for g in groups.values() for st in g["steps"]] + [1])
    out = []
    for i, t in enumerate(tasks):
        svg_panel(out, groups, "task:" + t, (i % cols) * pw, (i // cols) * ph, pw, ph, t, xmax,
                  font=11)
    # the legend in one line below the panels
    x = 10
    for ci, (name, g) in enumerate(sorted(groups.items())):
        label = "%s (%d seeds)" % (name, g["seeds"])
        out.append('<text x="%d" y="%d" fill="%s">%s</text>' %
                   (x, rows * ph + 24, COLORS[ci % len(COLORS)], label))
        x += 8 * len(label) + 24
    svg_write(out, cols * pw, rows * ph + legend, path, font=11)


def last_task_vectors(csv_path):
    """the task_vectors of the last eval.jsonl record that has them, with its env step, or None"""
    path = sibling(csv_path, "eval", ".jsonl")
    found = None
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                try:
                    j = json.loads(line)
                except ValueError:
                    continue  # a torn last line of a running job
                if "task_vectors" in j and within(j["env_steps"]):
                    found = (j["env_steps"], j["task_vectors"])
    return found


def svg_cosine(tv, title, path):
    """heatmap of the tasks' pairwise cosine similarity (blue -1 .. white 0 .. red +1)"""
    names = sorted(tv["cosine"])
    n, cell, ml, mt = len(names), 34, 150, 40
    size_w, size_h = ml + n * cell + 150, mt + n * cell + 130
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
           'font-family="sans-serif" font-size="11">' % (size_w, size_h),
           '<rect width="100%" height="100%" fill="white"/>',
           '<text x="10" y="20" font-size="13">%s</text>' % title]
    for i, a in enumerate(names):
        out.append('<text x="%d" y="%d" text-anchor="end">%s</text>' %
                   (ml - 5, mt + i * cell + cell // 2 + 4, a))
        out.append('<text transform="translate(%d,%d) rotate(60)">%s</text>' %
                   (ml + i * cell + cell // 2, mt + n * cell + 6, a))
        for k, b in enumerate(names):
            c = max(-1.0, min(1.0, tv["cosine"][a][b]))
            r, g, bl = (255, int(255 * (1 - c)), int(255 * (1 - c))) if c >= 0 else \
                       (int(255 * (1 + c)), int(255 * (1 + c)), 255)
            x, y = ml + k * cell, mt + i * cell
            out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="rgb(%d,%d,%d)"/>' %
                       (x, y, cell, cell, r, g, bl))
            out.append('<text x="%d" y="%d" text-anchor="middle" font-size="9">%.2f</text>' %
                       (x + cell // 2, y + cell // 2 + 3, c))
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("csv", nargs="+")
    ap.add_argument("--out", default="runs/summary")
    ap.add_argument("--until", type=int, default=None,
                    help="ignore everything logged after this many env steps (compare runs of "
                         "different lengths at a common step)")
    ap.add_argument("--label", action="append", default=[], metavar="FILE=PRESET,SEED",
                    help="group an eval CSV (as given) under PRESET with SEED, for results "
                         "committed without their config.json; repeatable")
    a = ap.parse_args()
    global UNTIL
    UNTIL = a.until
    for lab in a.label:
        file, eq, val = lab.partition("=")
        preset, comma, seed = val.rpartition(",")
        if not eq or not comma or not file or not preset or not seed:
            sys.exit("summarize_eval: --label %s: expected FILE=PRESET,SEED" % lab)
        if file not in a.csv:
            sys.exit("summarize_eval: --label %s: %s is not among the eval CSVs given" % (lab, file))
        LABELS[file] = (preset, int(seed) if seed.isdigit() else seed)
    runs = [load_run(p) for p in a.csv if os.path.exists(p)]
    runs = [r for r in runs if r["rows"]]
    if not runs:
        sys.exit("summarize_eval: no eval.csv with rows among the arguments")
    os.makedirs(a.out, exist_ok=True)
    groups, summary, md = {}, {"runs": []}, []
    md.append("# Evaluation summary\n")
    md.append("success = success at any step of the episode (deterministic actions)\n")
    for r in runs:
        last = r["rows"][-1]
        r["stability"] = train_stability(r["path"])
        entry = {
            "path": r["path"], "preset": r["preset"], "seed": r["seed"],
            "env_steps": int(float(last["env_steps"])),
            "success_mean": float(last["success_mean"]),
            "tasks": {t: float(last["success_" + t]) for t in r["tasks"]}}
        if r["stability"]:
            entry["stability"] = r["stability"]
        summary["runs"].append(entry)
    # per preset: mean/std over seeds at each step every seed reached
    by = {}
    for r in runs:
        by.setdefault(r["preset"], []).append(r)
    for preset, rs in sorted(by.items()):
        common = None
        for r in rs:
            steps = {int(float(x["env_steps"])) for x in r["rows"]}
            common = steps if common is None else common & steps
        steps = sorted(common or [])
        g = {"steps": steps, "mean": [], "std": [], "seeds": len(rs)}
        for s in steps:
            vals = [float(x["success_mean"]) for r in rs for x in r["rows"] if int(float(x["env_steps"])) == s]
            m, sd = mean_std(vals)
            g["mean"].append(m)
            g["std"].append(sd)
        g["mean_std"] = (g["mean"], g["std"])
        # per task: (mean, std) over seeds at each common step
        for t in rs[0]["tasks"]:
            ms = [mean_std([float(x["success_" + t]) for r in rs for x in r["rows"]
                            if int(float(x["env_steps"])) == s]) for s in steps]
            g["task:" + t] = ([m for m, _ in ms], [sd for _, sd in ms])
        groups[preset] = g
        if not steps:
            continue
        s = steps[-1]
        tasks = rs[0]["tasks"]
        md.append("\n## %s — %d seed(s), at %d env steps\n" % (preset, len(rs), s))
        md.append("| task | success (mean ± std over seeds) |\n|---|---|")
        for t in tasks + ["mean"]:
            key = "success_" + t
            vals = [float(x[key]) for r in rs for x in r["rows"] if int(float(x["env_steps"])) == s]
            m, sd = mean_std(vals)
            md.append("| %s | %.1f ± %.1f %% |" % (t, 100 * m, 100 * sd))
        summary.setdefault("presets", {})[preset] = {
            "env_steps": s, "seeds": len(rs), "success_mean": g["mean"][-1], "success_std": g["std"][-1]}
    # training stability of each run: loss maskout and w-reset events, env faults, largest loss J
    stab = [r for r in runs if r["stability"]]
    if stab:
        md.append("\n## training stability (from each run's train.csv)\n")
        md.append("J = the maskout statistic of a task (its critic term plus its entropy term), here the"
                  " largest mean over one log window; with loss maskout on, an update in which a task's"
                  " J exceeds ε leaves that task out (with w-reset on, its w is also reset)\n")
        md.append("| run | maskout, ε | env steps | masked task-updates | w-resets | env faults |"
                  " largest window J | tasks above ε (events.jsonl: updates, first at) |"
                  "\n|---|---|---|---|---|---|---|---|")
        for r in stab:
            st = r["stability"]
            j = ("%.1f (%s, %d)" % (st["max_window_J"], st["max_window_J_task"],
                                    st["max_window_J_env_steps"])
                 if st["max_window_J"] is not None else "-")
            mask = "?" if r["maskout"] is None else ("on, %g" % r["eps"] if r["maskout"] else "off")
            ev = st.get("events_by_task")
            evs = ("(no events.jsonl)" if ev is None else
                   ", ".join("%s %d (%d)" % (t, c["events"], c["first_env_steps"])
                             for t, c in sorted(ev.items(), key=lambda x: x[1]["first_env_steps"]))
                   or "none")
            md.append("| %s | %s | %d | %d | %d | %d | %s | %s |" % (run_name(r["path"]), mask,
                      st["env_steps"], st["masked_task_updates"], st["resets"], st["env_faults"], j,
                      evs))
    # the learned task vectors of each PaCo run at its last evaluation
    for r in runs:
        found = last_task_vectors(r["path"])
        if not found:
            continue
        step, tv = found
        name = run_name(r["path"])
        md.append("\n## task vectors w of %s at %d env steps (K = %d)\n" % (name, step, tv["K"]))
        md.append("| task | w |\n|---|---|")
        for t in sorted(tv["w"]):
            md.append("| %s | %s |" % (t, " ".join("%+.2f" % x for x in tv["w"][t])))
        svg = os.path.join(a.out, "w_%s.svg" % name)
        svg_cosine(tv, "cosine similarity of the task vectors w: %s, %d env steps" % (name, step), svg)
        md.append("\ncosine similarities: `%s`" % os.path.basename(svg))
    with open(os.path.join(a.out, "summary.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    with open(os.path.join(a.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    svg_plot(groups, os.path.join(a.out, "success.svg"))
    # per-task curves, for the tasks every run has (in the first run's order)
    tasks = [t for t in runs[0]["tasks"] if all(t in r["tasks"] for r in runs)]
    if tasks:
        svg_tasks(groups, tasks, os.path.join(a.out, "success_tasks.svg"))
    print("\n".join(md))
    print("wrote %s/summary.md, summary.json, success.svg, success_tasks.svg" % a.out)


if __name__ == "__main__":
    main()
