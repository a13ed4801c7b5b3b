#!/usr/bin/env bash
# The realtime 1 kHz loop measured beside the machine's own floor (SPEC §10): for every vendor
# pairing and variant, cyclictest over a window, then the plant + controller realtime loop over a
# window of the same length, back to back (--interleave: cyclictest runs during the loop too).
#   bench/realtime/run_realtime_bench.sh [BUILD_DIR] [--seconds S] [--pairings "cyclone-cyclone fast-cyclone"]
#       [--variants "plain spin rt spin+rt"] [--interleave] [--period 0.001] [--placement P]
#     BUILD_DIR  default build (needs cli/adaptarm)
#     --seconds  window length (default 60)
#     --pairings plant-controller vendors (default "cyclone-cyclone fast-cyclone")
#     --variants plain: no flags; spin: plant and controller --spin-us $SPIN_US (default 200); rt: plant and
#                controller --rt-priority $RT_PRIORITY (default 80, needs root/CAP_SYS_NICE);
#                spin+rt: both (default "plain spin rt spin+rt")
#     --placement where plant and controller run: free (default), one:LIST, split:A,B (plant
#                process on A, controller on B) or crossed:A,B (split, each loop thread on the
#                other's CPU); as in bench/lockstep/run_lockstep_bench.sh (tools/lib/script_support.sh)
# Env: RUN_FILE (default bench/realtime/run_computed_torque.yaml); ADAPTARM_BENCH_DOMAIN first
#      domain (default 30; one per loop run); PLANT_ARGS and
#      CONTROLLER_ARGS extra flags for every loop run (e.g. "--cpus 2 --loop-cpu 3" on a host with
#      isolated cores, docs/performance.md); CYCLICTEST_ARGS extra cyclictest flags (e.g. "-a 3").
#
# Per row: cyclictest (`cyclictest -m -p 80 -i PERIOD_US -D S -q -h 50000`): wake-ups, those late
# by >= deadline - period (the command deadline is 3 periods, so >= 2 ms at 1 kHz: a stall that
# long makes any loop miss its deadline), median/p99/max wake-up latency. Loop (plant --stats):
# deadline misses, held periods (grace window; "-" if the plant does not report them),
# safe-mode entries (and per minute), state->command latency median/p99/max, period jitter p99/max.
# Targets (SPEC §10): misses <= cyclictest's late wake-ups; latency p99 <= cyclictest p99 + 100 us;
# no safe-mode entry from a stall shorter than the grace window.
set -uo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
BUILD=build
SECONDS_PER_WINDOW=60
PAIRINGS="cyclone-cyclone fast-cyclone"
VARIANTS="plain spin rt spin+rt"
INTERLEAVE=0
PERIOD=0.001
PLACEMENT=free
parse_options 2,27 --seconds=SECONDS_PER_WINDOW --pairings=PAIRINGS --variants=VARIANTS \
  --interleave=INTERLEAVE:1 --period=PERIOD --placement=PLACEMENT @BUILD -- "$@"
set_placement run_realtime_bench "$PLACEMENT"
RUN_FILE=${RUN_FILE:-$REPO/bench/realtime/run_computed_torque.yaml}  # paper arm + computed torque (see the file)
SPIN_US=${SPIN_US:-200}
RT_PRIORITY=${RT_PRIORITY:-80}
command -v cyclictest >/dev/null || { echo "run_realtime_bench: cyclictest not found (Debian: rt-tests)" >&2; exit 1; }
PERIOD_US=$(awk -v p="$PERIOD" 'BEGIN { printf "%d", p * 1e6 + 0.5 }')
LATE_US=$((2 * PERIOD_US))  # deadline (3 periods) - period
start_bench run_realtime_bench 30

long() { [[ $1 == fast ]] && echo fastdds || echo cyclonedds; }

# cyclictest_window SECONDS OUT -> "wakeups late median p99 max" (µs) from its histogram
cyclictest_summary() {  # histogram file
  awk -v late="$LATE_US" '
    /^# Histogram Overflows:/ { over += $4 }
    /^# Max Latencies:/ { max = $4 + 0 }
    /^[0-9]/ { b = $1 + 0; c = $2 + 0; n += c; cnt[b] += c; if (b >= late) l += c; if (b > top) top = b }
    END {
      l += over; total = n + over
      m = 0; p = 0; acc = 0
      for (b = 0; b <= top; b++) { acc += cnt[b]; if (!m && acc >= 0.5 * total) m = b; if (!p && acc >= 0.99 * total) { p = b; break } }
      if (!p) p = max
      printf "%d %d %d %d %d\n", total, l, m, p, max
    }' "$1"
}
cyclictest_window() {  # SECONDS OUT
  cyclictest -m -p 80 -i "$PERIOD_US" -D "$1" -q -h 50000 ${CYCLICTEST_ARGS:-} >"$2" 2>&1
}

