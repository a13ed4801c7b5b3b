#!/usr/bin/env bash
# install_prefix_test.sh CMAKE BUILD_DIR PREFIX: a fresh `cmake --install BUILD_DIR --prefix PREFIX`
# and the layout docs/install.md promises. install_prefix_cleanup removes it.
set -euo pipefail
cmake=$1 build=$2 prefix=$3
rm -rf "$prefix"
"$cmake" --install "$build" --prefix "$prefix" --strip > "$prefix.log"  # stripped: 30 MB, not 500
echo "installed $(grep -c '^-- Installing' "$prefix.log") files into $prefix"
for f in bin/adaptarm bin/adaptarm-plant bin/adaptarm-controller bin/adaptarm-supervisor bin/adaptarm-recorder \
         lib/cmake/adaptarm/adaptarmConfig.cmake lib/cmake/adaptarm/adaptarmConfigVersion.cmake \
         lib/libadaptarm_controller.a include/adaptarm/controller/controller.hpp include/adaptarm/version.hpp \
         share/adaptarm/config/runs/paper_nominal.yaml share/adaptarm/config/robots/two_link_paper.urdf \
         share/doc/adaptarm/README.md share/doc/adaptarm/install.md share/doc/adaptarm/examples/embed_controller/main.cpp; do
  [[ -e $prefix/$f ]] || { echo "FAIL: $prefix/$f not installed"; exit 1; }
done
# The loader's own sources are not configuration.
for f in share/adaptarm/config/CMakeLists.txt share/adaptarm/config/src share/adaptarm/config/include; do
  [[ ! -e $prefix/$f ]] || { echo "FAIL: $prefix/$f should not be installed"; exit 1; }
done
echo "layout: OK"
