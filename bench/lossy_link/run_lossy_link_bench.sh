#!/usr/bin/env bash
# Lockstep over a lossy link (SPEC §11): plant + recorder in network namespace A, controller in
# B, joined by a veth pair; random loss made with nftables on each veth end's input (this kernel
# has no tc qdiscs), or a 500 ms cut (drop all) 0.3 s into the stepping. The setup of
# tests/netns/two_hosts_test.sh, as a bench: rates, not pass/fail. Needs root.
#   bench/lossy_link/run_lossy_link_bench.sh [BUILD_DIR] [--pairings "cyclonedds-cyclonedds ..."]
#       [--faults "0 1 5 cut"] [--repeat N] [--duration S]
#     BUILD_DIR  default build (needs cli/adaptarm and tests/netns/recording_equals_sim)
#     --faults   loss percentages and/or "cut" (default "0 1 5 cut")
#     --repeat   runs per cell, the median rate is reported (default 3)
#     --duration scenario seconds (default 3: 3000 steps of paper_nominal)
# Env: ADAPTARM_BENCH_DOMAIN (default 24; one domain per run, reused run after run).
# Rate = steps / (plant's "starting at t = 0" .. "run over at step"), log times in ms. Each run is
# also compared state by state with `adaptarm sim` (recording_equals_sim): "equal" counts them.
set -uo pipefail

REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
BUILD=build
PAIRINGS="cyclonedds-cyclonedds fastdds-fastdds fastdds-cyclonedds"
FAULTS="0 1 5 cut"
REPEAT=3
DURATION=3
parse_options 2,15 --pairings=PAIRINGS --faults=FAULTS --repeat=REPEAT --duration=DURATION @BUILD -- "$@"
start_sim_checked_bench lossy_link 24
command -v nft >/dev/null || { echo "lossy_link: nftables 'nft' not installed" >&2; exit 1; }

NS_A="adaptarm_la_$$" NS_B="adaptarm_lb_$$" VETH_A="la$$" VETH_B="lb$$" NET="10.0.$(($$ % 250 + 1))"
cleanup_more() { ip netns del "$NS_A" 2>/dev/null; ip netns del "$NS_B" 2>/dev/null; }
set -e
ip netns add "$NS_A"
ip netns add "$NS_B"
join_namespaces "$NS_A" "$NS_B" "$VETH_A" "$VETH_B" "$NET"
for ns in "$NS_A" "$NS_B"; do
  ip netns exec "$ns" nft add table inet adaptarm_fault
  ip netns exec "$ns" nft add chain inet adaptarm_fault in '{ type filter hook input priority 0 ; policy accept ; }'
done
set +e

rule_both() {  # nft rule text after "iifname <veth>", or "" to clear
  ip netns exec "$NS_A" nft flush chain inet adaptarm_fault in
  ip netns exec "$NS_B" nft flush chain inet adaptarm_fault in
  [[ -z "$1" ]] && return 0
  ip netns exec "$NS_A" nft add rule inet adaptarm_fault in iifname "$VETH_A" $1
  ip netns exec "$NS_B" nft add rule inet adaptarm_fault in iifname "$VETH_B" $1
}

# one_run PLANT_VENDOR CONTROLLER_VENDOR FAULT -> "rate equal(0/1) resent"
one_run() {
  local pv=$1 cv=$2 fault=$3 plog="$WORK/plant.log" stats="$WORK/stats.json" rec="$WORK/rec.mcap"
  rm -f "$plog" "$stats" "$rec"
  [[ $fault == cut ]] && rule_both "" || rule_both "$( ((fault > 0)) && echo "numgen random mod 100 lt $fault drop")"
  ip netns exec "$NS_A" timeout 120 "$ADAPTARM" record --run "$RUN_FILE" --mode lockstep --dds "$pv" \
    --domain "$DOMAIN" -o "$rec" >"$WORK/recorder.log" 2>&1 &
  BG+=($!)
  ip netns exec "$NS_B" timeout 120 "$ADAPTARM" controller --run "$RUN_FILE" --mode lockstep --dds "$cv" \
    --domain "$DOMAIN" --wait-for-readers 2 >"$WORK/controller.log" 2>&1 &
  BG+=($!)
  if [[ $fault == cut ]]; then
    (for ((i = 0; i < 400; i++)); do grep -q "starting at t = 0" "$plog" 2>/dev/null && break; sleep 0.05; done
     sleep 0.3; rule_both drop; sleep 0.5; rule_both "") &
    BG+=($!)
  fi
  ip netns exec "$NS_A" timeout 120 "$ADAPTARM" plant --run "$RUN_FILE" --mode lockstep --duration "$DURATION" \
    --dds "$pv" --domain "$DOMAIN" --wait-for-readers 2 --wait-for-truth-readers 1 --stats "$stats" >"$plog" 2>&1
  wait "${BG[@]}" 2>/dev/null
  BG=()
  rule_both ""
  local t0 t1 steps equal=0
  t0=$(log_ms "$plog" "starting at t = 0")
  t1=$(log_ms "$plog" "run over at step")
  steps=$(json_num "$stats" steps)
  "$EQUALS_SIM" "$RUN_FILE" "$rec" "$DURATION" >/dev/null 2>&1 && equal=1
  awk -v s="${steps:-0}" -v a="${t0:-0}" -v b="${t1:-0}" -v e=$equal -v r="$(grep -o '[0-9]* states re-sent' "$plog" | cut -d' ' -f1)" \
    'BEGIN { d = b - a; if (d < 0) d += 86400000; printf "%.0f %d %s\n", (d > 0 ? s / (d / 1000) : 0), e, (r == "" ? "?" : r) }'
}

median() { sort -n | awk '{v[NR] = $1} END {print (NR ? v[int((NR + 1) / 2)] : "?")}'; }

echo "# lossy link, $DURATION s paper_nominal lockstep, median of $REPEAT; $(uptime | sed 's/.*load/load/')"
printf '| %-21s | %-8s | %10s | %5s | %12s | %5s |\n' plant-controller fault "steps/s" "% of 0" "re-sent/run" equal
declare -A LOSSLESS
for pair in $PAIRINGS; do
  pv=${pair%-*} cv=${pair#*-}
  for fault in $FAULTS; do
    rates=() resent=() equal=0
    for ((r = 0; r < REPEAT; r++)); do
      read -r rate eq rs <<<"$(one_run "$pv" "$cv" "$fault")"
      rates+=("$rate") resent+=("$rs") equal=$((equal + eq))
    done
    med=$(printf '%s\n' "${rates[@]}" | median)
    [[ $fault == 0 ]] && LOSSLESS[$pair]=$med
    pct=$(awk -v a="$med" -v b="${LOSSLESS[$pair]:-0}" 'BEGIN { if (b > 0) printf "%.0f %%", 100 * a / b; else print "-" }')
    label=$([[ $fault == cut ]] && echo "500 ms cut" || { ((fault > 0)) && echo "$fault % loss" || echo lossless; })
    printf '| %-21s | %-8s | %10s | %5s | %12s | %d of %d |\n' "$pv-$cv" "$label" "$med" "$pct" \
      "$(printf '%s\n' "${resent[@]}" | median)" "$equal" "$REPEAT"
  done
done
echo "# $(uptime | sed 's/.*load/load/')"
