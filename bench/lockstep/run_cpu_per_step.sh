#!/usr/bin/env bash
# CPU per lockstep step of the plant and the controller (docs/performance.md, "One loop thread
# per node"): each pairing runs `paper_nominal` twice, --duration SHORT and LONG, under
# /usr/bin/time; CPU (user + sys) per step = the difference of the two runs over the difference
# of their steps, so start-up and discovery cancel out.
#   bench/lockstep/run_cpu_per_step.sh [BUILD_DIR] [--pairings "cyclonedds-cyclonedds fastdds-fastdds"]
#       [--short 2] [--long 20]
# Env: ADAPTARM_BENCH_DOMAIN first domain (default 80; two per pairing).
# Prints per pairing: plant and controller µs of CPU per step, and the long run's stepping rate
# (steps / the plant's "after X s of stepping").
set -uo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
BUILD=build
PAIRINGS="cyclonedds-cyclonedds fastdds-fastdds"
SHORT=2
LONG=20
parse_options 2,11 --pairings=PAIRINGS --short=SHORT --long=LONG @BUILD -- "$@"
RUN_FILE="$REPO/config/runs/paper_nominal.yaml"
start_bench run_cpu_per_step 80

# one PLANT_VENDOR CONTROLLER_VENDOR DURATION -> "steps stepping_s plant_cpu_s controller_cpu_s"
one() {
  local dom=$DOMAIN
  DOMAIN=$(next_domain "$DOMAIN")
  /usr/bin/time -f "%U %S" -o "$WORK/c.time" "$ADAPTARM" controller --run "$RUN_FILE" --mode lockstep --dds "$2" \
    --domain "$dom" --log-level info >"$WORK/c.log" 2>&1 &
  local cpid=$!
  /usr/bin/time -f "%U %S" -o "$WORK/p.time" "$ADAPTARM" plant --run "$RUN_FILE" --mode lockstep --dds "$1" \
    --domain "$dom" --duration "$3" --wait-for-readers 1 --stats "$WORK/p.json" --log-level info >"$WORK/p.log" 2>&1
  wait "$cpid"
  local steps stepping
  steps=$(sed -n 's/.*"steps": \([0-9]*\).*/\1/p' "$WORK/p.json")
  stepping=$(sed -n 's/.*run over at step [0-9]* after \([0-9.]*\) s of stepping.*/\1/p' "$WORK/p.log")
  awk -v s="$steps" -v w="$stepping" 'NR == FNR {p = $1 + $2; next} {c = $1 + $2} END {print s, w, p, c}' \
    "$WORK/p.time" "$WORK/c.time"
}

echo "# adaptarm CPU per lockstep step: $(date -u '+%Y-%m-%d %H:%M:%S UTC'), load $(cut -d' ' -f1-3 /proc/loadavg)"
for pairing in $PAIRINGS; do
  pv=${pairing%-*} cv=${pairing#*-}
  read -r s1 _ p1 c1 <<<"$(one "$pv" "$cv" "$SHORT")"
  read -r s2 w2 p2 c2 <<<"$(one "$pv" "$cv" "$LONG")"
  awk -v n="$pairing" -v s1="$s1" -v s2="$s2" -v w="$w2" -v p1="$p1" -v p2="$p2" -v c1="$c1" -v c2="$c2" \
    'BEGIN {d = s2 - s1; printf "%-24s plant %.1f us/step, controller %.1f us/step, %d steps/s\n", n, (p2 - p1) * 1e6 / d, (c2 - c1) * 1e6 / d, s2 / w}'
done
