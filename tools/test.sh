#!/usr/bin/env bash
# Builds adaptarm (installing missing Debian packages), runs every test suite through ctest, then
# checks that the suite did not shrink: every test of tests/required_tests.txt registered and not
# skipped (tools/check_required_tests.py). With ADAPTARM_FULL_SUITE=1 (.ci/run) a missing or
# skipped required test fails the run; otherwise it is listed as a warning (a developer machine
# without docker, root or clang may skip what needs them).
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
BUILD=${BUILD_DIR:-build}
junit="$(cd "$BUILD" && pwd)/ctest_results.xml"
rm -f "$junit"
rc=0
ctest --test-dir "$BUILD" -j2 --timeout 300 --output-on-failure --output-junit "$junit" "$@" || rc=$?
# The figures of the whole-stack tests (their output is kept in the JUnit file when they pass).
[[ -f $junit ]] && tools/print_test_output.py "$junit" deploy_compose_run netns_two_hosts || true
strict=()
[[ ${ADAPTARM_FULL_SUITE:-0} == 1 ]] && strict=(--strict)
check=(tools/check_required_tests.py "$BUILD" tests/required_tests.txt "${strict[@]}")
[[ -f $junit ]] && check+=(--junit "$junit")
"${check[@]}" || rc=1
exit "$rc"
