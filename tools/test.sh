#!/usr/bin/env bash
# Builds adaptarm (installing missing Debian packages) and runs every test suite through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
ctest --test-dir "${BUILD_DIR:-build}" -j2 --timeout 300 --output-on-failure "$@"
