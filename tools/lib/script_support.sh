# Sourced by the bench scripts and the multi-process shell tests (bash): one temporary work
# directory whose background processes are stopped on exit, and the readers of the plant's
# stats JSON and of the processes' logs.

# fail MESSAGE...: the shell tests' one way to stop on a broken promise: "FAIL: MESSAGE", exit 1.
fail() { echo "FAIL: $*" >&2; exit 1; }

# require_executables SCRIPT HINT EXE...: exit 1 naming the first EXE that cannot be run.
require_executables() {
  local script=$1 hint=$2 exe
  shift 2
  for exe; do
    [[ -x "$exe" ]] || { echo "$script: $exe is not executable${hint:+ ($hint)}" >&2; exit 1; }
  done
}

# parse_options HELP_LINES SPEC... -- ARG...: the bench scripts' one command-line reader. A SPEC
# is `--flag=VAR` (VAR = the next argument, which may be empty), `--flag=VAR:VALUE` (a switch:
# VAR = VALUE) or `@VAR` (the next bare argument, in order: `@BUILD @SECONDS`); -h/--help prints
# the script's lines HELP_LINES (its usage comment) and exits 0. An unknown flag, a flag without
# its value or one bare argument too many exits 1 naming it.
parse_options() {
  local help=$1 spec flag var arg
  local -A takes_value=() switch=()
  local positional=()
  shift
  while (($#)) && [[ $1 != -- ]]; do
    spec=$1
    shift
    case $spec in
      @*) positional+=("${spec#@}") ;;
      --*=*:*) flag=${spec%%=*} var=${spec#*=}; switch[$flag]=$var ;;
      --*=*) takes_value[${spec%%=*}]=${spec#*=} ;;
      *) echo "parse_options: bad spec '$spec'" >&2; exit 2 ;;
    esac
  done
  shift  # --
  while (($#)); do
    arg=$1
    shift
    if [[ $arg == -h || $arg == --help ]]; then
      sed -n "${help}p" "$0"
      exit 0
    elif [[ -n ${takes_value[$arg]+set} ]]; then
      (($#)) || { echo "$(basename "$0"): $arg needs a value" >&2; exit 1; }
      printf -v "${takes_value[$arg]}" '%s' "$1"
      shift
    elif [[ -n ${switch[$arg]+set} ]]; then
      var=${switch[$arg]}
      printf -v "${var%%:*}" '%s' "${var#*:}"
    elif [[ $arg == -* ]]; then
      echo "$(basename "$0"): unknown option '$arg' (--help lists them)" >&2
      exit 1
    elif ((${#positional[@]})); then
      printf -v "${positional[0]}" '%s' "$arg"
      positional=("${positional[@]:1}")
    else
      echo "$(basename "$0"): unexpected argument '$arg' (--help lists the arguments)" >&2
      exit 1
    fi
  done
}

# start_work_dir NAME: WORK = a fresh directory under TMPDIR. Append the pid of every background
# process to BG; on exit they are killed and waited for, then the script's own `cleanup_more`
# runs if it defines one, then WORK is removed (kept when KEEP_WORK is set). Works under set -e.
start_work_dir() {
  WORK=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX")
  BG=()
  trap stop_background_and_clean EXIT
  trap 'exit 130' INT TERM
}
stop_background_and_clean() {
  local p
  for p in "${BG[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${BG[@]}"; do wait "$p" 2>/dev/null || true; done
  if declare -F cleanup_more >/dev/null; then cleanup_more || true; fi
  [[ -n "${KEEP_WORK:-}" ]] || rm -rf "$WORK"
}

# DDS domains of scripts: 0..100 and 215..232 only. Both vendors put domain d on UDP ports
# 7400 + 250·d + {0, 1, 10 + 2p, 11 + 2p}: for 101..214 inside Linux's ephemeral range
# (32768–60999), where any socket may hold one; past 232 beyond 65535 (docs/testing.md).
# usable_domain D: true when D is such a domain.
usable_domain() { [[ $1 =~ ^[0-9]+$ ]] && (( $1 <= 100 || ($1 >= 215 && $1 <= 232) )); }
# require_domains WHAT FIRST COUNT: exit 1 naming WHAT unless FIRST..FIRST+COUNT-1 are all usable.
require_domains() {
  local what=$1 first=$2 count=$3 d
  [[ $first =~ ^[0-9]+$ ]] || fail "$what: domain '$first' is not a number"
  for ((d = first; d < first + count; d++)); do
    usable_domain "$d" || fail "$what: domain $d (of $first..$((first + count - 1))) has its UDP ports in Linux's ephemeral range or past 65535: use 0..100 or 215..232 (docs/testing.md)"
  done
}
# next_domain D: the usable domain after D (100 -> 215, 232 -> 1): a fresh domain per run.
next_domain() {
  local d=$(($1 + 1))
  ((d == 101)) && d=215
  ((d > 232)) && d=1
  echo "$d"
}

# set_placement SCRIPT PLACEMENT: where a bench's plant and controller processes run, as adaptarm
# flags (PLANT_PLACE, CONTROLLER_PLACE) and as taskset prefixes for a bare ping (the plant's side)
# and pong (PING_PLACE, PONG_PLACE); exit 1 naming a bad PLACEMENT. PLACEMENT is one of
#   free         no affinity (all four arrays empty)
#   one:LIST     every process on the CPUs LIST (--cpus LIST, taskset -c LIST)
#   split:A,B    plant process on CPU A, controller process on CPU B
#   crossed:A,B  as split, and each loop thread on the other process's CPU (plant --loop-cpu B,
#                controller --loop-cpu A): each hand-over to a loop thread stays on the CPU the
#                sample arrived on, the middleware threads run where the peer's loop waits
set_placement() {
  local script=$1 placement=$2 pair a b
  PLANT_PLACE=() CONTROLLER_PLACE=() PING_PLACE=() PONG_PLACE=()
  case $placement in
    free) ;;
    one:?*)
      PLANT_PLACE=(--cpus "${placement#one:}") CONTROLLER_PLACE=(--cpus "${placement#one:}")
      PING_PLACE=(taskset -c "${placement#one:}") PONG_PLACE=(taskset -c "${placement#one:}") ;;
    split:* | crossed:*)
      pair=${placement#*:} a=${pair%%,*} b=${pair#*,}
      [[ $a =~ ^[0-9]+$ && $b =~ ^[0-9]+$ && $a != "$b" ]] ||
        { echo "$script: --placement ${placement%%:*} needs two different CPUs A,B, got '$pair'" >&2; exit 1; }
      PLANT_PLACE=(--cpus "$a") CONTROLLER_PLACE=(--cpus "$b") PING_PLACE=(taskset -c "$a") PONG_PLACE=(taskset -c "$b")
      if [[ $placement == crossed:* ]]; then PLANT_PLACE+=(--loop-cpu "$b") CONTROLLER_PLACE+=(--loop-cpu "$a"); fi ;;
    *) echo "$script: --placement: expected free, one:LIST, split:A,B or crossed:A,B, got '$placement'" >&2
       exit 1 ;;
  esac
}

# start_bench NAME DEFAULT_DOMAIN [EXE...]: the start of a bench script NAME once BUILD is set:
# ADAPTARM=$BUILD/cli/adaptarm, DOMAIN=$ADAPTARM_BENCH_DOMAIN (or DEFAULT_DOMAIN; refused outside
# the usable domains), exit 1 unless ADAPTARM and every EXE can be run, then start_work_dir adaptarm_NAME.
start_bench() {
  local name=$1 exe names=""
  ADAPTARM="$BUILD/cli/adaptarm"
  DOMAIN=${ADAPTARM_BENCH_DOMAIN:-$2}
  require_domains "$name: ADAPTARM_BENCH_DOMAIN" "$DOMAIN" 1
  shift 2
  for exe in "$ADAPTARM" "$@"; do names+="${names:+ }$(basename "$exe")"; done
  require_executables "$name" "build $names" "$ADAPTARM" "$@"
  start_work_dir "adaptarm_$name"
}

# start_sim_checked_bench NAME DEFAULT_DOMAIN: start_bench for a bench whose recordings are held
# against `adaptarm sim` of the paper's nominal run: EQUALS_SIM (the checker), RUN_FILE (the run).
start_sim_checked_bench() {
  EQUALS_SIM="$BUILD/tests/netns/recording_equals_sim"
  RUN_FILE="$REPO/config/runs/paper_nominal.yaml"
  start_bench "$1" "$2" "$EQUALS_SIM"
}

# join_namespaces NS_A NS_B VETH_A VETH_B NET: a veth pair between two existing network
# namespaces, VETH_A = NET.1/24 in NS_A and VETH_B = NET.2/24 in NS_B, both ends and both
# loopbacks up (two "hosts" on one machine: the netns test and the lossy-link bench).
join_namespaces() {
  local ns_a=$1 ns_b=$2 veth_a=$3 veth_b=$4 net=$5
  ip link add "$veth_a" type veth peer name "$veth_b" &&
    ip link set "$veth_a" netns "$ns_a" &&
    ip link set "$veth_b" netns "$ns_b" &&
    ip -n "$ns_a" addr add "$net.1/24" dev "$veth_a" &&
    ip -n "$ns_b" addr add "$net.2/24" dev "$veth_b" &&
    ip -n "$ns_a" link set lo up && ip -n "$ns_b" link set lo up &&
    ip -n "$ns_a" link set "$veth_a" up && ip -n "$ns_b" link set "$veth_b" up
}

# json_num FILE KEY: the first number after "KEY": in FILE (empty when absent).
json_num() { sed -n "s/.*\"$2\": *\([0-9.eE+-]*\).*/\1/p" "$1" | head -1; }

# json_obj FILE KEY: "median p99 max" of the first line of FILE that names KEY.
json_obj() {
  local line k
  line=$(grep "\"$2\"" "$1" | head -1)
  for k in median p99 max; do sed -n "s/.*\"$k\": *\([0-9.eE+-]*\).*/\1/p" <<<"$line"; done | paste -sd' '
}

# log_ms LOG PATTERN: ms since midnight of the first line of LOG matching PATTERN ("[hh:mm:ss.sss]").
log_ms() {
  grep -m1 "$2" "$1" | sed -n 's/^\[\([0-9]*\):\([0-9]*\):\([0-9.]*\)\].*/\1 \2 \3/p' |
    awk '{printf "%.0f\n", ($1 * 3600 + $2 * 60 + $3) * 1000}'
}
