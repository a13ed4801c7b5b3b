#!/usr/bin/env bash
# Two hosts (SPEC §9): plant in network namespace A, controller in namespace B, joined only by a
# veth pair (10.0.X.1/24 <-> 10.0.X.2/24, addresses exist only inside the two namespaces; no route
# is added anywhere). Default vendor configs: discovery by multicast on veth (veth has MULTICAST
# by default; lo inside each namespace is brought up because both vendors also open it).
#   tests/netns/two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN
# For each pairing (plant/controller): cyclonedds/cyclonedds, fastdds/fastdds, fastdds/cyclonedds,
# each on its own domain (DOMAIN, DOMAIN+1, DOMAIN+2), checks:
#   * the plant exits 0, its stats JSON says 2000 commands applied and 0 deadline misses;
#   * the traffic crossed the veth: >= 2000 packets each way on the interface counters
#     (so Fast DDS did not use SHM between the namespaces although /dev/shm is shared).
# Exit 77 (skip) when network namespaces cannot be created (no CAP_SYS_ADMIN / CAP_NET_ADMIN).
set -uo pipefail

EXE=${1:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
REPO=${2:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
DOMAIN=${3:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
RUN_FILE="$REPO/config/runs/paper_nominal.yaml"
STEPS=2000  # --duration 2 at the run file's 1 ms period
PROC_TIMEOUT=35

[[ -x "$EXE" ]] || { echo "two_hosts: $EXE is not executable" >&2; exit 1; }
[[ -f "$RUN_FILE" ]] || { echo "two_hosts: $RUN_FILE not found" >&2; exit 1; }
command -v ip >/dev/null || { echo "two_hosts: SKIP: iproute2 'ip' not installed"; exit 77; }

NS_A="adaptarm_a_$$"
NS_B="adaptarm_b_$$"
VETH_A="aa$$"   # interface names <= 15 characters
VETH_B="ab$$"
NET="10.0.$(( $$ % 250 + 1 ))"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/adaptarm_netns.XXXXXX")
PIDS=()

cleanup() {
  local pid
  for pid in "${PIDS[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${PIDS[@]}"; do wait "$pid" 2>/dev/null; done
  # Deleting a namespace destroys the veth end inside it (and so the pair).
  ip netns del "$NS_A" 2>/dev/null
  ip netns del "$NS_B" 2>/dev/null
  ip link del "$VETH_A" 2>/dev/null  # only if setup failed before moving it
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

if ! ip netns add "$NS_A" 2>"$WORK/netns.err"; then
  echo "two_hosts: SKIP: cannot create a network namespace ($(cat "$WORK/netns.err")); needs root / CAP_SYS_ADMIN"
  exit 77
fi
set -e
ip netns add "$NS_B"
ip link add "$VETH_A" type veth peer name "$VETH_B"
ip link set "$VETH_A" netns "$NS_A"
ip link set "$VETH_B" netns "$NS_B"
ip -n "$NS_A" addr add "$NET.1/24" dev "$VETH_A"
ip -n "$NS_B" addr add "$NET.2/24" dev "$VETH_B"
ip -n "$NS_A" link set lo up
ip -n "$NS_B" link set lo up
ip -n "$NS_A" link set "$VETH_A" up
ip -n "$NS_B" link set "$VETH_B" up
set +e
echo "two_hosts: $NS_A ($VETH_A $NET.1) <-> $NS_B ($VETH_B $NET.2)"
ip -n "$NS_A" link show "$VETH_A" | head -1

# Packet counters of a veth end: "rx tx".
counters() {  # ns dev
  ip -n "$1" -s link show "$2" | awk '/RX:/ {getline; rx=$2} /TX:/ {getline; tx=$2} END {print rx, tx}'
}
json_int() {  # file key
  sed -n "s/^ *\"$2\": *\([0-9]*\).*/\1/p" "$1" | head -1
}

failures=0
fail() { echo "two_hosts: FAIL [$1]: $2"; failures=$((failures + 1)); }

pairing() {  # plant vendor, controller vendor, domain
  local pv=$1 cv=$2 dom=$3 tag="$1-plant/$2-controller"
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log"
  local before_a before_b after_a after_b
  read -r -a before_a <<<"$(counters "$NS_A" "$VETH_A")"
  read -r -a before_b <<<"$(counters "$NS_B" "$VETH_B")"

  ip netns exec "$NS_B" timeout "$PROC_TIMEOUT" "$EXE" controller --run "$RUN_FILE" --mode lockstep \
    --dds "$cv" --domain "$dom" >"$clog" 2>&1 &
  local cpid=$!
  PIDS+=("$cpid")
  ip netns exec "$NS_A" timeout "$PROC_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep --duration 2 \
    --dds "$pv" --domain "$dom" --wait-for-readers 1 --stats "$stats" >"$plog" 2>&1 &
  local ppid=$!
  PIDS+=("$ppid")
  wait "$ppid"
  local prc=$?
  wait "$cpid"
  local crc=$?
  PIDS=()

  read -r -a after_a <<<"$(counters "$NS_A" "$VETH_A")"
  read -r -a after_b <<<"$(counters "$NS_B" "$VETH_B")"
  local a_tx=$((after_a[1] - before_a[1])) a_rx=$((after_a[0] - before_a[0]))
  local b_tx=$((after_b[1] - before_b[1])) b_rx=$((after_b[0] - before_b[0]))

  local applied="" misses=""
  if [[ -s "$stats" ]]; then
    applied=$(json_int "$stats" commands_applied)
    misses=$(json_int "$stats" deadline_misses)
  fi
  echo "two_hosts [$tag] domain $dom: plant rc $prc, controller rc $crc, commands applied ${applied:-?}," \
       "deadline misses ${misses:-?}; veth packets A->B $a_tx (B rx $b_rx), B->A $b_tx (A rx $a_rx)"
  local before=$failures
  [[ $prc -eq 0 ]] || fail "$tag" "plant exit code $prc"
  [[ $crc -eq 0 ]] || fail "$tag" "controller exit code $crc"
  [[ "$applied" == "$STEPS" ]] || fail "$tag" "commands applied '${applied}' != $STEPS"
  [[ "$misses" == "0" ]] || fail "$tag" "deadline misses '${misses}' != 0"
  # Every step is one joint_state A->B and one joint_command B->A: over veth, not SHM.
  (( a_tx >= STEPS && b_rx >= STEPS )) || fail "$tag" "only $a_tx packets A->B on the veth (expected >= $STEPS)"
  (( b_tx >= STEPS && a_rx >= STEPS )) || fail "$tag" "only $b_tx packets B->A on the veth (expected >= $STEPS)"
  if (( failures > before )); then
    echo "--- plant log ($tag)"; tail -n 20 "$plog"
    echo "--- controller log ($tag)"; tail -n 20 "$clog"
  fi
}

pairing cyclonedds cyclonedds "$DOMAIN"
pairing fastdds fastdds "$((DOMAIN + 1))"
pairing fastdds cyclonedds "$((DOMAIN + 2))"

if (( failures > 0 )); then
  echo "two_hosts: $failures check(s) failed"
  exit 1
fi
echo "two_hosts: all pairings passed"
