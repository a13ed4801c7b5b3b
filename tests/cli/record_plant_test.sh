#!/usr/bin/env bash
# The recorder names the plant backend in the recording's run metadata (plant_backend): the robot
# file's plant.backend, or the --plant flag's (`launch --set plant=mujoco` gives it to every
# process of a stack), with the sub-step the plant process derives for that backend. The recorder
# runs alone on the in-memory backend and is stopped with SIGINT once it waits for a stack; its
# run metadata is written when it starts.
# usage: record_plant_test.sh ADAPTARM CONFIG_DIR
set -euo pipefail
exe=$1 config=$2
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_record_plant

record() {  # NAME ARGS...: a recording of the 7-DOF run by a recorder that waited and was stopped
  local name=$1 pid rc=0
  shift
  "$exe" record --run "$config/runs/seven_dof_nominal.yaml" --dds inmemory -o "$WORK/$name.mcap" "$@" \
    > "$WORK/$name.log" 2>&1 &
  pid=$!
  for _ in $(seq 600); do
    grep -q "waiting for a stack" "$WORK/$name.log" && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  grep -q "waiting for a stack" "$WORK/$name.log" || { cat "$WORK/$name.log"; fail "$name: the recorder did not start"; }
  kill -INT "$pid"
  wait "$pid" || rc=$?
  [[ $rc -eq 0 ]] || { cat "$WORK/$name.log"; fail "$name: the recorder exited $rc after SIGINT"; }
  "$exe" info "$WORK/$name.mcap" > "$WORK/$name.info"
}
expect_line() {  # NAME LINE: the info of recording NAME has LINE
  grep -qxF -- "  $2" "$WORK/$1.info" || { cat "$WORK/$1.info"; fail "$1: no '$2' in its run metadata"; }
}
expect_number() {  # NAME KEY VALUE: the run metadata's KEY is VALUE as a number (it is written with %.17g)
  awk -v key="$2" -v want="$3" '$1 == key && $2 == "=" && $3 + 0 == want + 0 { found = 1 } END { exit !found }' \
    "$WORK/$1.info" || { cat "$WORK/$1.info"; fail "$1: $2 is not $3 in its run metadata"; }
}

record robot_file
expect_line robot_file "plant_backend = rk4"
expect_number robot_file plant_substep 0.0005  # seven_dof's derived RK4 sub-step (2 per period)
echo "the robot file's backend and its sub-step: OK"

record flag --plant mujoco
expect_line flag "plant_backend = mujoco"
expect_number flag plant_substep 0.0001  # MuJoCo's own step, as the plant process derives it
echo "--plant mujoco: OK"
