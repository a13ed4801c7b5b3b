#!/usr/bin/env bash
# installed_adaptarm_test.sh PREFIX VERSION DOMAIN: the installed executables work from an
# unrelated working directory, and `demo` takes PREFIX/share/adaptarm/config.
set -euo pipefail
prefix=$1 version=$2 domain=$3
work=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_installed.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work"
exe=$prefix/bin/adaptarm
"$exe" --version | grep -q "^adaptarm $version" || { echo "FAIL: $exe --version"; exit 1; }
config=$(realpath "$prefix/share/adaptarm/config")
"$exe" sim "$config/runs/paper_nominal.yaml" > sim.txt || { cat sim.txt; echo "FAIL: installed sim"; exit 1; }
"$exe" demo --controllers rbf_smc --runs paper_nominal --domain-base "$domain" -o results > demo.txt 2>&1 \
  || { cat demo.txt results/logs/*.log 2>/dev/null; echo "FAIL: installed demo"; exit 1; }
cat demo.txt
run=results/runs/paper_nominal__rbf_smc.yaml
grep -q "^controller: $config/controllers/rbf_smc.yaml$" "$run" \
  || { cat "$run"; echo "FAIL: demo did not use the installed $config"; exit 1; }
[[ -s results/metrics.md ]] || { echo "FAIL: no results/metrics.md"; exit 1; }
echo "installed demo from $work used $config: OK"
