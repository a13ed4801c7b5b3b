#!/usr/bin/env bash
# version_without_git_test.sh CMAKE REPO VERSION: cmake/git_describe.cmake on a tree that is not
# a git checkout (a copied tarball), without and with ADAPTARM_GIT_DESCRIBE, and on a folder
# inside a checkout that is not its top (a tarball unpacked in some other repository).
set -euo pipefail
cmake=$1 repo=$2 version=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_version.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir "$work/tarball"
check() {  # SOURCE_DIR FALLBACK EXPECTED_VERSION_STRING
  "$cmake" -DSOURCE_DIR="$1" -DOUT="$work/out.cpp" -DVERSION="$version" -DFALLBACK="$2" -P "$repo/cmake/git_describe.cmake"
  grep -qF "version_string() { return \"$3\"; }" "$work/out.cpp" \
    || { cat "$work/out.cpp"; echo "FAIL: $1 with fallback '$2': expected \"$3\""; exit 1; }
  echo "$1, ADAPTARM_GIT_DESCRIBE='$2' → \"$3\": OK"
}
check "$work/tarball" "" "$version"
check "$work/tarball" "v$version-debian1" "$version (git v$version-debian1)"
check "$repo/docs" "" "$version"
