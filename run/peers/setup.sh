#!/usr/bin/env bash
# Creates (or completes) the peers' virtual environment in <repo>/.venv-peers with pinned versions:
# PyTorch 2 (update peer), Meta-World 3.1.1 (env peer, cross-check, interop), EnvPool (env peer).
# Idempotent: a package already at its pinned version is left alone. PyPI is used for these peers only;
# the project's own build and tests never need this folder.
# Usage: run/peers/setup.sh [--venv DIR] [--python PY] [--without envpool]
set -euo pipefail

repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
venv="$repo/.venv-peers"
python="${PEERS_PYTHON:-python3.11}"
skip_envpool=0

# pinned versions (the newest each index offered for CPython 3.11 on linux x86_64 when pinned)
TORCH_VERSION=2.16.0
METAWORLD_VERSION=3.1.1
MUJOCO_VERSION=3.3.0           # Meta-World 3.1.1 pins it
GYMNASIUM_VERSION=1.4.0        # Meta-World 3.1.1 asks for >= 1.1
NUMPY_VERSION=2.4.6
ENVPOOL_VERSION=1.2.5          # 1.2.7 is not on the index for cp311; 1.2.5 has MetaWorld v3
ENVPOOL_ASSETS_VERSION=0.3.0   # envpool 1.2.5 requires envpool-assets >=0.3,<0.4

# flags
while [[ $# -gt 0 ]]; do
  case "$1" in
    --venv) venv="$2"; shift 2 ;;
    --python) python="$2"; shift 2 ;;
    --without) [[ "${2:-}" == envpool ]] || { echo "setup.sh: --without takes 'envpool'" >&2; exit 2; }
               skip_envpool=1; shift 2 ;;
    -h|--help) sed -n '2,6p' "$0"; exit 0 ;;
    *) echo "setup.sh: unknown flag '$1' (see --help)" >&2; exit 2 ;;
  esac
done

# the interpreter: CPython 3.11 (the wheels below are pinned for cp311)
command -v "$python" >/dev/null || { echo "setup.sh: '$python' not found on PATH" >&2; exit 1; }
pyver="$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')"
[[ "$pyver" == 3.11 ]] || { echo "setup.sh: need Python 3.11, '$python' is $pyver" >&2; exit 1; }

# the venv itself (kept if it exists)
if [[ ! -x "$venv/bin/python" ]]; then
  "$python" -m venv "$venv" || { echo "setup.sh: python -m venv $venv failed" >&2; exit 1; }
fi
pip=("$venv/bin/python" -m pip --disable-pip-version-check -q)

# install_pinned NAME==VERSION...: one resolver call for the group; skipped when every package of
# the group is already at its version
install_pinned() {
  local spec name version have missing=()
  for spec in "$@"; do
    name="${spec%%==*}" version="${spec##*==}"
    have="$("$venv/bin/python" -c "import importlib.metadata as m; print(m.version('$name'))" \
            2>/dev/null || true)"
    [[ "$have" == "$version" ]] || missing+=("$spec")
  done
  if [[ ${#missing[@]} == 0 ]]; then echo "setup.sh: $* already installed"; return; fi
  local log="$venv/pip-${1%%==*}.log"
  echo "setup.sh: installing $*"
  "${pip[@]}" install "$@" >"$log" 2>&1 || {
    echo "setup.sh: cannot install $* ($(grep -m1 -E 'ERROR' "$log" || tail -n 1 "$log"))" >&2
    exit 1; }
}

# the peers, each pinned (Meta-World pins mujoco and gymnasium itself)
install_pinned "torch==$TORCH_VERSION"
install_pinned "metaworld==$METAWORLD_VERSION" "mujoco==$MUJOCO_VERSION" \
  "gymnasium==$GYMNASIUM_VERSION" "numpy==$NUMPY_VERSION"
if [[ $skip_envpool == 0 ]]; then
  install_pinned "envpool==$ENVPOOL_VERSION" "envpool-assets==$ENVPOOL_ASSETS_VERSION"
fi

# a smoke import of each, so a broken wheel is reported here and not in a benchmark
"$venv/bin/python" - "$skip_envpool" <<'PY' || { echo "setup.sh: import check failed" >&2; exit 1; }
import sys, importlib.metadata as m
import torch, mujoco, gymnasium, metaworld  # noqa: F401
names = ["torch", "metaworld", "mujoco", "gymnasium", "numpy"]
if sys.argv[1] == "0":
    import envpool  # noqa: F401
    names += ["envpool", "envpool-assets"]
print("setup.sh: ready: " + ", ".join(f"{n} {m.version(n)}" for n in names))
PY
