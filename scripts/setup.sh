#!/usr/bin/env bash
# Installs every Debian package motron-sim needs, then configures and builds it.
# Usage: scripts/setup.sh [BUILD_DIR] [extra cmake args...]   (default BUILD_DIR: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${1:-build}"
shift || true

PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev            # forecasting core
  libmujoco-dev libqhull-dev  # simulation (MuJoCo's CMake config needs qhull's include dir)
  libassimp-dev            # BVH import
  libtinyxml2-dev          # MJCF generation
  zlib1g-dev               # gzip-compressed mocap
  libyaml-cpp-dev          # configuration files
  libcli11-dev             # command line
  libosmesa6-dev liblodepng-dev ffmpeg  # off-screen rendering, PNG and video
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  gnuplot-nox              # study report plots (motron-sim report)
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python module motron_sim
  libzip-dev               # .npz output (augment --format npz, convert OUT.npz); its tests load them with python3-numpy
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build "$BUILD_DIR" -j"$(nproc)"
