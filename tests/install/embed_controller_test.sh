#!/usr/bin/env bash
# embed_controller_test.sh CMAKE PREFIX REPO CXX [LAUNCHER]: configures, builds and runs
# examples/embed_controller against the installed PREFIX only, in a fresh temporary directory.
set -euo pipefail
cmake=$1 prefix=$2 repo=$3 cxx=$4 launcher=${5:-}
work=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_embed.XXXXXX")
trap 'rm -rf "$work"' EXIT
# No package registry, no build tree: find_package must take the prefix's adaptarmConfig.cmake.
"$cmake" -S "$repo/examples/embed_controller" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF \
  -DCMAKE_CXX_COMPILER="$cxx" ${launcher:+-DCMAKE_CXX_COMPILER_LAUNCHER="$launcher"}
found=$(sed -n 's/^adaptarm_DIR:PATH=//p' "$work/build/CMakeCache.txt")
if [[ $(realpath "$found") != $(realpath "$prefix/lib/cmake/adaptarm") ]]; then
  echo "FAIL: find_package(adaptarm) took $found, not $prefix/lib/cmake/adaptarm"; exit 1
fi
# Headers from the prefix, never from the sources' component folders.
for dir in "$repo"/*/include; do
  if grep -qF -- "$dir" "$work/build/CMakeFiles/embed_controller.dir/flags.make"; then
    echo "FAIL: the example compiles with $dir (the source tree)"; exit 1
  fi
done
"$cmake" --build "$work/build" -j2
out=$(cd "$work" && "$work/build/embed_controller")
echo "$out"
# RBF-SMC tracks 0.5 sin t from a 0.3 rad offset, against T_d and friction, to ~1.5 mrad RMS;
# 1e-2 rad leaves room for retuned gains and still catches a controller that does not track.
python3 - "$out" <<'PY'
import math, re, sys
m = re.search(r"final tracking error \|e\| = (\S+) rad .*RMS over the last 5 s: (\S+) rad", sys.argv[1])
if not m:
    sys.exit("FAIL: no 'final tracking error' line")
final, rms = float(m.group(1)), float(m.group(2))
bound = 1e-2
if not (math.isfinite(final) and math.isfinite(rms) and final < bound and rms < bound):
    sys.exit(f"FAIL: final |e| = {final}, RMS = {rms}: not finite or not below {bound} rad")
print(f"OK: final |e| = {final:.3e} rad, RMS (last 5 s) = {rms:.3e} rad < {bound} rad")
PY
