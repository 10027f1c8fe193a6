#!/usr/bin/env bash
# Refreshes the committed reference results of one suite, results/SUITE/ (results.json and the
# leaderboards), from a release build of the checkout: the one deliberate way to change them. The
# index of every suite, results/index.md and results/index.html, is regenerated after it.
# Usage: [POSEBENCH=BINARY] scripts/refresh-results.sh SUITE [extra posebench bench arguments]
# The suite runs into a temporary folder first, so a failed run leaves results/SUITE/ as it was.
# Review the change with `git diff results/SUITE` (and `posebench compare`) before committing it.
set -euo pipefail
cd "$(dirname "$0")/.."
if (($# < 1)); then
  echo "usage: scripts/refresh-results.sh SUITE [posebench bench arguments]" >&2
  exit 2
fi
suite=$1
shift
[ -f "benchmarks/suites/$suite.yaml" ] || {
  echo "refresh-results.sh: error: no suite benchmarks/suites/$suite.yaml" >&2
  exit 2
}
# POSEBENCH=BINARY uses that release binary (e.g. one built in a clean worktree of this commit)
# instead of building build/release here.
posebench=${POSEBENCH:-build/release/bin/posebench}
if [ -z "${POSEBENCH:-}" ]; then
  scripts/install-deps.sh
  cmake --preset release >&2
  cmake --build --preset release >&2
fi
staging=$(mktemp -d "results/.$suite.XXXXXX")
trap 'rm -rf "$staging"' EXIT
"$posebench" bench --suite "$suite" --out "$staging" "$@"
if [ -f "results/$suite/results.json" ]; then
  "$posebench" compare "results/$suite/results.json" "$staging/results.json" || true
fi
rm -rf "results/$suite"
mv "$staging" "results/$suite"
trap - EXIT
"$posebench" bench --index results
echo "refreshed results/$suite/ and the index (review with: git diff --stat results)"
