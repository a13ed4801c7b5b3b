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
# qdiscs): random loss on each veth end's input, and a cut (drop all) of 500 ms. Every drop rule
# has an nftables counter, so each run asserts that the fault happened: the loss rules dropped
# between a third of and three times their share of the packets the veth ends received, the cut
# rule dropped packets (in both namespaces in lockstep, where the controller re-sends on silence;
# in B in realtime, where it only answers states), and the cut lay inside the plant's stepping window
# (placed by traffic: once the plant's end has received 1000 packets, mostly commands, so the loop
# is closed; checked against the plant's "starting"/"first joint_command"/"run over"/"stopped" log lines). With the
# recorder beside the plant in A, for Cyclone/Cyclone and Fast plant/Cyclone controller:
#   * lockstep with 1 % loss, 5 % loss, and a 500 ms cut mid-run: the plant exits 0 (it did not
#     deviate: no deadline miss, no safe mode), its re-send path ran (stats states_resent >= 1;
#     a loaded machine also re-sends without loss: the rule counters prove the drops), and every recorded
#     state equals `adaptarm sim` bit for bit (recording_equals_sim); the rate against the
#     lossless run is printed, not asserted (wall time);
#   * realtime with 5 % loss and a 500 ms cut: the plant exits 0; it was in safe mode during the
#     cut (its log lines place it there: a stall elsewhere does not satisfy it) and left it after
#     the cut by itself; it counted at least a deadline miss per two deadlines of the cut
#     (the vendors signal one per deadline, 3 ms, with no sample); and it applied a command in
#     at least half of the periods outside the cut (each stall of this VM past grace +
#     deadline, 13 ms, also brakes the arm until commands resume), not counting the periods
#     before its first command (a discovery gap, stats periods_before_first_command).
# Then discovery without multicast: multicast off on both veth ends and dropped (counted) by
# nftables; the default configs do not assemble (control), the peer templates of config/qos/
# (cyclonedds_peers.xml, fastdds_peers.xml) run every pairing as above.
# Exit 77 (skip) when network namespaces cannot be created (no CAP_SYS_ADMIN / CAP_NET_ADMIN) or
# nft is missing (tools/setup.sh installs nftables); CI refuses the skip (tests/required_tests.txt).
# Any failing setup command (ip, nft) fails the test (set -e).
set -euo pipefail

