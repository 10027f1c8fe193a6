#!/usr/bin/env bash
# Installs the Debian packages posebench needs, and only those that are missing.
#
# This file holds the project's one list of system dependencies. It is idempotent: when every
# package is present it prints nothing and exits 0. As root it installs the missing ones with
# apt-get; otherwise it prints the exact apt-get line to run and exits 1.
#
# Usage: scripts/install-deps.sh [--list]    (--list prints the package list and exits)
set -euo pipefail

packages=(
  # Build tools.
  cmake ninja-build g++ pkg-config clang-format clang-tidy git
  # Linear algebra, geometry, solvers.
  libeigen3-dev libceres-dev libnanoflann-dev libspectra-dev
  # Rendering: Embree 3 ray casting, OSMesa and EGL/GL rasterisation.
  libembree-dev libosmesa6-dev libegl-dev libgl-dev libopengl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  # Mesh and image I/O, stereo matching.
  libassimp-dev libtinygltf-dev libopenexr-dev libpng-dev libdeflate-dev libopencv-dev
  # Hashes in dataset manifests (SHA-256).
  libssl-dev
  # Configs, CLI, JSON.
  nlohmann-json3-dev libcli11-dev libyaml-cpp-dev
  # Tests and benchmarks.
  libgtest-dev libgmock-dev libbenchmark-dev
  # Forest benchmark: scikit-learn, its second reference (run by Debian's /usr/bin/python3).
  python3-sklearn
  # Leaderboard test: renders results/<suite>/leaderboard.html headless.
  chromium
  # Fuzzing (the fuzz preset): clang with libFuzzer and its sanitizer runtimes.
  clang-14 libclang-rt-14-dev
  # Python module (python/): pybind11 against Debian's own python3, numpy arrays, pytest.
  pybind11-dev python3-dev python3-numpy python3-pytest
  # Data: MakeHuman base mesh, CMU mocap and object models; bunny, cat and horse.
  assimp-testmodels glmark2-data
)

if [[ "${1:-}" == "--list" ]]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null | grep -qx installed; then
    missing+=("$p")
  fi
done
[[ ${#missing[@]} -eq 0 ]] && exit 0

line="apt-get install -y --no-install-recommends ${missing[*]}"
if [[ $(id -u) -ne 0 ]]; then
  echo "posebench: missing Debian packages; run as root:" >&2
  echo "  apt-get update && $line" >&2
  exit 1
fi

echo "posebench: installing ${#missing[@]} missing Debian package(s): ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# shellcheck disable=SC2086
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
