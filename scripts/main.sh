#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds the release preset, then runs the quick
# benchmark suite (`posebench bench --suite quick`: generates or reuses its datasets, trains or
# reuses its models, predicts, scores) into out/quick/ (git-ignored: the checkout stays clean) and
# prints where the leaderboard is. Extra arguments are passed to posebench bench, e.g.
# scripts/main.sh --out /tmp/quick. The committed reference results/quick/ is refreshed only by
# scripts/refresh-results.sh quick.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset release >&2
cmake --build --preset release >&2
exec build/release/bin/posebench bench --suite quick "$@"
