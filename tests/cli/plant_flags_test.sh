#!/usr/bin/env bash
# The `adaptarm plant` flags of its parameter table (config::visit_arm_parameters): each flag's help
# is the table entry's description, units and default; a value the entry's constraint refuses
# stops the plant before it starts, naming the flag, the value and the constraint with its units.
# usage: plant_flags_test.sh ADAPTARM
set -euo pipefail
exe=$1
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_plant_flags

"$exe" plant --help >"$WORK/help" || fail "plant --help exited non-zero"
# --help wraps a long flag's help onto the next line: join each flag with its text.
tr -s ' \n' ' ' <"$WORK/help" >"$WORK/help.flat"
expect_help() {  # TEXT: plant --help says TEXT (white space folded)
  grep -qF -- "$1" "$WORK/help.flat" || { cat "$WORK/help"; fail "plant --help lacks: $1"; }
}
expect_help "--damping FLOAT Damping D of the damping safe mode (τ = −D q̇) [N·m·s/rad] (default: the run file's damping, else 10)"
expect_help "--safe-mode TEXT:{hold,damping} What the arm does without commands: hold (brakes) or damping (default: the run file's safe_mode, else hold)"
expect_help "--deadline-grace FLOAT Realtime: hold the last command this long after a missed deadline before safe mode (0 = safe mode at once) [s] (default: the run file's deadline_grace, else 0.01)"

expect_refusal() {  # MESSAGE FLAG VALUE
  local status=0
  "$exe" plant "$2" "$3" --dds inmemory --duration 0.01 >"$WORK/out" 2>&1 || status=$?
  ((status == 1)) || { cat "$WORK/out"; fail "plant $2 $3: exit $status, expected 1"; }
  grep -qF -- "$1" "$WORK/out" || { cat "$WORK/out"; fail "plant $2 $3 does not say: $1"; }
}
expect_refusal "--deadline-grace: -1: must be >= 0 (s)" --deadline-grace -1
expect_refusal "--damping: 0: must be > 0 (N·m·s/rad)" --damping 0
expect_refusal "--damping: nan: must be finite (N·m·s/rad)" --damping nan
expect_refusal "--safe-mode: sideways not in {hold,damping}" --safe-mode sideways
echo "plant flags from the parameter table: OK"
