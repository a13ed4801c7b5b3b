#!/usr/bin/env bash
# tools/demo.sh builds only what the demo runs: every target in the build closure of its target
# list (what `make <targets>` would visit, read from a dry run of the build tree's Makefiles)
# comes from the product's folders, none from tests/ or bench/ (gtest suites, benchmarks, the
# clang fuzz tree), and the list still builds the adaptarm executable the demo runs.
#   demo_builds_no_tests.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
source_dir=$1 build_dir=$2
[[ -f $build_dir/Makefile ]] || { echo "SKIP: $build_dir is not a Makefile build tree"; exit 0; }

read -r -a targets < <("$source_dir/tools/demo.sh" --print-targets)
echo "demo targets: ${targets[*]}"
((${#targets[@]})) || { echo "FAIL: tools/demo.sh --print-targets printed no target"; exit 1; }
# -n runs only the recursive $(MAKE) lines; each target in the closure shows as one
# `-f <dir>/CMakeFiles/<target>.dir/build.make` line, whether it is up to date or not. -k: a tree
# not built yet stops the dry run at the first link whose inputs are missing.
plan=$(make -n -k -C "$build_dir" "${targets[@]}" 2>/dev/null || true)
closure=$(grep -o -- '-f [^ ]*CMakeFiles/[^ /]*\.dir/build\.make' <<<"$plan" | sed 's/^-f //; s#/build\.make$##' | sort -u)
count=$(wc -l <<<"$closure")
echo "build closure: $count targets"
bad=$(grep -E '^(tests|bench)/' <<<"$closure" || true)
if [[ -n $bad ]]; then
  echo "FAIL: the demo's targets build tests or benchmarks:"
  sed 's/^/  /' <<<"$bad"
  exit 1
fi
grep -qx 'cli/CMakeFiles/adaptarm.dir' <<<"$closure" ||
  { echo "FAIL: the demo's targets do not build cli/adaptarm"; exit 1; }
echo "PASS: ${targets[*]} build $count targets, none under tests/ or bench/"