# loop_window PLANT_VENDOR CONTROLLER_VENDOR VARIANT TAG -> stats file (empty on failure)
loop_window() {
  local pv=$1 cv=$2 variant=$3 tag=$4 dom=$DOMAIN
  DOMAIN=$(next_domain "$DOMAIN")
  local pextra="${PLANT_ARGS:-}" cextra="${CONTROLLER_ARGS:-}"
  [[ $variant == *spin* ]] && pextra+=" --spin-us $SPIN_US" && cextra+=" --spin-us $SPIN_US"
  [[ $variant == *rt* ]] && { pextra+=" --rt-priority $RT_PRIORITY"; cextra+=" --rt-priority $RT_PRIORITY"; }
  local stats="$WORK/$tag.json"
  timeout $((SECONDS_PER_WINDOW + 60)) "$ADAPTARM" controller --run "$RUN_FILE" --mode realtime --period "$PERIOD" \
    --dds "$cv" --domain "$dom" "${CONTROLLER_PLACE[@]}" $cextra >"$WORK/$tag.controller.log" 2>&1 &
  local cpid=$!
  BG+=("$cpid")
  timeout $((SECONDS_PER_WINDOW + 60)) "$ADAPTARM" plant --run "$RUN_FILE" --mode realtime --period "$PERIOD" \
    --dds "$pv" --domain "$dom" --duration "$SECONDS_PER_WINDOW" --wait-for-readers 1 --stats "$stats" "${PLANT_PLACE[@]}" $pextra \
    >"$WORK/$tag.plant.log" 2>&1
  local prc=$?
  wait "$cpid" 2>/dev/null
  BG=()
  if [[ $prc -ne 0 || ! -s $stats ]]; then
    echo "# $tag: plant failed (rc $prc): $(tail -n 2 "$WORK/$tag.plant.log" | tr '\n' ' ')" >&2
    echo "# $tag: controller: $(tail -n 1 "$WORK/$tag.controller.log")" >&2
    return
  fi
  echo "$stats"
}

echo "# adaptarm realtime bench: $(date -u '+%Y-%m-%d %H:%M:%S UTC'), $(nproc) CPUs, kernel $(uname -r)," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# ${SECONDS_PER_WINDOW} s windows, period ${PERIOD_US} us, late = wake-up >= ${LATE_US} us (deadline - period);" \
     "$([[ $INTERLEAVE == 1 ]] && echo "cyclictest during the loop" || echo "cyclictest right before the loop");" \
     "placement $PLACEMENT"
echo
printf '| %-15s | %-7s | %-30s | %-48s | %-19s |\n' "plant-ctrl" "variant" "cyclictest: late / p50 p99 max us" \
  "loop: misses / held / safe entries (per min)" "latency p50 p99 max" 
printf '|%s|%s|%s|%s|%s|\n' "-----------------" "---------" "--------------------------------" \
  "--------------------------------------------------" "---------------------"
for pairing in $PAIRINGS; do
  pv=$(long "${pairing%-*}") cv=$(long "${pairing#*-}")
  for variant in $VARIANTS; do
    tag="$pairing.$variant"
    hist="$WORK/$tag.cyclictest"
    if ((INTERLEAVE)); then
      cyclictest_window "$((SECONDS_PER_WINDOW + 5))" "$hist" &
      BG+=($!)
      stats=$(loop_window "$pv" "$cv" "$variant" "$tag")
      wait "${BG[-1]}" 2>/dev/null
    else
      cyclictest_window "$SECONDS_PER_WINDOW" "$hist"
      stats=$(loop_window "$pv" "$cv" "$variant" "$tag")
    fi
    read -r ct_n ct_late ct_med ct_p99 ct_max <<<"$(cyclictest_summary "$hist")"
    if [[ -z "$stats" ]]; then
      loop="failed"; lat="-"
    else
      misses=$(json_num "$stats" deadline_misses)
      held=$(json_num "$stats" held_periods); held=${held:--}
      entries=$(json_num "$stats" safe_mode_entries)
      per_min=$(awk -v e="$entries" -v s="$SECONDS_PER_WINDOW" 'BEGIN { printf "%.1f", e * 60 / s }')
      read -r lmed lp99 lmax <<<"$(json_obj "$stats" latency_us)"
      read -r _ jp99 jmax <<<"$(json_obj "$stats" period_jitter_us)"
      loop="$misses / $held / $entries ($per_min/min), jitter p99 $jp99 max $jmax"
      lat="$lmed $lp99 $lmax"
    fi
    printf '| %-15s | %-7s | %-30s | %-48s | %-19s |\n' "$pairing" "$variant" \
      "$ct_late of $ct_n / $ct_med $ct_p99 $ct_max" "$loop" "$lat"
  done
done
echo
echo "# load average at the end: $(cut -d' ' -f1-3 /proc/loadavg)"
