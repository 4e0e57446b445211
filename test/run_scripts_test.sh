#!/usr/bin/env bash
# The result scripts on real run folders: tiny runs of PaCo and MT-SAC (two seeds each) through
# run/summarize_eval.py and a checkpoint's eval JSON through run/eval_table.py. Checks the files
# they write and that the numbers they print are the runs' own (ctest: run_scripts).
# Usage: run_scripts_test.sh PACO_MT10_BINARY REPO_ROOT
set -euo pipefail
bin=$1
root=$2
py=/usr/bin/python3
tmp=$(mktemp -d /tmp/paco_test_scripts_XXXXXX)
trap 'rm -rf "$tmp"' EXIT

# two presets x two seeds, tiny profile: evaluations at 300 and 600 env steps
for preset in paco mt-sac; do
  for seed in 1 2; do
    "$bin" train --profile tiny --preset "$preset" --seed "$seed" --env-steps 600 \
      --eval-every 300 --warmup-vec-steps 5 --threads 1 --run-dir "$tmp/$preset-s$seed" \
      > "$tmp/train.log" 2>&1 || { cat "$tmp/train.log"; exit 1; }
  done
done

# summarize_eval.py: every file, and the means over seeds equal the eval.csv rows; a run whose
# config says sac.precision=bf16 (here a relabelled copy: the CI machine may lack AVX-512 BF16)
# forms a group of its own
cp -r "$tmp/mt-sac-s1" "$tmp/mt-sac-bf16-s1"
"$py" - "$tmp/mt-sac-bf16-s1/config.json" <<'PYEOF'
import json, sys
c = json.load(open(sys.argv[1]))
assert c["sac.precision"] == "fp32", c["sac.precision"]
c["sac.precision"] = "bf16"
json.dump(c, open(sys.argv[1], "w"))
PYEOF
"$py" "$root/run/summarize_eval.py" "$tmp"/*/eval.csv --out "$tmp/sum" > "$tmp/sum.log"
for f in summary.md summary.json success.svg success_tasks.svg w_paco-s1.svg w_paco-s2.svg; do
  [ -s "$tmp/sum/$f" ] || { echo "summarize_eval.py wrote no $f"; exit 1; }
done
"$py" - "$tmp" <<'EOF'
import csv, json, sys
tmp = sys.argv[1]
s = json.load(open(f"{tmp}/sum/summary.json"))
assert set(s["presets"]) == {"paco/tiny", "mt-sac/tiny", "mt-sac/tiny/bf16"}, s["presets"].keys()
b = s["presets"]["mt-sac/tiny/bf16"]
want = float(list(csv.DictReader(open(f"{tmp}/mt-sac-bf16-s1/eval.csv")))[-1]["success_mean"])
assert b["seeds"] == 1 and abs(b["success_mean"] - want) < 1e-12, b
for preset, name in (("paco/tiny", "paco"), ("mt-sac/tiny", "mt-sac")):
    p = s["presets"][preset]
    last = [list(csv.DictReader(open(f"{tmp}/{name}-s{k}/eval.csv")))[-1] for k in (1, 2)]
    assert p["seeds"] == 2 and p["env_steps"] == 600, p
    want = sum(float(r["success_mean"]) for r in last) / 2
    assert abs(p["success_mean"] - want) < 1e-12, (p["success_mean"], want)
svg = open(f"{tmp}/sum/success_tasks.svg").read()
for task in ("reach", "push", "pick-place", "door-open", "drawer-open", "drawer-close",
             "button-press-topdown", "peg-insert-side", "window-open", "window-close"):
    assert f">{task}</text>" in svg, task
print("summarize_eval.py: ok")
EOF

# results committed from several runs into one folder: eval_s7.csv reads config_s7.json (not the
# folder's config.json), and an eval CSV without a config is grouped by --label
mkdir -p "$tmp/committed"
cp "$tmp/paco-s1/eval.csv" "$tmp/committed/eval_s7.csv"
cp "$tmp/paco-s1/config.json" "$tmp/committed/config_s7.json"
cp "$tmp/mt-sac-s1/config.json" "$tmp/committed/config.json"
cp "$tmp/mt-sac-s2/eval.csv" "$tmp/committed/eval_nocfg.csv"
"$py" "$root/run/summarize_eval.py" "$tmp/committed/eval_s7.csv" "$tmp/committed/eval_nocfg.csv" \
  --label "$tmp/committed/eval_nocfg.csv=mt-sac/labelled,2" --out "$tmp/sum2" > /dev/null
"$py" - "$tmp" <<'EOF2'
import csv, json, sys
tmp = sys.argv[1]
s = json.load(open(f"{tmp}/sum2/summary.json"))
assert set(s["presets"]) == {"paco/tiny", "mt-sac/labelled"}, s["presets"].keys()
for preset, f in (("paco/tiny", "eval_s7.csv"), ("mt-sac/labelled", "eval_nocfg.csv")):
    want = float(list(csv.DictReader(open(f"{tmp}/committed/{f}")))[-1]["success_mean"])
    p = s["presets"][preset]
    assert p["seeds"] == 1 and abs(p["success_mean"] - want) < 1e-12, (preset, p, want)
print("summarize_eval.py --label and suffixed configs: ok")
EOF2
# a --label that names no given file, or has no seed: one line, non-zero exit
for bad in "$tmp/other.csv=paco/x,1" "$tmp/committed/eval_nocfg.csv=paco-no-seed"; do
  if "$py" "$root/run/summarize_eval.py" "$tmp/committed/eval_nocfg.csv" --label "$bad" \
      --out "$tmp/sum3" > "$tmp/bad.log" 2>&1; then
    echo "summarize_eval.py accepted --label $bad"
    exit 1
  fi
  grep -q "^summarize_eval: --label" "$tmp/bad.log"
done

# eval_table.py: one row per file with the file's own mean success
"$bin" eval --run "$tmp/paco-s1" --episodes 2 > /dev/null
"$py" "$root/run/eval_table.py" "run1=$tmp/paco-s1/eval_final.json" --out "$tmp/table.md" \
  > /dev/null
want=$("$py" -c "import json,sys; print('%.3f' % json.load(open(sys.argv[1]))['success_mean'])" \
  "$tmp/paco-s1/eval_final.json")
grep -q "^| run1 | ours | ours | 2 | $want |" "$tmp/table.md" ||
  { echo "eval_table.py: no row 'run1 ... $want' in"; cat "$tmp/table.md"; exit 1; }
# a file that is not an eval JSON: one line, non-zero exit
if "$py" "$root/run/eval_table.py" "$tmp/sum/summary.json" > "$tmp/bad.log" 2>&1; then
  echo "eval_table.py accepted a summary.json"
  exit 1
fi
grep -q "not a paco_mt10 eval JSON" "$tmp/bad.log"
echo "eval_table.py: ok"
