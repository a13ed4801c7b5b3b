#!/usr/bin/env bash
# How often does a secure stack's discovery stall, and how long does it take to assemble?
#   bench/security/run_secure_start.sh [BUILD_DIR] [STARTS] [VENDOR]
#     BUILD_DIR  default build (needs cli/adaptarm, tests/deploy/rogue_publisher)
#     STARTS     stacks to start (default 20)
#     VENDOR     fastdds | cyclonedds (default fastdds)
# Env: ADAPTARM_BENCH_DOMAIN (default 98; every start on it, one after the other), KEEP_WORK=1 keeps the logs.
#
# Each start is deploy_secure_rogue_<VENDOR>'s stack (tests/deploy/secure_rogue_test.sh): its three
# rogues, then `adaptarm launch` of recorder, supervisor, plant and controller, each with its own
# identity, but a 0.2 s run instead of 10 s: what it measures is the start. Prints per start the
# launch's wall time (start, 0.2 s of lockstep, teardown), when the plant took its first step (its
# next waits for the controller's command), the participants recreated (each one a stall
# of --rediscover-after, 10 s) and which peers the stalled process was missing; at the end the
# stall count and the launch times (min / median / max).
set -uo pipefail

BUILD=${1:-build}
STARTS=${2:-20}
VENDOR=${3:-fastdds}
REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
ROGUE="$BUILD/tests/deploy/rogue_publisher"
start_bench run_secure_start 98 "$ROGUE"

ids=$WORK/identities
"$REPO/tools/security/make_identities.sh" "$ids" > /dev/null
"$REPO/tools/security/forge_rogue.sh" "$ids"
[[ -f $ids/plant/$VENDOR.xml ]] || fail "no $ids/plant/$VENDOR.xml (security plugins missing?)"
CFG="$REPO/config"
sed -e 's/^duration: .*/duration: 0.2/' "$CFG/scenarios/paper_nominal.yaml" > "$WORK/scenario.yaml"
cat > "$WORK/run.yaml" <<RUN
robot: $CFG/robots/two_link_paper.yaml
controller: $CFG/controllers/rbf_smc.yaml
scenario: $WORK/scenario.yaml
RUN

process() {  # NAME VERB ROLE ARGS...
  local name=$1 verb=$2 role=$3; shift 3
  echo "  - name: $name"
  echo "    verb: $verb"
  echo "    args: [--dds, $VENDOR, --vendor-config, $ids/$role/$VENDOR.xml, --start-timeout, \"60\"${*:+, $*}]"
}
start_rogue() {  # NAME START [ARGS...]
  local name=$1 start=$2; shift 2
  "$ROGUE" --dds "$VENDOR" --domain "$DOMAIN" --torque 10000 "$@" > "$WORK/$name.$start.out" 2>&1 &
  rogues+=($!)
}
# Seconds from the epoch time $1 to the wall-clock time of day $2 (HH:MM:SS.mmm, same day).
seconds_until() {
  python3 -c 'import datetime as d, sys
t0 = d.datetime.fromtimestamp(float(sys.argv[1])); h, m, s = sys.argv[2].split(":")
t = t0.replace(hour=int(h), minute=int(m), second=0, microsecond=0) + d.timedelta(seconds=float(s))
print(f"{(t - t0).total_seconds():.2f}")' "$1" "$2"
}

echo "# secure start: $VENDOR, $STARTS starts, $(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
stalls=0 failed=0 times=()
for ((i = 1; i <= STARTS; i++)); do
  {
    echo "name: secure_start"
    echo "defaults: { run: $WORK/run.yaml, domain: \"$DOMAIN\", mode: lockstep }"
    echo "processes:"
    process recorder record recorder --output, "$WORK/run.mcap", --overwrite
    process supervisor supervisor supervisor --expect, '"3"'
    echo "    ends_run: true"
    process plant plant plant --wait-for-supervisor, --wait-for-readers, '"3"'
    process controller controller controller
  } > "$WORK/stack.yaml"
  rogues=()
  start_rogue unauthenticated "$i"
  start_rogue unpermitted "$i" --vendor-config "$ids/rogue/$VENDOR.xml"
  start_rogue forged "$i" --vendor-config "$ids/rogue_forged/$VENDOR.xml"
  BG+=("${rogues[@]}")
  log=$WORK/launch.$i.log
  t0=$(date +%s.%N)
  timeout --signal=INT --kill-after=10 150 "$ADAPTARM" launch "$WORK/stack.yaml" > "$log" 2>&1
  rc=$?
  took=$(python3 -c "import sys, time; print(f'{time.time() - float(sys.argv[1]):.1f}')" "$t0")
  for p in "${rogues[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${rogues[@]}"; do wait "$p" 2>/dev/null; done
  # The plant's "starting at t = 0" is its first step.
  first_step=$(sed -E 's/\x1b\[[0-9;]*m//g' "$log" |
    sed -n 's/^\[plant *\] \[\([0-9:.]*\)\] \[plant\] \[info\] starting at t = 0.*/\1/p' | head -1)
  assembled=-
  [[ -n $first_step ]] && assembled=$(seconds_until "$t0" "$first_step")
  times+=("$took")
  recreated=$(grep -c 'recreating participant' "$log")
  ((recreated > 0)) && stalls=$((stalls + 1))
  ((rc != 0)) && failed=$((failed + 1))
  missing=$(sed -E 's/\x1b\[[0-9;]*m//g' "$log" | grep 'secure discovery incomplete' |
    sed -E 's/^\[([a-z]+) *\].*incomplete after [0-9.]+ s: /\1: /' | paste -sd';')
  echo "start $i: launch rc $rc in $took s, plant's first step after $assembled s, $recreated recreated${missing:+ ($missing)}"
done
sorted=$(printf '%s\n' "${times[@]}" | sort -g)
n=${#times[@]}
echo "# $VENDOR: $stalls of $STARTS starts stalled (recreated a participant), $failed failed;" \
     "launch took $(head -1 <<<"$sorted") / $(sed -n "$(((n + 1) / 2))p" <<<"$sorted") / $(tail -1 <<<"$sorted") s" \
     "(min / median / max); load $(cut -d' ' -f1-3 /proc/loadavg)"
((failed == 0))
