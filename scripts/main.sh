#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds the release preset, then runs
# `posebench info` (until the benchmark suite exists, when this becomes `posebench bench`).
# Extra arguments are passed to posebench info, e.g. scripts/main.sh --json.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >&2
cmake --build --preset release >&2
exec build/release/bin/posebench info "$@"
