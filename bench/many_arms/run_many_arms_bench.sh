#!/usr/bin/env bash
# Many arms at once (SPEC §10 scale): N lockstep stacks (plant + controller + recorder each) on
# ONE domain, separated by DDS partition or by topic prefix; every recording is checked against
# `adaptarm sim` bit for bit; aggregate steps/s against N. Then the lockstep rate of one stack
# on a 7- and a 16-joint arm.
#   bench/many_arms/run_many_arms_bench.sh [BUILD_DIR] [--n "1 2 4 8"] [--separation "partition prefix"]
#       [--duration S] [--dds cyclonedds|fastdds] [--no-joints]
#     BUILD_DIR    default build (needs cli/adaptarm and tests/netns/recording_equals_sim)
#     --duration   scenario seconds per stack (default 2: 2000 steps of paper_nominal)
# Env: ADAPTARM_BENCH_DOMAIN (default 40; one domain for all stacks of a row, a fresh one per row).
# Aggregate rate = total steps / (first plant's "starting at t = 0" .. last controller "stopped"),
# log times in ms: discovery is not counted, each stack's run_end flush partly is.
set -uo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
BUILD=build
NS="1 2 4 8"
SEPARATIONS="partition prefix"
DURATION=2
DDS=cyclonedds
JOINTS=1
parse_options 2,14 --n=NS --separation=SEPARATIONS --duration=DURATION --dds=DDS --no-joints=JOINTS:0 @BUILD \
  -- "$@"
start_sim_checked_bench run_many_arms_bench 40

# stacks N SEPARATION RUN_FILE DURATION -> "total_steps wall_s rate equal_count"
stacks() {
  local n=$1 sep=$2 run=$3 dur=$4 dom=$DOMAIN i
  DOMAIN=$(next_domain "$DOMAIN")
  local dir="$WORK/$sep.$n.$(basename "$run" .yaml)"
  mkdir -p "$dir"
  local pids=()
  for ((i = 0; i < n; i++)); do
    local split=(--partition "arm$i")
    [[ $sep == prefix ]] && split=(--prefix "arm$i/")
    local common=(--run "$run" --mode lockstep --dds "$DDS" --domain "$dom" "${split[@]}")
    timeout 300 "$ADAPTARM" record "${common[@]}" -o "$dir/rec$i.mcap" >"$dir/recorder$i.log" 2>&1 &
    pids+=($!)
    timeout 300 "$ADAPTARM" controller "${common[@]}" --wait-for-readers 2 >"$dir/controller$i.log" 2>&1 &
    pids+=($!)
    timeout 300 "$ADAPTARM" plant "${common[@]}" --duration "$dur" --wait-for-readers 2 --wait-for-truth-readers 1 \
      --stats "$dir/plant$i.json" >"$dir/plant$i.log" 2>&1 &
    pids+=($!)
  done
  BG=("${pids[@]}")
  local p
  for p in "${pids[@]}"; do wait "$p"; done
  BG=()
  local total=0 first="" last="" equal=0 t
  for ((i = 0; i < n; i++)); do
    local steps
    steps=$(json_num "$dir/plant$i.json" steps); total=$((total + ${steps:-0}))
    t=$(log_ms "$dir/plant$i.log" "starting at t = 0"); [[ -n "$t" ]] && { [[ -z "$first" || $t -lt $first ]] && first=$t; }
    t=$(log_ms "$dir/controller$i.log" "\] stopped:"); [[ -n "$t" ]] && { [[ -z "$last" || $t -gt $last ]] && last=$t; }
    if "$EQUALS_SIM" "$run" "$dir/rec$i.mcap" "$dur" >"$dir/equal$i.txt" 2>&1; then
      equal=$((equal + 1))
    else
      echo "# $sep N=$n stack $i: $(cat "$dir/equal$i.txt")" >&2
    fi
  done
  if [[ -z "$first" || -z "$last" ]]; then echo "$total ? ? $equal"; return; fi
  awk -v s="$total" -v a="$first" -v b="$last" -v e="$equal" \
    'BEGIN { d = b - a; if (d < 0) d += 86400000; if (d < 1) d = 1; printf "%d %.2f %.0f %d\n", s, d / 1000, s / (d / 1000), e }'
}

echo "# adaptarm many-arms bench: $(date -u '+%Y-%m-%d %H:%M:%S UTC'), $(nproc) CPUs, load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# $DDS, lockstep, ${DURATION} s of paper_nominal per stack, all stacks of a row on one domain"
echo
printf '| %-10s | %2s | %11s | %10s | %17s | %13s |\n' "separation" "N" "total steps" "wall s" "aggregate steps/s" "equal to sim"
printf '|%s|%s|%s|%s|%s|%s|\n' "------------" "----:" "------------:" "-----------:" "------------------:" "--------------:"
for sep in $SEPARATIONS; do
  for n in $NS; do
    read -r total wall rate equal <<<"$(stacks "$n" "$sep" "$RUN_FILE" "$DURATION")"
    printf '| %-10s | %2s | %11s | %10s | %17s | %13s |\n' "$sep" "$n" "$total" "$wall" "$rate" "$equal of $n"
  done
done

if ((JOINTS)); then
  echo
  printf '| %-22s | %6s | %11s | %17s | %12s |\n' "arm" "joints" "steps" "lockstep steps/s" "equal to sim"
  printf '|%s|%s|%s|%s|%s|\n' "------------------------" "-------:" "------------:" "------------------:" "-------------:"
  for arm in "paper two-link:2:$RUN_FILE" "seven_dof:7:$REPO/bench/many_arms/run_seven_dof.yaml" \
             "sixteen_dof:16:$REPO/bench/many_arms/run_sixteen_dof.yaml"; do
    IFS=: read -r name joints run <<<"$arm"
    read -r total _ rate equal <<<"$(stacks 1 partition "$run" "$DURATION")"
    printf '| %-22s | %6s | %11s | %17s | %12s |\n' "$name" "$joints" "$total" "$rate" "$equal of 1"
  done
fi
echo
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
