#!/usr/bin/env bash
# Installs every Debian package that the build, the tests and the benchmarks use (Debian 12).
set -euo pipefail
pkgs=(build-essential cmake git clang-format libmujoco-dev libeigen3-dev libopenblas-dev
      libcxxopts-dev
      doctest-dev nlohmann-json3-dev python3 python3-numpy
      # rendering (optional for the build): headless EGL with Mesa's software renderer,
      # zlib for PNG frames, ffmpeg for MP4 / GIF
      libegl-dev libegl-mesa0 libgl1-mesa-dri zlib1g-dev ffmpeg
      # the sweep's Slurm launcher: its test starts a single-node Slurm of its own (own
      # munge socket, configuration and ports, whatever services the packages start); ss
      # (iproute2) finds its free ports: without it the test would skip
      slurm-wlm munge iproute2)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
echo "install_deps: all packages present"
