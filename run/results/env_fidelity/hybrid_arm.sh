#!/usr/bin/env bash
# The align check with the arm taken out of the comparison: our scenes (table, objects, physics)
# with the genuine Sawyer arm and gripper of a Meta-World V2 install in place of our stand-in hand,
# replayed against the genuine scenes. Nothing of Meta-World is copied into the project: the
# hybrid is composed in a scratch clone at run time, by MJCF includes of the user's own files.
#
#   bash run/results/env_fidelity/hybrid_arm.sh [ASSETS_DIR] [EPISODES] [OUT_JSON] [BENCHMARK]
#
# ASSETS_DIR: a Meta-World V2 assets folder (sawyer_xyz/, objects/assets/xyz_base*.xml, meshes);
# default ../shared/metaworld_v2_assets. BENCHMARK: the tasks (scripted's --benchmark; default
# mt50, all fifty). Builds the binary in the scratch clone (~3 min, 2 cores).
set -euo pipefail
repo=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
assets=$(realpath "${1:-$repo/../shared/metaworld_v2_assets}")
episodes=${2:-50}
out=$(realpath -m "${3:-hybrid_align.json}")
benchmark=${4:-mt50}
[ -f "$assets/objects/assets/xyz_base.xml" ] || { echo "hybrid_arm: no $assets/objects/assets/xyz_base.xml" >&2; exit 1; }

# a scratch clone of this commit (its scenes are the ones compared) with its own build
scratch=$(mktemp -d /tmp/paco_hybrid.XXXXXX)
git clone -q "$repo" "$scratch/repo"
git -C "$scratch/repo" checkout -q "$(git -C "$repo" rev-parse HEAD)"
cd "$scratch/repo"

# the genuine arm by include: models/gen -> the user's objects/assets (MJCF includes resolve
# relative to the scene's folder); its meshes are "../objects/meshes/..." from models/
ln -s "$assets/objects/assets" models/gen
ln -s "$assets/objects" objects
sed -i 's#</mujoco>#  <include file="gen/xyz_base_dependencies.xml"/>\n</mujoco>#' models/common/physics.xml
printf '<mujoco>\n  <include file="gen/xyz_base.xml"/>\n</mujoco>\n' > models/common/gripper.xml
cat > models/common/gripper_control.xml <<'XML'
<mujoco>
  <actuator>
    <position name="r_close_act" joint="r_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
    <position name="l_close_act" joint="l_close" kp="400" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
  <equality>
    <weld name="mocap_weld" body1="mocap" body2="hand" solref="0.02 1"/>
  </equality>
</mujoco>
XML

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release > build.log
cmake --build build -j "$(nproc)" --target paco_mt10 >> build.log
./build/paco_mt10 scripted --align --benchmark "$benchmark" --episodes "$episodes" --threads "$(nproc)" \
  --assets "$assets" --json "$out"
rm -rf "$scratch"
