#!/usr/bin/env bash
# domain_environment_test.sh ADAPTARM REPO DOMAIN_A DOMAIN_B: ADAPTARM_DOMAIN_ID beside --domain.
set -euo pipefail
exe=$1 repo=$2 domain_a=$3 domain_b=$4
source "$repo/tools/lib/script_support.sh"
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
answers "$domain_a" | grep -q "^  K = " || { cat "$WORK/controller.log"; echo "FAIL: no controller on domain $domain_a"; exit 1; }
expect_exit 2 "no answer" "$exe" param list controller --dds cyclonedds --domain "$domain_b" --partition "$partition" --timeout 2
kill "${BG[0]}"; wait "${BG[0]}" 2>/dev/null || true; BG=()
echo "a process on ADAPTARM_DOMAIN_ID=$domain_a: OK"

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
