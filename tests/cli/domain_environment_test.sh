#!/usr/bin/env bash
# domain_environment_test.sh ADAPTARM REPO DOMAIN_A DOMAIN_B: ADAPTARM_DOMAIN_ID beside --domain, and
# `adaptarm param` against the processes of a lockstep stack (values with their units).
set -euo pipefail
exe=$1 repo=$2 domain_a=$3 domain_b=$4
source "$repo/tools/lib/script_support.sh"
require_domains domain_environment_test.sh "$domain_a" 1
require_domains domain_environment_test.sh "$domain_b" 1
start_work_dir adaptarm_domain_env
partition=domain_env_$$
run=$repo/config/runs/paper_nominal.yaml
expect_exit() {  # CODE MESSAGE_OR_EMPTY COMMAND...: exit code and, if given, stderr containing MESSAGE
  local code=$1 message=$2 rc=0
  shift 2
  "$@" > "$WORK/out" 2> "$WORK/err" || rc=$?
  if [[ $rc -ne $code ]] || { [[ -n $message ]] && ! grep -qF -- "$message" "$WORK/err"; }; then
    cat "$WORK/out" "$WORK/err"; echo "FAIL: expected exit $code${message:+ and '$message'} from: $*"; exit 1
  fi
}
# An answerless `param list` (exit 2) creates a participant and says nothing else.
list=("$exe" param list controller --dds inmemory --timeout 0.2)
for bad in abc 300 -1 " 7" 7x 1e2; do
  expect_exit 1 "ADAPTARM_DOMAIN_ID='$bad'" env ADAPTARM_DOMAIN_ID="$bad" "${list[@]}"
done
echo "invalid ADAPTARM_DOMAIN_ID values refused, naming the variable and the value: OK"
expect_exit 2 "" env ADAPTARM_DOMAIN_ID=abc "${list[@]}" --domain 3
expect_exit 2 "" env ADAPTARM_DOMAIN_ID= "${list[@]}"
expect_exit 1 "ADAPTARM_DOMAIN_ID='abc'" env ADAPTARM_DOMAIN_ID=abc "$exe" launch "$repo/config/stacks/paper_lockstep.yaml"
echo "--domain wins over ADAPTARM_DOMAIN_ID; empty = unset: OK"

# A controller on $ADAPTARM_DOMAIN_ID answers `param list --domain` of that domain, not another.
answers() {  # DOMAIN: the controller's parameter set within 30 s
  "$exe" param list controller --dds cyclonedds --domain "$1" --partition "$partition" --timeout 30
}
ADAPTARM_DOMAIN_ID=$domain_a "$exe" controller --run "$run" --dds cyclonedds --partition "$partition" \
  > "$WORK/controller.log" 2>&1 &
BG+=($!)
answers "$domain_a" > "$WORK/list" || true
grep -q "^  K = " "$WORK/list" || { cat "$WORK/controller.log"; echo "FAIL: no controller on domain $domain_a"; exit 1; }
expect_exit 2 "no answer" "$exe" param list controller --dds cyclonedds --domain "$domain_b" --partition "$partition" --timeout 2
echo "a process on ADAPTARM_DOMAIN_ID=$domain_a: OK"

# The same lockstep stack, assembling (its roster names a recorder that never comes, so nothing
# runs and every process stays): each target's parameters reach `adaptarm param` with their units.
stack=(--dds cyclonedds --domain "$domain_a" --partition "$partition")
for role in plant supervisor; do
  "$exe" "$role" --run "$run" "${stack[@]}" --roster plant,controller,supervisor,recorder > "$WORK/$role.log" 2>&1 &
  BG+=($!)
done
param() {  # what the processes logged, when a target does not answer
  local rc=0
  "$exe" param "$@" "${stack[@]}" --timeout 30 || rc=$?
  if [[ $rc -ge 2 ]]; then tail -n 20 "$WORK"/*.log >&2; echo "FAIL: adaptarm param $* (exit $rc)" >&2; exit 1; fi
  return $rc
}
expect_line() {  # LINE FILE: FILE has exactly this line
  grep -qxF -- "$1" "$2" || { cat "$2" "$WORK"/*.log; echo "FAIL: no line '$1'"; exit 1; }
}
grep -qE '^  K = \[[0-9., ]+\] N·m·s/rad$' "$WORK/list" || { cat "$WORK/list"; echo "FAIL: K without units"; exit 1; }
expect_line "  lambda = [5, 5] 1/s" "$WORK/list"
expect_line "  freeze_adaptation = [0]" "$WORK/list"
param get plant deadline_grace > "$WORK/grace"
expect_line "  deadline_grace = [0.01] s" "$WORK/grace"
param list plant > "$WORK/plant"
grep -qE '^  damping = \[[0-9.e+-]+\] N·m·s/rad$' "$WORK/plant" || { cat "$WORK/plant"; echo "FAIL: damping without units"; exit 1; }
param list supervisor > "$WORK/supervisor"
grep -qE '^  velocity_limit = \[[0-9.e+, -]+\] rad/s$' "$WORK/supervisor" || { cat "$WORK/supervisor"; echo "FAIL: velocity_limit without units"; exit 1; }
expect_line "  estop = [0]" "$WORK/supervisor"
rc=0; param set controller K -1 > "$WORK/refused" || rc=$?
[[ $rc -eq 1 ]] || { cat "$WORK/refused"; echo "FAIL: K = -1 not refused (exit $rc)"; exit 1; }
expect_line "refused: K = [-1]: must be > 0 (N·m·s/rad)" "$WORK/refused"
for pid in "${BG[@]}"; do kill "$pid"; wait "$pid" 2>/dev/null || true; done; BG=()
echo "parameters of a lockstep stack with their units (controller, plant, supervisor): OK"

# launch: $ADAPTARM_DOMAIN_ID replaces the stack file's domain (--set domain=N would replace both).
cat > "$WORK/stack.yaml" <<YAML
name: domain_env
defaults: { run: $run, domain: "0", partition: $partition, dds: cyclonedds }
processes:
  - { name: controller, verb: controller }
YAML
ADAPTARM_DOMAIN_ID=$domain_b "$exe" launch "$WORK/stack.yaml" > "$WORK/launch.log" 2>&1 &
BG+=($!)
answers "$domain_b" | grep -q "^  K = " || { cat "$WORK/launch.log"; echo "FAIL: launch did not use domain $domain_b"; exit 1; }
echo "launch on ADAPTARM_DOMAIN_ID=$domain_b: OK"