EXE=${1:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
REPO=${2:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
DOMAIN=${3:?usage: two_hosts_test.sh ADAPTARM_EXE REPO_DIR DOMAIN}
EQUALS_SIM=${4:-}
source "$REPO/tools/lib/script_support.sh"
require_domains two_hosts_test.sh "$DOMAIN" 16  # DOMAIN..DOMAIN+15: pairings, faults, no multicast
RUN_FILE="$REPO/config/runs/paper_nominal.yaml"
STEPS=2000  # --duration 2 at the run file's 1 ms period
PROC_TIMEOUT=35

[[ -x "$EXE" ]] || { echo "two_hosts: $EXE is not executable" >&2; exit 1; }
[[ -f "$RUN_FILE" ]] || { echo "two_hosts: $RUN_FILE not found" >&2; exit 1; }
[[ -n "$EQUALS_SIM" && -x "$EQUALS_SIM" ]] || { echo "two_hosts: recording_equals_sim not given or not executable: '$EQUALS_SIM'" >&2; exit 1; }
command -v ip >/dev/null || { echo "two_hosts: SKIP: iproute2 'ip' not installed"; exit 77; }
command -v nft >/dev/null || { echo "two_hosts: SKIP: nftables 'nft' not installed (tools/setup.sh installs it)"; exit 77; }

NS_A="adaptarm_a_$$"
NS_B="adaptarm_b_$$"
VETH_A="aa$$"   # interface names <= 15 characters
VETH_B="ab$$"
NET="10.0.$(( $$ % 250 + 1 ))"
start_work_dir adaptarm_netns
cleanup_more() {  # after the background processes are stopped
  # Deleting a namespace destroys the veth end inside it (and so the pair).
  ip netns del "$NS_A" 2>/dev/null || true
  ip netns del "$NS_B" 2>/dev/null || true
  ip link del "$VETH_A" 2>/dev/null || true  # only if setup failed before moving it
}

if ! ip netns add "$NS_A" 2>"$WORK/netns.err"; then
  echo "two_hosts: SKIP: cannot create a network namespace ($(cat "$WORK/netns.err")); needs root / CAP_SYS_ADMIN"
  exit 77
fi
ip netns add "$NS_B"
join_namespaces "$NS_A" "$NS_B" "$VETH_A" "$VETH_B" "$NET"
echo "two_hosts: $NS_A ($VETH_A $NET.1) <-> $NS_B ($VETH_B $NET.2)"
ip -n "$NS_A" link show "$VETH_A" | head -1

# Packet counters of a veth end: "rx tx".
counters() {  # ns dev
  ip -n "$1" -s link show "$2" | awk '/RX:/ {getline; rx=$2} /TX:/ {getline; tx=$2} END {print rx, tx}'
}
rx_packets() { local c; read -r -a c <<<"$(counters "$1" "$2")"; echo "${c[0]}"; }
json_int() {  # file key (empty when the file or the key is absent)
  [[ -s "$1" ]] || return 0
  sed -n "s/^ *\"$2\": *\([0-9]*\).*/\1/p" "$1" | head -1
}
# Wall time as the logs stamp it, ms since midnight ("[hh:mm:ss.sss]", log_ms).
clock_ms() { date +'%H %M %S.%N' | awk '{printf "%.0f\n", ($1 * 3600 + $2 * 60 + $3) * 1000}'; }
# b - a in ms across midnight.
ms_between() { echo $(( ($2 - $1 + 86400000) % 86400000 )); }

failures=0
fail() { echo "two_hosts: FAIL [$1]: $2"; failures=$((failures + 1)); }

pairing() {  # plant vendor, controller vendor, domain [plant's vendor config, controller's]
  local pv=$1 cv=$2 dom=$3 tag="$1-plant/$2-controller${4:+ (peers, no multicast)}"
  local pconfig=() cconfig=()
  [[ -z ${4:-} ]] || pconfig=(--vendor-config "$4")
  [[ -z ${5:-} ]] || cconfig=(--vendor-config "$5")
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log"
  local before_a before_b after_a after_b
  read -r -a before_a <<<"$(counters "$NS_A" "$VETH_A")"
  read -r -a before_b <<<"$(counters "$NS_B" "$VETH_B")"

  ip netns exec "$NS_B" timeout "$PROC_TIMEOUT" "$EXE" controller --run "$RUN_FILE" --mode lockstep \
    --dds "$cv" --domain "$dom" "${cconfig[@]}" >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$cpid")
  ip netns exec "$NS_A" timeout "$PROC_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep --duration 2 \
    --dds "$pv" --domain "$dom" --wait-for-readers 1 --stats "$stats" "${pconfig[@]}" >"$plog" 2>&1 &
  local ppid=$!
  BG+=("$ppid")
  local prc=0 crc=0
  wait "$ppid" || prc=$?
  wait "$cpid" || crc=$?
  BG=()

  read -r -a after_a <<<"$(counters "$NS_A" "$VETH_A")"
  read -r -a after_b <<<"$(counters "$NS_B" "$VETH_B")"
  local a_tx=$((after_a[1] - before_a[1])) a_rx=$((after_a[0] - before_a[0]))
  local b_tx=$((after_b[1] - before_b[1])) b_rx=$((after_b[0] - before_b[0]))

  local applied misses
  applied=$(json_int "$stats" commands_applied)
  misses=$(json_int "$stats" deadline_misses)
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
  t0=$(log_ms "$1" "starting at t = 0" || true)
  t1=$(log_ms "$1" "run over at step" || true)
  [[ -n "$t0" && -n "$t1" ]] || { echo "?"; return; }
  awk -v s="$2" -v d="$(ms_between "$t0" "$t1")" 'BEGIN { if (d < 1) d = 1; printf "%.0f\n", s / (d / 1000) }'
}

pairing cyclonedds cyclonedds "$DOMAIN"
LOSSLESS_RATE[cyclonedds-cyclonedds]=$(stepping_rate "$WORK/plant_$DOMAIN.log" "$STEPS")
pairing fastdds fastdds "$((DOMAIN + 1))"
pairing fastdds cyclonedds "$((DOMAIN + 2))"
LOSSLESS_RATE[fastdds-cyclonedds]=$(stepping_rate "$WORK/plant_$((DOMAIN + 2)).log" "$STEPS")

# --- a lossy link ------------------------------------------------------------------------------
nft_both() {  # nft arguments, run in both namespaces
  ip netns exec "$NS_A" nft "$@"
  ip netns exec "$NS_B" nft "$@"
}
# Packets dropped so far by the rules of the fault chain in NS whose text matches PATTERN.
dropped() {  # ns pattern
  ip netns exec "$1" nft list chain inet adaptarm_fault in |
    awk -v p="$2" '$0 ~ p && /counter packets/ { for (i = 1; i < NF; ++i) if ($i == "packets") n += $(i + 1) } END { print n + 0 }'
}
set_loss() {  # percent (0: none)
  nft_both flush chain inet adaptarm_fault in
  (( $1 > 0 )) || return 0
  ip netns exec "$NS_A" nft add rule inet adaptarm_fault in iifname "$VETH_A" numgen random mod 100 lt "$1" counter drop
  ip netns exec "$NS_B" nft add rule inet adaptarm_fault in iifname "$VETH_B" numgen random mod 100 lt "$1" counter drop
}
# The loss rules dropped their share of what each veth end received since RX_A0/RX_B0 (within
# a factor of three: a binomial count of thousands of packets is far inside it).
check_loss() {  # tag, percent, rx of A before, rx of B before
  local tag=$1 loss=$2 ns dev rx0 rx drops
  for side in "$NS_A $VETH_A $3" "$NS_B $VETH_B $4"; do
    read -r ns dev rx0 <<<"$side"
    rx=$(( $(rx_packets "$ns" "$dev") - rx0 ))
    drops=$(dropped "$ns" numgen)
    echo "two_hosts [$tag] $dev: $drops of $rx received packets dropped by the loss rule"
    (( drops * 300 >= rx * loss && drops * 100 <= rx * loss * 3 && drops > 0 )) ||
      fail "$tag" "$dev: the $loss % loss rule dropped $drops of $rx packets"
  done
}
# Drops everything on both veth ends for 0.5 s, once the plant's end has received $2 packets
# more than $1: the loop is closed (commands arrive at one a step; discovery and ACKNACKs add a
# few dozen). Counting the states the controller's end receives would not do: a Cyclone reader
# reported matched to a Fast writer drops its data until it has matched the writer too, and under
# 5 % loss that gap lasted 2.2 s once, so the cut fell before the first command. Writes
# "cut_on_ms cut_off_ms drops_in_A drops_in_B" to $3. Bounded: 60 s for the traffic to come.
# The drop rules count into the named counter "cut" (read after they are gone, so the cut
# lasts its 0.5 s plus two nft calls, not the reading).
CUT_MS=500
cut_link() {  # rx of A at the run's start, packets, result file
  local i
  for ((i = 0; i < 6000; i++)); do
    (( $(rx_packets "$NS_A" "$VETH_A") - $1 >= $2 )) && break
    sleep 0.01  # polling the traffic counter (the condition), not a guess at timing
  done
  (( i < 6000 )) || { echo "two_hosts: the run never reached $2 packets: no cut" >&2; return 1; }
  nft_both reset counter inet adaptarm_fault cut >/dev/null
  local handle_a handle_b on off drops_a drops_b
  handle_a=$(ip netns exec "$NS_A" nft --echo --handle add rule inet adaptarm_fault in iifname "$VETH_A" counter name cut drop |
             sed -n 's/.*# handle \([0-9]*\).*/\1/p')
  handle_b=$(ip netns exec "$NS_B" nft --echo --handle add rule inet adaptarm_fault in iifname "$VETH_B" counter name cut drop |
             sed -n 's/.*# handle \([0-9]*\).*/\1/p')
  on=$(clock_ms)
  sleep "$((CUT_MS / 1000)).$((CUT_MS % 1000))"  # the fault's length
  ip netns exec "$NS_A" nft delete rule inet adaptarm_fault in handle "$handle_a"
  ip netns exec "$NS_B" nft delete rule inet adaptarm_fault in handle "$handle_b"
  off=$(clock_ms)
  drops_a=$(ip netns exec "$NS_A" nft list counter inet adaptarm_fault cut | sed -n 's/.*packets \([0-9]*\).*/\1/p')
  drops_b=$(ip netns exec "$NS_B" nft list counter inet adaptarm_fault cut | sed -n 's/.*packets \([0-9]*\).*/\1/p')
  echo "$on $off $drops_a $drops_b" >"$3"
  echo "two_hosts: link cut for $(ms_between "$on" "$off") ms ($drops_a packets dropped in A, $drops_b in B)"
}
# The cut (its result file) dropped packets and lay inside the plant's stepping window: after its
# first step, before its end line. Prints the cut's "on off" (ms). B (the controller's end) always
# loses states; A loses packets only where the controller has something to send through a cut:
# in lockstep it re-sends its last answer on silence ("both"), in realtime it only answers states
# and may send nothing at all for the cut's 0.5 s ("b": seen, 0 in A and 509 in B).
check_cut() {  # tag, result file, plant log, plant's end line, both|b
  local tag=$1 on off da db t0 t1
  if [[ ! -s $2 ]]; then fail "$tag" "the link was not cut"; return; fi
  read -r on off da db <"$2"
  if [[ $5 == both ]]; then
    (( da > 0 && db > 0 )) || fail "$tag" "the cut dropped $da packets in A and $db in B (expected some in both)"
  else
    (( db > 0 )) || fail "$tag" "the cut dropped $db packets in B (expected the states of the cut)"
  fi
  t0=$(log_ms "$3" "starting at t = 0" || true)
  t1=$(log_ms "$3" "$4" || true)
  if [[ -z "$t0" || -z "$t1" ]]; then fail "$tag" "no 'starting at t = 0' or '$4' line in the plant log"; return; fi
  local run=$(ms_between "$t0" "$t1") cut_on=$(ms_between "$t0" "$on") cut_off=$(ms_between "$t0" "$off")
  echo "two_hosts [$tag] cut from $cut_on to $cut_off ms of a $run ms stepping window"
  (( cut_on < run && cut_off < run && cut_on <= cut_off )) ||
    fail "$tag" "the cut ($cut_on..$cut_off ms) is not inside the plant's stepping window (0..$run ms)"
}

FAULT_DURATION=3  # s of scenario: 3000 lockstep steps
FAULT_STEPS=3000
lockstep_fault() {  # plant vendor, controller vendor, domain, loss %, cut (0/1)
  local pv=$1 cv=$2 dom=$3 loss=$4 cut=$5 tag="lockstep $1-plant/$2-controller loss $4 % cut $5"
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log"
  local rec="$WORK/rec_$dom.mcap" rlog="$WORK/recorder_$dom.log" cutres="$WORK/cut_$dom"
  set_loss "$loss"
  local rx_a0 rx_b0
  rx_a0=$(rx_packets "$NS_A" "$VETH_A")
  rx_b0=$(rx_packets "$NS_B" "$VETH_B")
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" record --run "$RUN_FILE" --mode lockstep --dds "$pv" \
    --domain "$dom" -o "$rec" >"$rlog" 2>&1 &
  local rpid=$!
  ip netns exec "$NS_B" timeout "$FAULT_TIMEOUT" "$EXE" controller --run "$RUN_FILE" --mode lockstep \
    --dds "$cv" --domain "$dom" --wait-for-readers 2 >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$rpid" "$cpid")
  local cutpid=""
  if (( cut )); then cut_link "$rx_a0" 1000 "$cutres" & cutpid=$!; BG+=("$cutpid"); fi
  local prc=0 crc=0 rrc=0 cutrc=0
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep \
    --duration "$FAULT_DURATION" --dds "$pv" --domain "$dom" --wait-for-readers 2 --wait-for-truth-readers 1 \
    --stats "$stats" >"$plog" 2>&1 || prc=$?
  wait "$cpid" || crc=$?
  wait "$rpid" || rrc=$?
  [[ -z "$cutpid" ]] || wait "$cutpid" || cutrc=$?
  BG=()
  local before=$failures
  (( loss == 0 )) || check_loss "$tag" "$loss" "$rx_a0" "$rx_b0"
  set_loss 0
  [[ $cutrc -eq 0 ]] || fail "$tag" "cutting the link failed (rc $cutrc)"
  (( ! cut )) || check_cut "$tag" "$cutres" "$plog" "run over at step" both
  local equal erc=0 misses entries resent rate ref
  equal=$("$EQUALS_SIM" "$RUN_FILE" "$rec" "$FAULT_DURATION" 2>&1) || erc=$?
  misses=$(json_int "$stats" deadline_misses)
  entries=$(json_int "$stats" safe_mode_entries)
  resent=$(json_int "$stats" states_resent)
  rate=$(stepping_rate "$plog" "$FAULT_STEPS")
  ref=${LOSSLESS_RATE[$pv-$cv]:-?}
  echo "two_hosts [$tag] domain $dom: plant rc $prc, controller rc $crc, recorder rc $rrc;" \
       "deadline misses ${misses:-?}, safe-mode entries ${entries:-?}, states re-sent ${resent:-?};" \
       "$rate steps/s (lossless $ref/s," \
       "$(awk -v a="$rate" -v b="$ref" 'BEGIN { if (a + 0 > 0 && b + 0 > 0) printf "%.0f %%", 100 * a / b; else print "?" }'));" \
       "vs sim: $equal"
  [[ $prc -eq 0 ]] || fail "$tag" "plant exit code $prc (a lockstep run that deviated exits non-zero)"
  [[ $crc -eq 0 ]] || fail "$tag" "controller exit code $crc"
  [[ $rrc -eq 0 ]] || fail "$tag" "recorder exit code $rrc"
  [[ "$misses" == "0" && "$entries" == "0" ]] || fail "$tag" "deadline misses '$misses', safe-mode entries '$entries' (expected 0)"
  (( ${resent:-0} >= 1 )) || fail "$tag" "states re-sent '${resent}': the loop never had to recover from a lost sample"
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
RT_DEADLINE_MS=3  # joint_command's deadline, 3 periods (SPEC §4)
RT_DURATION=8  # s
realtime_fault() {  # plant vendor, controller vendor, domain
  local pv=$1 cv=$2 dom=$3 tag="realtime $1-plant/$2-controller loss 5 % + 500 ms cut"
  local stats="$WORK/stats_$dom.json" plog="$WORK/plant_$dom.log" clog="$WORK/controller_$dom.log" cutres="$WORK/cut_$dom"
  set_loss 5
  local rx_a0 rx_b0
  rx_a0=$(rx_packets "$NS_A" "$VETH_A")
  rx_b0=$(rx_packets "$NS_B" "$VETH_B")
  ip netns exec "$NS_B" timeout "$FAULT_TIMEOUT" "$EXE" controller --run "$RT_RUN_FILE" --mode realtime \
    --dds "$cv" --domain "$dom" >"$clog" 2>&1 &
  local cpid=$!
  BG+=("$cpid")
  # 1000 commands into A: about 1 s after the first command of the 8 s run, which leaves the
  # plant seconds to recover after the cut even when a discovery gap delays the first command by
  # seconds and nft calls under load stretch the cut to a second or more.
  cut_link "$rx_a0" 1000 "$cutres" &
  local cutpid=$!
  BG+=("$cutpid")
  local prc=0 crc=0 cutrc=0
  ip netns exec "$NS_A" timeout "$FAULT_TIMEOUT" "$EXE" plant --run "$RT_RUN_FILE" --mode realtime \
    --duration "$RT_DURATION" --dds "$pv" --domain "$dom" --wait-for-readers 1 --stats "$stats" >"$plog" 2>&1 || prc=$?
  wait "$cpid" || crc=$?
  wait "$cutpid" || cutrc=$?
  BG=()
  local before=$failures
  check_loss "$tag" 5 "$rx_a0" "$rx_b0"
  set_loss 0
  [[ $cutrc -eq 0 ]] || fail "$tag" "cutting the link failed (rc $cutrc)"
  check_cut "$tag" "$cutres" "$plog" "stopped at step" b
  local steps applied misses entries held unheard
  steps=$(json_int "$stats" steps)
  unheard=$(json_int "$stats" periods_before_first_command)
  applied=$(json_int "$stats" commands_applied)
  misses=$(json_int "$stats" deadline_misses)
  entries=$(json_int "$stats" safe_mode_entries)
  held=$(json_int "$stats" held_periods)
  echo "two_hosts [$tag] domain $dom: plant rc $prc, controller rc $crc; steps ${steps:-?}, commands applied" \
       "${applied:-?}, deadline misses ${misses:-?}, held periods ${held:--}, safe-mode entries ${entries:-?}," \
       "periods before the first command ${unheard:-?}"
  [[ $prc -eq 0 ]] || fail "$tag" "plant exit code $prc"
  # One miss per two deadlines of the cut at least (each vendor signals one per deadline).
  local min_misses=$(( CUT_MS / RT_DEADLINE_MS / 2 ))
  (( ${misses:-0} >= min_misses )) || fail "$tag" "$misses deadline misses counted through a $CUT_MS ms cut (expected >= $min_misses)"
  (( ${entries:-0} >= 1 )) || fail "$tag" "no safe-mode entry through a 500 ms cut (grace window 10 ms)"
  # The arm was braked during the cut: in safe mode at some time of the cut's window, by an
  # entry logged inside it or one before it not yet left (a stall just before the cut may have
  # braked it first). A stall elsewhere in the run does not satisfy this.
  if [[ -s $cutres ]]; then
    local on off line t braked=0 in_cut=0 first
    read -r on off _ <"$cutres"
    # The cut came after the first command: it interrupted a closed loop.
    first=$(log_ms "$plog" "first joint_command at step" || true)
    if [[ -z "$first" ]]; then
      fail "$tag" "no 'first joint_command' line in the plant log"
    elif (( $(ms_between "$first" "$on") > 43200000 )); then
      fail "$tag" "the cut began before the plant's first command"
    fi
    while read -r line; do
      t=$(sed -n 's/^\[\([0-9]*\):\([0-9]*\):\([0-9.]*\)\].*/\1 \2 \3/p' <<<"$line" |
          awk '{printf "%.0f\n", ($1 * 3600 + $2 * 60 + $3) * 1000}')
      [[ -n "$t" ]] || continue
      if (( $(ms_between "$on" "$t") <= $(ms_between "$on" "$off") )); then  # inside the cut
        [[ $line == *"safe mode ("* ]] && in_cut=1
      elif (( $(ms_between "$t" "$on") < 43200000 )); then  # before the cut: the last state wins
        [[ $line == *"safe mode ("* ]] && braked=1 || braked=0
      fi
    done < <(grep -e "safe mode (" -e "safe mode left" "$plog" || true)
    (( in_cut || braked )) || fail "$tag" "the plant was not in safe mode during the cut ($on..$off ms since midnight)"
  fi
  # The cut is the last reason to enter safe mode; the plant must leave it once commands resume.
  local last_enter last_exit
  last_enter=$(grep -n "safe mode (" "$plog" | tail -1 | cut -d: -f1 || true)
  last_exit=$(grep -n "safe mode left" "$plog" | tail -1 | cut -d: -f1 || true)
  (( ${last_exit:-0} > ${last_enter:-0} )) || fail "$tag" "the plant did not leave safe mode after the cut"
  # Commands applied in at least half of the periods outside the cut: loss alone brakes
  # nothing (ten lost commands in a row at 5 % never happen), but each stall of this VM past
  # grace + deadline (13 ms) brakes the arm until commands resume, and at a load of 16 on the 2
  # cores (other builds) that took up to half the run; alone it is a few percent.
  local floor=$(( (${steps:-0} - ${unheard:-0} - CUT_MS) / 2 ))
  (( ${applied:-0} >= floor && floor > 0 )) ||
    fail "$tag" "commands applied in ${applied:-0} of ${steps:-?} periods (expected >= $floor: half of those outside the cut)"
  if (( failures > before )); then
    echo "--- plant log ($tag)"; tail -n 30 "$plog"
    echo "--- controller log ($tag)"; tail -n 10 "$clog"
  fi
}

FAULT_TIMEOUT=90
nft_both add table inet adaptarm_fault
nft_both add chain inet adaptarm_fault in '{ type filter hook input priority 0 ; policy accept ; }'
nft_both add counter inet adaptarm_fault cut
dom=$((DOMAIN + 3))
for pair in "cyclonedds cyclonedds" "fastdds cyclonedds"; do
  read -r pv cv <<<"$pair"
  lockstep_fault "$pv" "$cv" "$dom" 1 0; dom=$((dom + 1))
  lockstep_fault "$pv" "$cv" "$dom" 5 0; dom=$((dom + 1))
  lockstep_fault "$pv" "$cv" "$dom" 0 1; dom=$((dom + 1))
  realtime_fault "$pv" "$cv" "$dom"; dom=$((dom + 1))
done

# --- discovery without multicast ---------------------------------------------------------------
# Multicast off on both veth ends and every multicast packet dropped at their input: with the
# default configs the two sides never meet (the plant gives up: exit 4, "did not assemble");
# with the peer templates of
# config/qos/ (PEER_A/PEER_B = the two addresses) each pairing runs as over multicast.
nft_both flush chain inet adaptarm_fault in
ip netns exec "$NS_A" nft add rule inet adaptarm_fault in iifname "$VETH_A" meta pkttype multicast counter drop
ip netns exec "$NS_B" nft add rule inet adaptarm_fault in iifname "$VETH_B" meta pkttype multicast counter drop
ip -n "$NS_A" link set "$VETH_A" multicast off
ip -n "$NS_B" link set "$VETH_B" multicast off
for vendor in cyclonedds fastdds; do
  sed -e "s/PEER_A/$NET.1/" -e "s/PEER_B/$NET.2/" "$REPO/config/qos/${vendor}_peers.xml" >"$WORK/${vendor}_peers.xml"
done
dom=$((dom + 1))
ip netns exec "$NS_B" timeout "$PROC_TIMEOUT" "$EXE" controller --run "$RUN_FILE" --mode lockstep --dds cyclonedds \
  --domain "$dom" --start-timeout 5 >"$WORK/controller_$dom.log" 2>&1 &
BG+=($!)
rc=0
ip netns exec "$NS_A" timeout "$PROC_TIMEOUT" "$EXE" plant --run "$RUN_FILE" --mode lockstep --duration 2 --dds cyclonedds \
  --domain "$dom" --wait-for-readers 1 --start-timeout 5 >"$WORK/plant_$dom.log" 2>&1 || rc=$?
for p in "${BG[@]}"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done; BG=()
echo "two_hosts [no multicast, default config] domain $dom: plant rc $rc (4: did not assemble)"
[[ $rc -eq 4 ]] || { fail "no multicast" "the default configs met without multicast (plant rc $rc): the test cannot tell"; tail -n 5 "$WORK/plant_$dom.log"; }
dom=$((dom + 1))
pairing cyclonedds cyclonedds "$dom" "$WORK/cyclonedds_peers.xml" "$WORK/cyclonedds_peers.xml"; dom=$((dom + 1))
pairing fastdds fastdds "$dom" "$WORK/fastdds_peers.xml" "$WORK/fastdds_peers.xml"; dom=$((dom + 1))
pairing fastdds cyclonedds "$dom" "$WORK/fastdds_peers.xml" "$WORK/cyclonedds_peers.xml"; dom=$((dom + 1))
echo "two_hosts: multicast dropped by the rule: $(dropped "$NS_A" multicast) packets in A, $(dropped "$NS_B" multicast) in B"

if (( failures > 0 )); then
  echo "two_hosts: $failures check(s) failed"
  exit 1
fi
echo "two_hosts: all pairings passed"
