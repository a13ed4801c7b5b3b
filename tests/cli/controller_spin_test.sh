#!/usr/bin/env bash
# `adaptarm controller --spin-us` with `--rt-priority` is refused, before anything starts, when the
# loop thread would poll on the only CPU of its middleware threads (--cpus one CPU, --loop-cpu
# unset or the same): the poll yields only to its own priority, the middleware threads run one
# below, and each state would wait for the poll to end. --loop-cpu elsewhere, or more CPUs, is not.
# usage: controller_spin_test.sh ADAPTARM
set -euo pipefail
exe=$1
source "$(dirname "$0")/../../tools/lib/script_support.sh"
start_work_dir adaptarm_controller_spin

refusal="the only CPU of its middleware threads"
expect_refusal() {  # WHAT ARG...
  local what=$1 status=0
  shift
  "$exe" controller --dds inmemory --mode realtime "$@" >"$WORK/out" 2>&1 || status=$?
  ((status == 1)) || { cat "$WORK/out"; fail "controller $*: exit $status, expected 1"; }
  grep -qF -- "$refusal" "$WORK/out" && grep -qF -- "$what" "$WORK/out" ||
    { cat "$WORK/out"; fail "controller $* does not say: $what ($refusal)"; }
}
expect_refusal "--spin-us 200 with --rt-priority 80: the loop thread would poll on CPU 0" \
  --cpus 0 --rt-priority 80 --spin-us 200
expect_refusal "would poll on CPU 1, the only CPU of its middleware threads (--cpus 1)" \
  --cpus 1 --loop-cpu 1 --rt-priority 80 --spin-us 200
# Not refused: they get past this check (then stop at the next error, the missing --robot: any
# error but this one).
for args in "--cpus 0 --loop-cpu 1 --rt-priority 80 --spin-us 200" "--cpus 0-1 --rt-priority 80 --spin-us 200" \
  "--cpus 0 --spin-us 200" "--cpus 0 --rt-priority 80"; do
  # shellcheck disable=SC2086
  "$exe" controller --dds inmemory --mode realtime $args >"$WORK/out" 2>&1 || true
  ! grep -qF -- "$refusal" "$WORK/out" || { cat "$WORK/out"; fail "controller $args was refused"; }
done
echo "controller --spin-us on the middleware's only CPU at --rt-priority: refused; otherwise not"
