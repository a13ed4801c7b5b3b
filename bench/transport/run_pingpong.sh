#!/usr/bin/env bash
# Ping-pong of JointState -> JointCommand (the lockstep stack's QoS) through adaptarm::transport for
# every vendor pairing, with Cyclone's ddsperf ping/pong beside it as the outside anchor, in one run.
#   bench/transport/run_pingpong.sh [path/to/bench_pingpong] [seconds]
# ddsperf prints half the round trip (RTT/2); its lines are shown as printed.
set -euo pipefail
BENCH=${1:-build/bench/transport/bench_pingpong}
SECONDS_PER_RUN=${2:-5}
DOMAIN=${ADAPTARM_BENCH_DOMAIN:-61}
[[ -x "$BENCH" ]] || { echo "run_pingpong: $BENCH is not executable (build bench_pingpong)" >&2; exit 1; }

pair() {  # ping vendor, pong vendor
  local ping=$1 pong=$2
  "$BENCH" --role pong --dds "$pong" --domain "$DOMAIN" --seconds $((SECONDS_PER_RUN + 20)) &
  local pong_pid=$!
  printf '%-22s ' "$ping ping -> $pong pong:"
  "$BENCH" --role ping --dds "$ping" --domain "$DOMAIN" --seconds "$SECONDS_PER_RUN" || echo "(failed)"
  wait "$pong_pid" 2>/dev/null || true  # pong exits when the ping leaves (or after its --seconds)
  DOMAIN=$((DOMAIN + 1))  # a fresh domain per pairing: no stale discovery
}

pair fastdds fastdds
pair cyclonedds cyclonedds
pair fastdds cyclonedds
pair cyclonedds fastdds

if command -v ddsperf >/dev/null; then
  echo "ddsperf (Cyclone, listener mode; printed latency = RTT/2):"
  ddsperf -i "$DOMAIN" -D $((SECONDS_PER_RUN + 3)) pong >/dev/null &
  pong_pid=$!
  ddsperf -i "$DOMAIN" -D "$SECONDS_PER_RUN" ping size 136 | grep -E 'mean|cnt' | tail -n 3 || true
  wait "$pong_pid" 2>/dev/null || true
else
  echo "ddsperf not installed (apt-get install cyclonedds-tools)"
fi
