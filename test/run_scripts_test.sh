#!/usr/bin/env bash
# The result tools on real run folders: tiny runs of PaCo and MT-SAC (two seeds each) through
# `paco_mt10 summarize` and a checkpoint's eval JSON through run/eval_table.py. Checks the files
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

# summarize (the binary) on real run folders: every file, and the means over seeds equal the
# eval.csv rows; a run whose config says sac.precision=bf16 (here a relabelled copy: the CI machine
# may lack AVX-512 BF16) forms a method of its own
cp -r "$tmp/mt-sac-s1" "$tmp/mt-sac-bf16-s1"
"$py" - "$tmp/mt-sac-bf16-s1/config.json" <<'PYEOF'
import json, sys
c = json.load(open(sys.argv[1]))
assert c["sac.precision"] == "fp32", c["sac.precision"]
c["sac.precision"] = "bf16"
json.dump(c, open(sys.argv[1], "w"))
PYEOF
"$bin" summarize "$tmp" --out "$tmp/sum" > "$tmp/sum.log"
for f in summary.md summary.json curves.svg curves_tasks.svg; do
  [ -s "$tmp/sum/$f" ] || { echo "summarize wrote no $f"; cat "$tmp/sum.log"; exit 1; }
done
"$py" - "$tmp" <<'EOF'
import csv, json, statistics, sys
tmp = sys.argv[1]
s = json.load(open(f"{tmp}/sum/summary.json"))
want = {"paco", "mt-sac sac.precision=fp32", "mt-sac sac.precision=bf16"}
assert set(s["methods"]) == want, s["methods"].keys()
assert s["reference"] == "paco", s["reference"]
b = s["methods"]["mt-sac sac.precision=bf16"]
last = float(list(csv.DictReader(open(f"{tmp}/mt-sac-bf16-s1/eval.csv")))[-1]["success_mean"])
assert b["runs"] == 1 and b["finished"] == 1 and abs(b["final_mean"] - last) < 1e-12, b
for method, name in (("paco", "paco"), ("mt-sac sac.precision=fp32", "mt-sac")):
    m = s["methods"][method]
    last = [float(list(csv.DictReader(open(f"{tmp}/{name}-s{k}/eval.csv")))[-1]["success_mean"])
            for k in (1, 2)]
    assert m["runs"] == 2 and m["finished"] == 2 and m["final_env_steps"] == 600, m
    assert abs(m["final_mean"] - sum(last) / 2) < 1e-12, (m["final_mean"], last)
    assert abs(m["final_std"] - statistics.stdev(last)) < 1e-12, (m["final_std"], last)
    assert [p["env_steps"] for p in m["curve"]] == [300, 600], m["curve"]
svg = open(f"{tmp}/sum/curves_tasks.svg").read()
for task in ("reach", "push", "pick-place", "door-open", "drawer-open", "drawer-close",
             "button-press-topdown", "peg-insert-side", "window-open", "window-close"):
    assert f">{task}</text>" in svg, task
print("summarize: ok")
EOF

# results committed as bare eval.csv files in folders named by method and seed (as
# run/results/learning_mt10_1M): the folder name gives the method; --until cuts the curves
mkdir -p "$tmp/committed/paco_s7" "$tmp/committed/mt_sac_s2"
cp "$tmp/paco-s1/eval.csv" "$tmp/committed/paco_s7/eval.csv"
cp "$tmp/mt-sac-s2/eval.csv" "$tmp/committed/mt_sac_s2/eval.csv"
"$bin" summarize "$tmp/committed" --until 300 --reference mt_sac > /dev/null
"$py" - "$tmp" <<'EOF2'
import csv, json, sys
tmp = sys.argv[1]
s = json.load(open(f"{tmp}/committed/summary/summary.json"))
assert set(s["methods"]) == {"paco", "mt_sac"}, s["methods"].keys()
assert s["method_naming"] == "folder name" and s["reference"] == "mt_sac", s
for method, f in (("paco", "paco_s7"), ("mt_sac", "mt_sac_s2")):
    want = float(list(csv.DictReader(open(f"{tmp}/committed/{f}/eval.csv")))[0]["success_mean"])
    m = s["methods"][method]
    assert m["runs"] == 1 and m["final_env_steps"] == 300, (method, m)
    assert abs(m["final_mean"] - want) < 1e-12, (method, m, want)
assert [r["seed"] for r in s["runs"]] == [2, 7], s["runs"]
print("summarize of committed folders, --until: ok")
EOF2
# a source that is no folder, an unknown --reference: one line, non-zero exit
for bad in "$tmp/nope" "$tmp/committed --reference nope"; do
  # shellcheck disable=SC2086
  if "$bin" summarize $bad > "$tmp/bad.log" 2>&1; then
    echo "summarize accepted $bad"
    exit 1
  fi
  if [ "$(wc -l < "$tmp/bad.log")" -ne 1 ] || ! grep -q "^paco_mt10: error: summarize: " "$tmp/bad.log"; then
    echo "summarize $bad: not one error line:"
    cat "$tmp/bad.log"
    exit 1
  fi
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
