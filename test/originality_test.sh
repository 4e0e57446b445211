#!/usr/bin/env bash
# Our scenes are our own text: no line of models/ or src/ of 40 characters or more equals a line
# of Meta-World's genuine scene files (whitespace folded). Skipped where the genuine scenes are
# absent. Usage: originality_test.sh REPO_ROOT
set -euo pipefail
root=$1
assets="$root/../shared/metaworld_v2_assets"
if [ ! -d "$assets" ]; then
  echo "SKIP (originality): $assets is absent"
  exit 0
fi
/usr/bin/python3 - "$root" "$assets" <<'PYEOF'
import glob, os, sys
root, assets = sys.argv[1:3]
fold = lambda line: " ".join(line.split())
genuine = {fold(l) for f in glob.glob(assets + "/**/*.xml", recursive=True)
           for l in open(f, errors="ignore") if len(fold(l)) >= 40}
hits = [f"{os.path.relpath(f, root)}:{i}: {fold(l)}"
        for f in glob.glob(root + "/models/**/*.xml", recursive=True)
                 + glob.glob(root + "/src/**/*.*", recursive=True)
        for i, l in enumerate(open(f, errors="ignore"), 1) if fold(l) in genuine]
for h in hits:
    print("originality: the same as a genuine scene's line:", h)
print(f"originality: {len(hits)} line(s) equal to the genuine scenes' ({len(genuine)} compared)")
sys.exit(1 if hits else 0)
PYEOF
