#!/usr/bin/env bash
# Two hosts (SPEC §9): plant in network namespace A, controller in namespace B, joined only by a
# veth pair (10.0.X.1/24 <-> 10.0.X.2/24, addresses exist only inside the two namespaces; no route
# is added anywhere). Default vendor configs: discovery by multicast on veth (veth has MULTICAST
# by default; lo inside each namespace is brought up because both vendors also open it).
#   tests/netns/two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN [RECORDING_EQUALS_SIM]
# For each pairing (plant/controller): cyclonedds/cyclonedds, fastdds/fastdds, fastdds/cyclonedds,
# each on its own domain (DOMAIN, DOMAIN+1, DOMAIN+2), checks:
#   * the plant exits 0, its stats JSON says 2000 commands applied and 0 deadline misses;
#   * the traffic crossed the veth: >= 2000 packets each way on the interface counters
#     (so Fast DDS did not use SHM between the namespaces although /dev/shm is shared).
# Then a lossy link (SPEC §11), made with nftables inside both namespaces (this kernel has no tc
# qdiscs): random loss on each veth end's input, and a cut (drop all) of 500 ms. With the
# recorder beside the plant in A, for Cyclone/Cyclone and Fast plant/Cyclone controller:
#   * lockstep with 1 % loss, 5 % loss, and a 500 ms cut mid-run: the plant exits 0 (it did not
#     deviate: no deadline miss, no safe mode) and every recorded state equals `adaptarm sim`
#     bit for bit (recording_equals_sim); the rate against the lossless run is printed, not
#     asserted (wall time);
#   * realtime with 5 % loss and a 500 ms cut: the plant exits 0, counts deadline misses and at
#     least one safe-mode entry (the cut is 50 grace windows long), leaves safe mode by itself
#     after the cut, and applied a command in at least half of its periods.
# Exit 77 (skip) when network namespaces cannot be created (no CAP_SYS_ADMIN / CAP_NET_ADMIN);
# the lossy-link part is skipped (said so) without nft.
set -uo pipefail

