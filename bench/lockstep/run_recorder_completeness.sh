#!/usr/bin/env bash
# Does a recorder keep every per-step sample of a full-speed lockstep run?
#   bench/lockstep/run_recorder_completeness.sh [BUILD_DIR] [RUNS] [PLANT CONTROLLER RECORDER]
#     BUILD_DIR  default build (needs cli/adaptarm)
#     RUNS       stacks to run (default 5)
#     vendors    fastdds | cyclonedds each (default: fastdds fastdds fastdds)
# Env: ADAPTARM_BENCH_DOMAIN (default 50, one per run), RECORDER_ARGS extra YAML list items for the recorder
# (e.g. ', --vendor-config, FILE').
#
# Each run: `adaptarm launch` of recorder + supervisor + plant + controller, 10 s paper disturbance
# case in lockstep (10 001 states). Prints, per run, the recorder's per-step topic counts as
# recorded/missing (missing = sequence gaps; a lost tail shows as a count below 10 001), and
# the number of complete recordings at the end. Exit 1 if any run was incomplete.
set -uo pipefail

BUILD=${1:-build}
RUNS=${2:-5}
PLANT=${3:-fastdds} CONTROLLER=${4:-fastdds} RECORDER=${5:-fastdds}
REPO=$(cd "$(dirname "$0")/../.." && pwd)
source "$REPO/tools/lib/script_support.sh"
start_bench run_recorder_completeness 50

CFG="$REPO/config"
cat >"$WORK/run.yaml" <<EOF
robot: $CFG/robots/two_link_paper.yaml
controller: $CFG/controllers/rbf_smc.yaml
scenario: $CFG/scenarios/paper_disturbance.yaml
EOF
echo "# recorder completeness: plant $PLANT, controller $CONTROLLER, recorder $RECORDER, $RUNS runs," \
     "$(nproc) CPUs, load $(cut -d' ' -f1-3 /proc/loadavg)"
complete=0
for ((i = 1; i <= RUNS; i++)); do
  cat >"$WORK/stack.yaml" <<EOF
name: recorder_completeness
defaults: { run: $WORK/run.yaml, domain: "$DOMAIN", mode: lockstep }
processes:
  - { name: recorder, verb: record, args: [--output, $WORK/run.mcap, --overwrite ${RECORDER_ARGS:-}], env: { ADAPTARM_DDS: $RECORDER } }
  - { name: supervisor, verb: supervisor, args: [--expect, "3"], ends_run: true, env: { ADAPTARM_DDS: $PLANT } }
  - { name: plant, verb: plant, args: [--wait-for-supervisor, --wait-for-readers, "3", --wait-for-truth-readers, "1"], env: { ADAPTARM_DDS: $PLANT } }
  - { name: controller, verb: controller, args: [--wait-for-readers, "2", --wait-for-status-readers, "2"], env: { ADAPTARM_DDS: $CONTROLLER } }
EOF
  "$ADAPTARM" launch "$WORK/stack.yaml" --grace 5 >"$WORK/launch.$i.log" 2>&1
  rc=$?
  counts=$(grep -E '\[recorder\].*adaptarm/(joint_state|joint_command|controller_status|plant_truth):' "$WORK/launch.$i.log" |
    sed -E 's/.*adaptarm\/([a-z_]+): ([0-9]+) messages, ([0-9]+) missing.*/\1=\2\/\3/' | paste -sd' ')
  # Complete: joint_state and plant_truth hold states 0..10000 (repeats of state 0 at start-up are
  # extra), joint_command and controller_status answer 0..9999 (10 000 or more), no gaps.
  ok=$(awk -v s="$counts" 'BEGIN { n = split(s, kv, " "); good = (n == 4);
        for (i = 1; i <= n; i++) { split(kv[i], a, "="); split(a[2], b, "/");
          need = (a[1] == "joint_state" || a[1] == "plant_truth") ? 10001 : 10000;
          if (b[1] + 0 < need || b[2] + 0 > 0) good = 0 }
        print good ? "complete" : "INCOMPLETE" }')
  [[ $rc -eq 0 && $ok == complete ]] && complete=$((complete + 1))
  echo "run $i: launch rc $rc, $ok: $counts"
  DOMAIN=$(next_domain "$DOMAIN")
done
echo "$complete of $RUNS recordings complete"
((complete == RUNS))
