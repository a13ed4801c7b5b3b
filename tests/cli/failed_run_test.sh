#!/bin/sh
# SPEC §11: a run that breaks a safety limit is a failed run. `adaptarm sim`, `adaptarm launch` and
# `adaptarm demo` exit 2 and say which controller, case and limit; `adaptarm report` (through the
# demo) marks the run in its table.
# usage: failed_run_test.sh ADAPTARM CONFIG_DIR DOMAIN
set -eu
exe=$1 config=$2 domain=$3
dir=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$dir"' EXIT
cd "$dir"

# The paper arm with a velocity limit the sine (q̇_d = 0.5 sin t) must cross at 0.64 s. It starts on
# the reference: a start error's first-step kick e-stopped at step 1, and a one-step recording has no
# sample period for the report (seen once in a clean-clone .ci/run).
cat > tight.yaml <<YAML
name: two_link_tight
model: two_link_paper
two_link: { m1: 3.0, m2: 2.0, l1: 0.8, l2: 1.0, g: 10.0 }
friction: { coulomb: 0.5, viscous: 0.0 }
safety: { torque: 500.0, velocity: 0.3, tracking_error: 2.0 }
YAML
cat > short.yaml <<YAML
name: short_sine
duration: 2.0
initial: { q: [-0.5, -0.5], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0, phase: -1.5707963 }
metrics: { window_start: 1.0 }
YAML
cat > tight_run.yaml <<YAML
robot: $dir/tight.yaml
controller: $config/controllers/pd_robust.yaml
scenario: $dir/short.yaml
YAML

expect() {  # expect CODE FILE TEXT: the command's exit code and a line of its output
  if [ "$1" != "$rc" ]; then echo "FAIL: $step exited $rc, expected $1"; cat "$2"; exit 1; fi
  if ! grep -qF -- "$3" "$2"; then echo "FAIL: $step: no '$3' in its output:"; cat "$2"; exit 1; fi
}

step=sim
rc=0; "$exe" sim tight_run.yaml > sim.out 2>&1 || rc=$?
expect 2 sim.out "adaptarm sim: FAILED: pd_robust on short_sine (two_link_tight): e-stop at step"
expect 2 sim.out "velocity limit on joint"

step=launch
rc=0; "$exe" launch "$config/stacks/paper_lockstep.yaml" --set run="$dir/tight_run.yaml" --set domain="$domain" \
  > launch.out 2>&1 || rc=$?
expect 2 launch.out "[launch] run failed: supervisor: exit code 2: e-stop at step"
expect 2 launch.out "velocity limit on joint"

step=demo
rc=0; "$exe" demo --runs "$dir/tight_run.yaml" --controllers pd_robust --domain-base "$((domain + 1))" -o results \
  > demo.out 2>&1 || rc=$?
expect 2 demo.out "[demo] run failed: tight_run × pd_robust: supervisor: exit code 2: e-stop at step"
# Once seen in a clean-clone .ci/run (1 of 3): the e-stop reported and no results/metrics.md. What
# the demo said is then the evidence.
if [ ! -f results/metrics.md ]; then echo "FAIL: demo wrote no results/metrics.md; its output:"; cat demo.out; ls -lR results; exit 1; fi
expect 2 results/metrics.md "| short_sine | pd_robust **FAILED** |"
expect 2 results/metrics.md "e-stop at"

# A run that completes is no failure: exit 0, no mark.
step="sim (completed)"
rc=0; "$exe" sim "$config/runs/paper_nominal.yaml" --controller "$config/controllers/computed_torque.yaml" > ok.out 2>&1 || rc=$?
expect 0 ok.out "| paper_nominal | computed_torque | 1 |"
if grep -q FAILED ok.out; then echo "FAIL: a completed run is marked"; cat ok.out; exit 1; fi
echo "failed_run_test: ok"
