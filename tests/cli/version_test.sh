#!/usr/bin/env bash
# version_test.sh REPO VERSION EXE...: every executable prints "adaptarm VERSION (git DESCRIBE)",
# the same line, also after a verb; DESCRIBE names a commit of REPO.
set -euo pipefail
repo=$1 version=$2
shift 2
expected=$("$1" --version)
echo "$expected"
[[ $expected == "adaptarm $version"* ]] || { echo "FAIL: '$expected' does not start with 'adaptarm $version'"; exit 1; }
for exe in "$@"; do
  [[ $("$exe" --version) == "$expected" ]] || { echo "FAIL: $exe --version: $("$exe" --version)"; exit 1; }
done
[[ $("$1" plant --version) == "$expected" ]] || { echo "FAIL: adaptarm plant --version"; exit 1; }
if git -C "$repo" rev-parse --git-dir >/dev/null 2>&1; then
  describe=$(sed -n 's/.*(git \(.*\))$/\1/p' <<<"$expected")
  [[ -n $describe ]] || { echo "FAIL: built from a git checkout but no '(git ...)' in '$expected'"; exit 1; }
  commit=${describe%-dirty}
  [[ $commit =~ -g([0-9a-f]+)$ ]] && commit=${BASH_REMATCH[1]}
  git -C "$repo" rev-parse --verify -q "$commit^{commit}" >/dev/null \
    || { echo "FAIL: '$describe' names no commit of $repo"; exit 1; }
  echo "describe $describe = commit $(git -C "$repo" rev-parse --short "$commit^{commit}"): OK"
fi
