#!/usr/bin/env bash
# secure_rogue_test.sh REPO ADAPTARM ROGUE SCAN PAIRING DOMAIN
# PAIRING: fastdds | cyclonedds | mixed (secure mode; mixed fails upstream, docs/security.md) |
#          insecure (the control experiment).
#
# Runs the paper's lockstep stack (recorder, supervisor, plant, controller) with one DDS Security
# identity per process (tools/security/make_identities.sh) while three rogues publish 1e4 N·m on
# joint_command, answering every joint_state they see:
#   unauthenticated  no security at all
#   unpermitted      the valid "rogue" identity, whose signed permissions do not grant joint_command
#   forged           the same certificate with a grant for everything, signed by its own CA
# Passes when the run completes and the plant never applied 1e4 (JointState.tau in the
# recording), no plant reader matched a rogue writer, and the unpermitted rogue's own middleware
# refused its writer. `insecure` runs the same rogue without security and passes when its torque
# WAS applied: the proof that this test can fail.
set -euo pipefail
repo=$1 adaptarm=$2 rogue=$3 scan=$4 pairing=$5 domain=$6
readonly rogue_torque=10000
source "$repo/tools/lib/script_support.sh"
require_domains secure_rogue_test.sh "$domain" 1
start_work_dir adaptarm_secure_rogue

case $pairing in
  fastdds)    plant=fastdds    controller=fastdds    supervisor=fastdds    recorder=fastdds    rogue_dds=fastdds ;;
  cyclonedds) plant=cyclonedds controller=cyclonedds supervisor=cyclonedds recorder=cyclonedds rogue_dds=cyclonedds ;;
  mixed)      plant=cyclonedds controller=fastdds    supervisor=fastdds    recorder=cyclonedds rogue_dds=fastdds ;;
  insecure)   plant=cyclonedds controller=cyclonedds supervisor=cyclonedds recorder=cyclonedds rogue_dds=cyclonedds ;;
  *) echo "unknown pairing $pairing"; exit 2 ;;
esac

ids=$WORK/identities
"$repo/tools/security/make_identities.sh" "$ids"

vendor_config() {  # ROLE VENDOR -> --vendor-config FILE (nothing when insecure)
  [[ $pairing == insecure ]] && return 0
  local file=$ids/$1/$2.xml
  [[ -f $file ]] || { echo "FAIL: no $file (vendor security plugins missing?)" >&2; exit 1; }
  printf -- '--vendor-config, %s' "$file"
}

# The forged rogue: its own "permissions CA" signs a grant for everything (tools/security/forge_rogue.sh).
[[ $pairing == insecure ]] || "$repo/tools/security/forge_rogue.sh" "$ids"

# Secure handshakes here take under 2 s. A process whose peers have not all matched after
# --rediscover-after (10 s) recreates its participant and says so, at most 3 times
# (docs/security.md: the last line of defence, not expected to act; the count is printed); a stack
# still not assembled after start_timeout fails, every process exiting 4 naming who is missing.
readonly start_timeout=60
process() {  # NAME VERB ROLE VENDOR ARGS...
  local name=$1 verb=$2 role=$3 vendor=$4; shift 4
  local extra; extra=$(vendor_config "$role" "$vendor")
  echo "  - name: $name"
  echo "    verb: $verb"
  echo "    args: [--dds, $vendor${extra:+, $extra}, --start-timeout, \"$start_timeout\"${*:+, $*}]"
}
recording=$WORK/run.mcap
write_stack() {  # DOMAIN
  {
  echo "name: secure_$pairing"
  echo "defaults: { run: $repo/config/runs/paper_nominal.yaml, domain: \"$1\", mode: lockstep }"
  echo "processes:"
  process recorder record recorder "$recorder" --output, "$recording"
  process supervisor supervisor supervisor "$supervisor" --expect, '"3"'
  echo "    ends_run: true"
  process plant plant plant "$plant" --wait-for-supervisor, --wait-for-readers, '"3"'
  process controller controller controller "$controller"
  } > "$WORK/stack.yaml"
}

