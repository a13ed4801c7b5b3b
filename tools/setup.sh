#!/usr/bin/env bash
# tools/setup.sh [--packages build|demo|all] [--no-build] [--targets "T1 T2 ..."] [--preset NAME]
# Installs the Debian 12 packages adaptarm needs (only those missing), then configures and builds
# into ${BUILD_DIR:-build}. Idempotent; used by tools/demo.sh, tools/test.sh and docker/Dockerfile.
#   --packages build  only what compiling and packaging the product needs (the image's build stage:
#                     the `demo` preset, no tests or benchmarks, through ccache)
#   --packages demo   build + what the demo's tree (CMakePresets.json `demo`: Ninja, no tests or
#                     benchmarks) and its plots need; no GoogleTest, clang, Node, Chromium, docker
#                     (tools/demo.sh)
#   --packages all    that plus the tests', benchmarks', fuzzers' and deployment tests' tools (default)
#   --no-build        install only (the image installs its packages in a layer of their own)
#   --targets         build only these targets (default: everything)
#   --preset          configure with this CMakePresets.json preset (into ${BUILD_DIR}, which
#                     overrides the preset's folder) instead of the default tree
set -euo pipefail
cd "$(dirname "$0")/.."

package_set=all build=1 targets="" preset=""
while (($#)); do
  case $1 in
    --packages) package_set=${2:-}; shift $(($# > 1 ? 2 : 1)) ;;
    --no-build) build=0; shift ;;
    --targets) targets=${2:-}; shift $(($# > 1 ? 2 : 1)) ;;
    --preset) preset=${2:-}; shift $(($# > 1 ? 2 : 1)) ;;
    *) echo "setup.sh: unknown argument '$1' (--packages build|demo|all, --no-build, --targets \"T...\", --preset NAME)" >&2; exit 2 ;;
  esac
done
[[ $package_set == build || $package_set == demo || $package_set == all ]] ||
  { echo "setup.sh: --packages '$package_set': expected build, demo or all" >&2; exit 2; }

BUILD_PACKAGES=(
  build-essential cmake pkg-config file  # file + dpkg-dev (build-essential): cpack's dpkg-shlibdeps
  ninja-build  # the `demo` preset (CMakePresets.json): both cores busy to the end, unlike make's target order
  ccache       # the image's compiler cache (docker/Dockerfile: a BuildKit cache mount)
  libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  liborocos-kdl-dev liburdfdom-dev
  libmujoco-dev libqhull-dev libgl-dev  # the MuJoCo plant; mujocoConfig.cmake needs qhull's and OpenGL's
  libfastrtps-dev fastddsgen libssl-dev default-jre-headless  # fastddsgen runs on Java
  cyclonedds-dev cyclonedds-tools                             # idlc
  libzstd-dev liblz4-dev
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev
)
DEMO_PACKAGES=(
  git          # the version's git describe
  gnuplot-nox  # the demo's plots
)
TEST_PACKAGES=(
  libgtest-dev libgmock-dev libbenchmark-dev  # the default tree's tests and benchmarks
  fastdds-tools
  nodejs npm iproute2 openssl python3-yaml clang libclang-rt-14-dev
  rt-tests nftables               # cyclictest for bench/realtime; nft for the lossy-link tests (tests/netns)
  docker-compose docker.io mmdebstrap  # the compose stack run for real (tests/deploy/compose_run_test.sh)
  chromium                        # the live page's browser test (tests/bridge, npm playwright-core)
)
PACKAGES=("${BUILD_PACKAGES[@]}")
[[ $package_set == demo || $package_set == all ]] && PACKAGES+=("${DEMO_PACKAGES[@]}")
[[ $package_set == all ]] && PACKAGES+=("${TEST_PACKAGES[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  # nodejs/npm may come from another repository (nodesource ships npm inside nodejs).
  if [[ $p == npm ]] && command -v npm >/dev/null; then continue; fi
  if [[ $p == nodejs ]] && command -v node >/dev/null; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
started=$SECONDS
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "setup: packages installed in $((SECONDS - started)) s"
fi

((build)) || exit 0
BUILD_DIR=${BUILD_DIR:-build}
configure_and_build() {
  if [[ -n $preset ]]; then
    # shellcheck disable=SC2086  # CMAKE_ARGS splits on spaces
    cmake --preset "$preset" -B "$BUILD_DIR" ${CMAKE_ARGS:-} >/dev/null
  else
    # shellcheck disable=SC2086
    cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} ${CMAKE_ARGS:-} >/dev/null
  fi
  # shellcheck disable=SC2086  # the target list splits on spaces
  cmake --build "$BUILD_DIR" -j"${JOBS:-$(nproc)}" ${targets:+--target $targets}
}
# CPU time (the compilers' user + sys) beside the wall time: on a shared machine it is the figure
# that does not depend on the load (an idle 2-core machine takes about half of it in wall time).
TIMEFORMAT="setup: configured and built ${targets:-everything} in %R s (CPU %U s user + %S s sys)"
time configure_and_build
