#!/usr/bin/env bash
# all_components_test.sh CMAKE PREFIX CXX [LAUNCHER] [BACKENDS...]: find_package(adaptarm) without
# COMPONENTS against PREFIX only, linking every library; the installed transport_all registers
# BACKENDS (those this build has).
set -euo pipefail
cmake=$1 prefix=$2 cxx=$3 launcher=${4:-}
shift 4 || shift $#
work=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_all_components.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$cmake" -S "$(dirname "$0")/all_components" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"} > "$work/configure.log" \
  || { cat "$work/configure.log"; exit 1; }
"$cmake" --build "$work/build" -j2
out=$("$work/build/all_components")
echo "$out"
expected="backends: inmemory${*:+ $*}"
[[ $out == *"$expected" ]] || { echo "FAIL: expected '$expected'"; exit 1; }
