#!/usr/bin/env bash
# Builds adaptarm (installing missing Debian packages) and runs the main job: the paper's
# scenarios for every controller as multi-process DDS runs, written to results/.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
exec "${BUILD_DIR:-build}/cli/adaptarm" demo --output results "$@"