EXE=${1:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
REPO=${2:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
DOMAIN=${3:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
EQUALS_SIM=${4:-}
source "$REPO/tools/lib/script_support.sh"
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
start_work_dir adaptarm_netns
cleanup_more() {  # after the background processes are stopped
  # Deleting a namespace destroys the veth end inside it (and so the pair).
  ip netns del "$NS_A" 2>/dev/null
  ip netns del "$NS_B" 2>/dev/null
  ip link del "$VETH_A" 2>/dev/null  # only if setup failed before moving it
}

if ! ip netns add "$NS_A" 2>"$WORK/netns.err"; then
  echo "two_hosts: SKIP: cannot create a network namespace ($(cat "$WORK/netns.err")); needs root / CAP_SYS_ADMIN"
  exit 77
fi
set -e
ip netns add "$NS_B"
join_namespaces "$NS_A" "$NS_B" "$VETH_A" "$VETH_B" "$NET"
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
  BG+=("$cpid")
  ip netns exec "$NS_A" timeout "$PROC_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep --duration 2 \
    --dds "$pv" --domain "$dom" --wait-for-readers 1 --stats "$stats" >"$plog" 2>&1 &
  local ppid=$!
  BG+=("$ppid")
  wait "$ppid"
  local prc=$?
  wait "$cpid"
  local crc=$?
  BG=()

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

# Stepping rate of a lockstep run from the plant's log: steps / (first step .. run end), both
# log lines in ms.
declare -A LOSSLESS_RATE
stepping_rate() {  # plant log, steps
  local t0 t1
  t0=$(log_ms "$1" "starting at t = 0")
  t1=$(log_ms "$1" "run over at step")
  [[ -n "$t0" && -n "$t1" ]] || { echo "?"; return; }
  awk -v s="$2" -v a="$t0" -v b="$t1" 'BEGIN { d = b - a; if (d < 0) d += 86400000; if (d < 1) d = 1; printf "%.0f\n", s / (d / 1000) }'
}

pairing cyclonedds cyclonedds "$DOMAIN"
LOSSLESS_RATE[cyclonedds-cyclonedds]=$(stepping_rate "$WORK/plant_$DOMAIN.log" "$STEPS")
pairing fastdds fastdds "$((DOMAIN + 1))"
pairing fastdds cyclonedds "$((DOMAIN + 2))"
LOSSLESS_RATE[fastdds-cyclonedds]=$(stepping_rate "$WORK/plant_$((DOMAIN + 2)).log" "$STEPS")

# --- a lossy link ------------------------------------------------------------------------------
nft_both() {  # nft arguments, run in both namespaces
  ip netns exec "$NS_A" nft "$@" && ip netns exec "$NS_B" nft "$@"
}
set_loss() {  # percent (0: none)
  ip netns exec "$NS_A" nft flush chain inet adaptarm_fault in
  ip netns exec "$NS_B" nft flush chain inet adaptarm_fault in
  (( $1 > 0 )) || return 0
  ip netns exec "$NS_A" nft add rule inet adaptarm_fault in iifname "$VETH_A" numgen random mod 100 lt "$1" drop
  ip netns exec "$NS_B" nft add rule inet adaptarm_fault in iifname "$VETH_B" numgen random mod 100 lt "$1" drop
}
# Drops everything on both veth ends for 0.5 s, once PLANT_LOG says the run started (+ DELAY s).
cut_link() {  # plant log, delay
  local i
  for ((i = 0; i < 400; i++)); do grep -q "starting at t = 0" "$1" 2>/dev/null && break; sleep 0.05; done
  sleep "$2"
  ip netns exec "$NS_A" nft add rule inet adaptarm_fault in iifname "$VETH_A" drop comment '"cut"'
  ip netns exec "$NS_B" nft add rule inet adaptarm_fault in iifname "$VETH_B" drop comment '"cut"'
  sleep 0.5
  for ns in "$NS_A" "$NS_B"; do
    local h
    h=$(ip netns exec "$ns" nft -a list chain inet adaptarm_fault in | sed -n 's/.*"cut".*# handle \([0-9]*\).*/\1/p')
    [[ -n "$h" ]] && ip netns exec "$ns" nft delete rule inet adaptarm_fault in handle "$h"
  done
  echo "two_hosts: link cut for 0.5 s"
}

FAULT_DURATION=3  # s of scenario: 3000 lockstep steps
FAULT_STEPS=3000
lockstep_fault() {  # plant vendor, controller vendor, domain, loss %, cut (0/1)
  local pv=$1 cv=$2 dom=$3 loss=$4 cut=$5 tag="lockstep $1-plant/$2-controller loss $4 % cut $5"
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log"
  local rec="$WORK/rec_$dom.mcap" rlog="$WORK/recorder_$dom.log"
  set_loss "$loss"
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" record --run "$RUN_FILE" --mode lockstep --dds "$pv" \
    --domain "$dom" -o "$rec" >"$rlog" 2>&1 &
  local rpid=$!
  ip netns exec "$NS_B" timeout "$FAULT_TIMEOUT" "$EXE" controller --run "$RUN_FILE" --mode lockstep \
    --dds "$cv" --domain "$dom" --wait-for-readers 2 >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$rpid" "$cpid")
  local cutpid=""
  if (( cut )); then cut_link "$plog" 0.3 & cutpid=$!; fi
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep \
    --duration "$FAULT_DURATION" --dds "$pv" --domain "$dom" --wait-for-readers 2 --wait-for-truth-readers 1 \
    --stats "$stats" >"$plog" 2>&1
  local prc=$?
  wait "$cpid"; local crc=$?
  wait "$rpid"; local rrc=$?
  [[ -n "$cutpid" ]] && wait "$cutpid"
  BG=()
  set_loss 0
  local equal misses entries rate ref
  equal=$("$EQUALS_SIM" "$RUN_FILE" "$rec" "$FAULT_DURATION" 2>&1)
  local erc=$?
  misses=$(json_int "$stats" deadline_misses)
  entries=$(json_int "$stats" safe_mode_entries)
  rate=$(stepping_rate "$plog" "$FAULT_STEPS")
  ref=${LOSSLESS_RATE[$pv-$cv]:-?}
  echo "two_hosts [$tag] domain $dom: plant rc $prc, controller rc $crc, recorder rc $rrc;" \
       "deadline misses ${misses:-?}, safe-mode entries ${entries:-?}; $rate steps/s (lossless $ref/s," \
       "$(awk -v a="$rate" -v b="$ref" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.0f %%", 100 * a / b; else print "?" }'));" \
       "vs sim: $equal"
  local before=$failures
  [[ $prc -eq 0 ]] || fail "$tag" "plant exit code $prc (a lockstep run that deviated exits non-zero)"
  [[ $crc -eq 0 ]] || fail "$tag" "controller exit code $crc"
  [[ "$misses" == "0" && "$entries" == "0" ]] || fail "$tag" "deadline misses '$misses', safe-mode entries '$entries' (expected 0)"
  [[ $erc -eq 0 ]] || fail "$tag" "recording differs from sim: $equal"
  if (( failures > before )); then
    echo "--- plant log ($tag)"; tail -n 20 "$plog"
    echo "--- controller log ($tag)"; tail -n 20 "$clog"
    echo "--- recorder log ($tag)"; tail -n 10 "$rlog"
  fi
}

# Realtime under computed torque: RBF-SMC keeps adapting while the plant holds the arm through
# the cut, and its wound-up torque on release can diverge the simulated arm (NaN) — a finding
# about the law in safe mode, not what this test checks.
RT_RUN_FILE="$WORK/run_computed_torque.yaml"
printf 'robot: %s\ncontroller: %s\nscenario: %s\ncontrol_period: 0.001\n' "$REPO/config/robots/two_link_paper.yaml" \
  "$REPO/config/controllers/computed_torque.yaml" "$REPO/config/scenarios/paper_nominal.yaml" >"$RT_RUN_FILE"
realtime_fault() {  # plant vendor, controller vendor, domain
  local pv=$1 cv=$2 dom=$3 tag="realtime $1-plant/$2-controller loss 5 % + 500 ms cut"
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log"
  set_loss 5
  ip netns exec "$NS_B" timeout "$FAULT_TIMEOUT" "$EXE" controller --run "$RT_RUN_FILE" --mode realtime \
    --dds "$cv" --domain "$dom" >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$cpid")
  cut_link "$plog" 1.5 &
  local cutpid=$!
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" plant --run "$RT_RUN_FILE" --mode realtime \
    --duration 4 --dds "$pv" --domain "$dom" --wait-for-readers 1 --stats "$stats" >"$plog" 2>&1
  local prc=$?
  wait "$cpid"; local crc=$?
  wait "$cutpid"
  BG=()
  set_loss 0
  local steps applied misses entries held
  steps=$(json_int "$stats" steps)
  applied=$(json_int "$stats" commands_applied)
  misses=$(json_int "$stats" deadline_misses)
  entries=$(json_int "$stats" safe_mode_entries)
  held=$(json_int "$stats" held_periods)
  echo "two_hosts [$tag] domain $dom: plant rc $prc, controller rc $crc; steps ${steps:-?}, commands applied" \
       "${applied:-?}, deadline misses ${misses:-?}, held periods ${held:--}, safe-mode entries ${entries:-?}"
  local before=$failures
  [[ $prc -eq 0 ]] || fail "$tag" "plant exit code $prc"
  (( ${misses:-0} >= 1 )) || fail "$tag" "no deadline miss counted through a 500 ms cut"
  (( ${entries:-0} >= 1 )) || fail "$tag" "no safe-mode entry through a 500 ms cut (grace window 10 ms)"
  # The cut is the last reason to enter safe mode; the plant must leave it once commands resume.
  local last_enter last_exit
  last_enter=$(grep -n "safe mode (" "$plog" | tail -1 | cut -d: -f1)
  last_exit=$(grep -n "safe mode left" "$plog" | tail -1 | cut -d: -f1)
  (( ${last_exit:-0} > ${last_enter:-0} )) || fail "$tag" "the plant did not leave safe mode after the cut"
  (( ${applied:-0} * 2 >= ${steps:-1} )) || fail "$tag" "commands applied in only ${applied:-0} of ${steps:-?} periods"
  if (( failures > before )); then
    echo "--- plant log ($tag)"; tail -n 30 "$plog"
    echo "--- controller log ($tag)"; tail -n 10 "$clog"
  fi
}

if ! command -v nft >/dev/null; then
  echo "two_hosts: SKIP lossy-link part: nftables 'nft' not installed (tools/setup.sh installs it)"
elif [[ -z "$EQUALS_SIM" || ! -x "$EQUALS_SIM" ]]; then
  fail "lossy link" "recording_equals_sim not given or not executable: '$EQUALS_SIM'"
else
  FAULT_TIMEOUT=90
  nft_both add table inet adaptarm_fault
  nft_both add chain inet adaptarm_fault in '{ type filter hook input priority 0 ; policy accept ; }'
  dom=$((DOMAIN + 3))
  for pair in "cyclonedds cyclonedds" "fastdds cyclonedds"; do
    read -r pv cv <<<"$pair"
    lockstep_fault "$pv" "$cv" "$dom" 1 0; dom=$((dom + 1))
    lockstep_fault "$pv" "$cv" "$dom" 5 0; dom=$((dom + 1))
    lockstep_fault "$pv" "$cv" "$dom" 0 1; dom=$((dom + 1))
    realtime_fault "$pv" "$cv" "$dom"; dom=$((dom + 1))
  done
fi

if (( failures > 0 )); then
  echo "two_hosts: $failures check(s) failed"
  exit 1
fi
echo "two_hosts: all pairings passed"