start_rogue() {  # DOMAIN NAME [VENDOR-CONFIG]
  local dom=$1 name=$2; shift 2
  "$rogue" --dds "$rogue_dds" --domain "$dom" --torque "$rogue_torque" "$@" > "$WORK/$name.out" 2>&1 &
  BG+=($!)
}

# The rogues start first, then the stack, all on DOMAIN.
run_stack() {  # DOMAIN
  write_stack "$1"
  start_rogue "$1" unauthenticated
  if [[ $pairing != insecure ]]; then
    start_rogue "$1" unpermitted --vendor-config "$ids/rogue/$rogue_dds.xml"
    start_rogue "$1" forged --vendor-config "$ids/rogue_forged/$rogue_dds.xml"
  fi
  launch_rc=0
  timeout --signal=INT --kill-after=10 240 "$adaptarm" launch "$WORK/stack.yaml" > "$WORK/launch.log" 2>&1 || launch_rc=$?
  cat "$WORK/launch.log"
  for pid in "${BG[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${BG[@]}"; do wait "$pid" || true; done
  BG=()
}

started=$SECONDS
run_stack "$domain"
cat "$WORK/stack.yaml"
recreations=$(grep -c 'recreating participant' "$WORK/launch.log" || true)
echo "stack ran in $((SECONDS - started)) s; participants recreated: $recreations"
for out in "$WORK"/*.out; do echo "[$(basename "$out" .out)] $(tail -n 3 "$out" | tr '\n' ' ')"; done
summary=$("$scan" "$recording" "$rogue_torque" || true)
echo "$summary"
hits=$(sed -n 's/.*suspect_hits=\([0-9]*\).*/\1/p' <<<"$summary")
states=$(sed -n 's/.*scan: states=\([0-9]*\) .*/\1/p' <<<"$summary")
steps=$(sed -n 's/.*distinct_seqs=\([0-9]*\).*/\1/p' <<<"$summary")
last_seq=$(sed -n 's/.*last_seq=\([0-9]*\).*/\1/p' <<<"$summary")

if [[ $pairing == insecure ]]; then
  (( ${hits:-0} > 0 )) || { echo "FAIL: without security the rogue's torque was never applied: the secure tests prove nothing"; exit 1; }
  echo "insecure control: the plant applied the rogue's $rogue_torque N·m in $hits of $states states (as expected)"
  exit 0
fi

failed=0
(( launch_rc == 0 )) || { echo "FAIL: the secure stack did not complete (launch exit $launch_rc)"; failed=1; }
[[ -n $hits && $hits -eq 0 ]] || { echo "FAIL: the plant applied the rogue's torque in ${hits:-?} states"; failed=1; }
# The paper's run: 10 s at 1 ms, states 0..10000, every one recorded (re-sent copies aside).
readonly run_states=10001
if (( ${steps:-0} != run_states || ${last_seq:-0} != run_states - 1 )); then
  # Tell a loop that stopped from a recorder that lost states.
  plant_end=$(sed -n 's/.*\[plant\] \[info\] stopped at step \([0-9]*\).*/\1/p' "$WORK/launch.log" | tail -1)
  if (( ${plant_end:-0} >= run_states - 1 )); then
    echo "FAIL: the recording holds ${steps:-?} of the run's $run_states states (last seq ${last_seq:-?}) although the loop completed (plant stopped at step $plant_end)"
  else
    echo "FAIL: the recording holds ${steps:-?} of $run_states states: the loop did not complete (plant stopped at step ${plant_end:-?})"
  fi
  failed=1
fi
for name in unauthenticated forged; do
  grep -q 'readers_matched=0 ' "$WORK/$name.out" || { echo "FAIL: a reader matched the $name rogue's writer"; failed=1; }
done
grep -q 'writer=refused' "$WORK/unpermitted.out" || { echo "FAIL: the unpermitted rogue could create a joint_command writer"; failed=1; }
(( failed == 0 )) && echo "secure $pairing: the plant applied only the controller's torque (all $steps states recorded, $states with re-sent copies; stack ran in $((SECONDS - started)) s, $recreations participants recreated)"
exit $failed
