#!/usr/bin/env bash
# deb_package_test.sh CPACK BUILD_DIR VERSION: `cpack` makes adaptarm_VERSION_<arch>.deb whose
# Depends came from dpkg-shlibdeps and whose files are the install tree under /usr; unpacked
# anywhere, its adaptarm runs and finds its configs.
set -euo pipefail
cpack=$1 build=$2 version=$3
for tool in dpkg-shlibdeps file; do  # CPack's shlibdeps needs both (tools/setup.sh installs them)
  command -v "$tool" >/dev/null || { echo "SKIPPED: $tool is not installed"; exit 77; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_deb.XXXXXX")
trap 'rm -rf "$work"' EXIT
(cd "$build" && "$cpack" -G DEB -B "$work" > "$work/cpack.log") || { cat "$work/cpack.log"; exit 1; }
deb=$(ls "$work"/adaptarm_"$version"_*.deb)
echo "$(basename "$deb"): $(du -k "$deb" | cut -f1) KiB"
[[ $(dpkg-deb --field "$deb" Package) == adaptarm && $(dpkg-deb --field "$deb" Version) == "$version" ]] \
  || { dpkg-deb --info "$deb"; echo "FAIL: package name/version"; exit 1; }
depends=$(dpkg-deb --field "$deb" Depends)
echo "Depends: $depends"
# Libraries the executables link, so dpkg-shlibdeps must have named their packages.
for package in libddsc0debian libfastrtps2 libyaml-cpp liburdfdom-model libzstd1 libstdc++6; do
  [[ $depends == *"$package"* ]] || { echo "FAIL: Depends lacks $package"; exit 1; }
done
dpkg -c "$deb" | awk '{print $6}' > "$work/files"
for f in ./usr/bin/adaptarm ./usr/bin/adaptarm-plant ./usr/bin/adaptarm-controller ./usr/bin/adaptarm-supervisor \
         ./usr/bin/adaptarm-recorder ./usr/lib/cmake/adaptarm/adaptarmConfig.cmake ./usr/lib/libadaptarm_controller.a \
         ./usr/include/adaptarm/controller/controller.hpp ./usr/share/adaptarm/config/runs/paper_nominal.yaml \
         ./usr/share/doc/adaptarm/README.md; do
  grep -qxF "$f" "$work/files" || { echo "FAIL: $f not in the package"; exit 1; }
done
if grep -v '^\./usr/' "$work/files" | grep -q .; then echo "FAIL: files outside /usr"; exit 1; fi
echo "$(grep -vc '/$' "$work/files") files under /usr: OK"
dpkg-deb -x "$deb" "$work/root"
cd "$work"
"$work/root/usr/bin/adaptarm" --version
"$work/root/usr/bin/adaptarm" sim "$work/root/usr/share/adaptarm/config/runs/paper_nominal.yaml" > sim.txt \
  || { cat sim.txt; echo "FAIL: the unpacked adaptarm sim"; exit 1; }
echo "unpacked package runs: OK"
