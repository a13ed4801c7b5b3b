#!/usr/bin/env bash
# Builds what the demo runs (installing the missing Debian packages it needs) and runs the main
# job: the paper's scenarios for every controller as multi-process DDS runs, written to results/.
#   tools/demo.sh [adaptarm demo options...]    e.g. --series (keep the per-step CSVs)
#   tools/demo.sh --print-targets               the build targets the demo needs, and exit
set -euo pipefail
cd "$(dirname "$0")/.."

# Every process of a demo run is a verb of the one `adaptarm` executable; tests, benchmarks and
# fuzzers are tools/test.sh's (the ctest check demo_builds_no_tests holds this list to that).
DEMO_TARGETS=(adaptarm)
if [[ ${1:-} == --print-targets ]]; then
  echo "${DEMO_TARGETS[*]}"
  exit 0
fi

# Its own tree (build-demo/, CMakePresets.json `demo`): -O2 without debug info, Ninja, no tests;
# tools/test.sh's build/ is RelWithDebInfo with every test.
export BUILD_DIR=${BUILD_DIR:-build-demo}
tools/setup.sh --packages demo --preset demo --targets "${DEMO_TARGETS[*]}"
exec "$BUILD_DIR/cli/adaptarm" demo --output results "$@"
