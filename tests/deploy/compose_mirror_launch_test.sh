#!/usr/bin/env bash
# compose_mirror_launch_test.sh REPO ADAPTARM EQUALS_SIM DOMAIN
# Runs config/stacks/compose_mirror.yaml with `adaptarm launch` from a scratch directory laid out
# like the image's /opt/adaptarm (config/ and recordings/), and checks that it succeeds and that
# the recording holds every state of the run (10 001: paper_nominal is 10 s at 1 ms), each equal to
# `adaptarm sim` bit for bit (EQUALS_SIM = recording_equals_sim).
set -euo pipefail
repo=$1 adaptarm=$2 equals_sim=$3 domain=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$repo/config" "$work/config"
mkdir "$work/recordings"
cd "$work"
"$adaptarm" launch "$repo/config/stacks/compose_mirror.yaml" --set domain="$domain"
recording=recordings/paper_lockstep.mcap
[[ -s $recording ]] || { echo "FAIL: no $recording"; exit 1; }
summary=$("$equals_sim" "$repo/config/runs/paper_nominal.yaml" "$recording" 10) ||
  { echo "$summary"; echo "FAIL: the recording is not sim's run"; exit 1; }
echo "$summary"
[[ $summary == "states=10001 expected=10001 mismatches=0 missing=0 "* ]] ||
  { echo "FAIL: expected 10001 states, each equal to sim"; exit 1; }
echo "compose mirror stack: OK"
