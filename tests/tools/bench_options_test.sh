#!/usr/bin/env bash
# The bench scripts' one command-line reader (tools/lib/script_support.sh parse_options): values,
# empty values, switches, bare arguments in order, --help, and a clear error for an unknown flag,
# a flag without its value and a bare argument too many; then every bench script that uses it
# prints its usage comment for --help and stops at an unknown flag before it starts anything.
# usage: bench_options_test.sh REPO
set -euo pipefail
repo=$1
source "$repo/tools/lib/script_support.sh"
start_work_dir adaptarm_bench_options

# A script of the bench scripts' form: usage on lines 2-3, defaults, parse_options, the values.
cat >"$WORK/bench.sh" <<SCRIPT
#!/usr/bin/env bash
# bench.sh [BUILD_DIR] [SECONDS] [--pairings P] [--quick]
#   usage line two
source "$repo/tools/lib/script_support.sh"
BUILD=build SECONDS_=15 PAIRINGS="a-a b-b" QUICK=0
parse_options 2,3 --pairings=PAIRINGS --quick=QUICK:1 @BUILD @SECONDS_ -- "\$@"
printf '%s|%s|%s|%s\n' "\$BUILD" "\$SECONDS_" "\$PAIRINGS" "\$QUICK"
SCRIPT
chmod +x "$WORK/bench.sh"

expect_values() {  # EXPECTED ARG...
  local expected=$1 got
  shift
  got=$("$WORK/bench.sh" "$@") || fail "bench.sh $*: exited non-zero"
  [[ $got == "$expected" ]] || fail "bench.sh $*: '$got', expected '$expected'"
}
expect_refusal() {  # MESSAGE_PART ARG...
  local part=$1 status=0
  shift
  "$WORK/bench.sh" "$@" >"$WORK/out" 2>"$WORK/err" || status=$?
  ((status == 1)) || fail "bench.sh $*: exit $status, expected 1"
  [[ ! -s "$WORK/out" ]] || fail "bench.sh $*: ran on: $(cat "$WORK/out")"
  grep -qF -- "$part" "$WORK/err" || fail "bench.sh $*: error '$(cat "$WORK/err")' does not say '$part'"
}
expect_values "build|15|a-a b-b|0"
expect_values "mybuild|8|x-y|1" mybuild --quick --pairings x-y 8
expect_values "build|15||0" --pairings ""
expect_values "b|15|-minus|0" --pairings -minus b
expect_refusal "unknown option '--pairing'" --pairing x
expect_refusal "--pairings needs a value" --pairings
expect_refusal "unexpected argument 'three'" one two three
help=$("$WORK/bench.sh" --help) || fail "--help exited non-zero"
[[ $help == $'# bench.sh [BUILD_DIR] [SECONDS] [--pairings P] [--quick]\n#   usage line two' ]] ||
  fail "--help printed: $help"

# set_placement: each placement's flags and taskset prefixes, and a bad one refused by name.
placement_of() {  # PLACEMENT -> "plant|controller|ping|pong"
  (set_placement test "$1"; printf '%s|%s|%s|%s\n' "${PLANT_PLACE[*]}" "${CONTROLLER_PLACE[*]}" "${PING_PLACE[*]}" "${PONG_PLACE[*]}")
}
expect_placement() {  # PLACEMENT EXPECTED
  local got
  got=$(placement_of "$1") || fail "set_placement $1: exited non-zero"
  [[ $got == "$2" ]] || fail "set_placement $1: '$got', expected '$2'"
}
expect_placement free "|||"
expect_placement one:0 "--cpus 0|--cpus 0|taskset -c 0|taskset -c 0"
expect_placement split:0,1 "--cpus 0|--cpus 1|taskset -c 0|taskset -c 1"
expect_placement crossed:2,3 "--cpus 2 --loop-cpu 3|--cpus 3 --loop-cpu 2|taskset -c 2|taskset -c 3"
for bad in "split:0=got '0'" "split:1,1=got '1,1'" "crossed:0,1,2=got '0,1,2'" "crossed:a,b=got 'a,b'" \
  "one:=got 'one:'" "diagonal=got 'diagonal'"; do
  status=0
  placement_of "${bad%%=*}" >"$WORK/out" 2>"$WORK/err" || status=$?
  ((status == 1)) || fail "set_placement ${bad%%=*}: exit $status, expected 1"
  grep -qF -- "${bad#*=}" "$WORK/err" || fail "set_placement ${bad%%=*}: error '$(cat "$WORK/err")' does not say ${bad#*=}"
done
# Both benches that place processes refuse a bad placement before they start anything.
for script in "$repo"/bench/lockstep/run_lockstep_bench.sh "$repo"/bench/realtime/run_realtime_bench.sh; do
  status=0
  "$script" "$WORK/no-build" --placement split:0 >"$WORK/out" 2>"$WORK/err" || status=$?
  ((status == 1)) && grep -qF "needs two different CPUs A,B, got '0'" "$WORK/err" ||
    fail "$script --placement split:0: exit $status, $(cat "$WORK/err")"
done

# The real bench scripts: --help is their usage comment; an unknown flag exits 1 at once.
checked=0
for script in "$repo"/bench/*/run_*.sh; do
  grep -q '^parse_options ' "$script" || continue
  help=$("$script" --help) || fail "$script --help exited non-zero"
  [[ $help == "#"*"$(basename "$script")"* ]] || fail "$script --help does not show its usage: $help"
  status=0
  "$script" --no-such-flag >/dev/null 2>"$WORK/err" || status=$?
  ((status == 1)) && grep -qF "unknown option '--no-such-flag'" "$WORK/err" ||
    fail "$script --no-such-flag: exit $status, $(cat "$WORK/err")"
  checked=$((checked + 1))
done
((checked >= 5)) || fail "only $checked bench scripts use parse_options (expected the 5 with flags)"
echo "bench options: ok ($checked bench scripts)"
