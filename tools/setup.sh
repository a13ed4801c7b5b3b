#!/usr/bin/env bash
# Installs the Debian 12 packages adaptarm builds and tests with (only those missing), then
# configures and builds into ${BUILD_DIR:-build}. Idempotent; used by tools/demo.sh and tools/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake pkg-config git file
  libeigen3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev
  liborocos-kdl-dev liburdfdom-dev
  libfastrtps-dev fastddsgen fastdds-tools libssl-dev default-jre-headless
  cyclonedds-dev cyclonedds-tools
  libzstd-dev liblz4-dev
  libwebsocketpp-dev libasio-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox nodejs npm iproute2 openssl docker-compose python3-yaml clang libclang-rt-14-dev
  rt-tests nftables  # cyclictest for bench/realtime; nft for the lossy-link tests (tests/netns)
)

missing=()
for p in "${PACKAGES[@]}"; do
  # nodejs/npm may come from another repository (nodesource ships npm inside nodejs).
  if [[ $p == npm ]] && command -v npm >/dev/null; then continue; fi
  if [[ $p == nodejs ]] && command -v node >/dev/null; then continue; fi
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} ${CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD_DIR" -j"${JOBS:-$(nproc)}"
