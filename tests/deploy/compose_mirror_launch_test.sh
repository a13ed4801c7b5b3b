#!/usr/bin/env bash
# compose_mirror_launch_test.sh REPO ADAPTARM SCAN DOMAIN
# Runs config/stacks/compose_mirror.yaml with `adaptarm launch` from a scratch directory laid out
# like the image's /opt/adaptarm (config/ and recordings/), and checks that it succeeds and that
# the recording holds the whole run's joint states.
set -euo pipefail
repo=$1 adaptarm=$2 scan=$3 domain=$4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
ln -s "$repo/config" "$work/config"
mkdir "$work/recordings"
cd "$work"
"$adaptarm" launch "$repo/config/stacks/compose_mirror.yaml" --set domain="$domain"
recording=recordings/paper_lockstep.mcap
[[ -s $recording ]] || { echo "FAIL: no $recording"; exit 1; }
# Any torque but the suspect value passes; the scan fails on an empty or undecodable recording.
summary=$("$scan" "$recording" 1e300)
echo "$summary"
last_seq=$(sed -n 's/.*last_seq=\([0-9]*\).*/\1/p' <<<"$summary")
# paper_nominal: 10 s at 1 ms, so the last state is seq 10000 (or 9999, depending on counting).
(( last_seq >= 9999 )) || { echo "FAIL: the recording ends at seq $last_seq, not at the run's end"; exit 1; }
echo "compose mirror stack: OK"
