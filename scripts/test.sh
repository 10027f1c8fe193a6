#!/usr/bin/env bash
# The test suite, exactly as CI runs it (.ci/run): installs missing Debian packages, builds the ci
# preset (warnings as errors, AddressSanitizer + UndefinedBehaviorSanitizer), checks formatting and
# runs every test through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci
cmake --build --preset ci --target format-check
ctest --preset ci
