#!/usr/bin/env bash
# The test suite, exactly as CI runs it (.ci/run): installs missing Debian packages, builds the ci
# preset (warnings as errors, AddressSanitizer + UndefinedBehaviorSanitizer), checks formatting,
# runs every test through CTest, then runs the smoke benchmark suite with the ci build's posebench
# and compares it with the committed results/smoke/results.json (exit 1 if a metric changed for
# the worse; see docs/benchmarks.md). The suite's datasets and models go to a fresh cache folder,
# so CI always measures what this commit produces.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
cmake --build --preset ci --target format-check
# Docs: no text about how the work was organised or paths outside the repository, and the result
# tables in docs/*.md equal to what scripts/doc_tables.py writes from the committed JSON.
scripts/check_docs.sh
ctest --preset ci
smoke_dir=$(mktemp -d)
trap 'rm -rf "$smoke_dir"' EXIT
build/ci/bin/posebench --quiet bench --suite smoke --out "$smoke_dir/results" --cache "$smoke_dir/cache"
build/ci/bin/posebench compare results/smoke/results.json "$smoke_dir/results/results.json"

# ---- Fuzzing (docs/fuzzing.md) ---------------------------------------------------------------
# Builds the fuzz preset (clang-14, libFuzzer + ASan + UBSan: only posebench::core and the parser
# sources the targets need) and runs every fuzz target for POSEBENCH_FUZZ_SECONDS (default 5),
# two at a time, from seed corpora made of the Debian data packages and posebench's own writers.
# A crash, leak, UB, hang, huge allocation or non-one-line error fails the suite. 0 skips it.
# POSEBENCH_FUZZ_SKIP="target ..." leaves targets out (none by default: mesh_io_fuzz is back since
# its assimp findings 11-15 are fixed by LoadMesh's pre-checks, docs/fuzzing.md).
fuzz_seconds=${POSEBENCH_FUZZ_SECONDS:-5}
if ((fuzz_seconds > 0)); then
  POSEBENCH_FUZZ_SKIP=${POSEBENCH_FUZZ_SKIP-} scripts/fuzz.sh --all "$fuzz_seconds"
fi
# ---- end of fuzzing ----------------------------------------------------------------------------
