#!/usr/bin/env bash
# compose_run_test.sh REPO EQUALS_SIM [LIVE_CLIENT NODE_MODULES]
# docker/compose.yaml run for real (SPEC §9), on a Docker daemon of its own:
#   1. dockerd with a temporary data root, exec root, socket and bridge (never the host's default
#      daemon); stopped, its bridge and iptables rules removed and the directory deleted on exit,
#      also when the test fails
#   2. debian:bookworm from mmdebstrap (--variant=minbase) + docker import when the daemon lacks it
#   3. the image built once (timed), then for each vendor pairing the README's command
#      `docker-compose up --build --exit-code-from supervisor` (PLANT_DDS=... in the environment);
#      the recording copied out of the `recordings` volume must hold every state of the run (10 001
#      for paper_nominal) and equal `adaptarm sim` bit for bit (EQUALS_SIM = recording_equals_sim)
#   4. the `live` profile: the bridge's published port answers on the host's loopback: the live
#      page over HTTP (web/index.html and its bundle, from the image), and Foxglove's client
#      (LIVE_CLIENT, node, NODE_MODULES from tests/bridge/ws_js) receives the run's joint states
#      (and the run's recording still equals sim)
#   5. host networking (docker/compose.host.yaml: network_mode/ipc host, Fast DDS shared memory)
#   6. a failing stack: a scenario that starts 3 rad off the trajectory e-stops; the exit code 2
#      must come through --exit-code-from and the test prints the containers' last log lines
# A failing `up` fails the test and prints each container's last log lines.
# The image needs BuildKit: DOCKER_BUILDKIT=1, and a docker CLI that has it (below).
# Exit 77 (ctest: skipped, with the reason) when this host cannot run Docker: not root, or
# dockerd / docker / docker-compose / mmdebstrap missing (tools/setup.sh installs them), or no
# docker CLI with BuildKit. CI lists this test in tests/required_tests.txt, so a skip there fails
# the run.
# ADAPTARM_COMPOSE_DATA_ROOT=DIR keeps the daemon's data (layer cache, base image) in DIR between
# runs on a developer machine; by default it lives and dies with the test.
set -euo pipefail
repo=$(cd "$1" && pwd) equals_sim=$2 live_client=${3:-} node_modules=${4:-}
# shellcheck source=../../tools/lib/script_support.sh
source "$repo/tools/lib/script_support.sh"
require_executables compose_run_test "build recording_equals_sim" "$equals_sim"

skip() { echo "SKIPPED: $*"; exit 77; }
[[ $(id -u) -eq 0 ]] || skip "dockerd needs root (this test starts its own daemon)"
for tool in dockerd docker docker-compose mmdebstrap ip iptables; do
  command -v "$tool" >/dev/null || skip "$tool is not installed (tools/setup.sh installs docker.io, docker-compose, mmdebstrap)"
done

# The compose file's defaults unless a step sets a variable.
unset ADAPTARM_DOMAIN PLANT_DDS CONTROLLER_DDS SUPERVISOR_DDS RECORDER_DDS BRIDGE_DDS BRIDGE_PORT
RUN_FILE=config/runs/paper_nominal.yaml DURATION_S=10 EXPECTED_STATES=10001  # 10 s at 1 ms: seqs 0..10000
BRIDGE=adk$$  # the daemon's default bridge: a name of its own (≤ 15 characters)
HOST_DOMAIN=219       # host networking shares the host's network: a domain no other test uses (docs/testing.md)
start_work_dir adaptarm_compose
data_root=${ADAPTARM_COMPOSE_DATA_ROOT:-$WORK/data}

# The Dockerfile needs BuildKit (its cache and bind mounts): docker-compose runs `docker build`
# (COMPOSE_DOCKER_CLI_BUILD=1) with DOCKER_BUILDKIT=1. A docker CLI of 23 or later has BuildKit
# only through its buildx plugin; without one the test takes the CLI of dockerd's own package
# (docker.io 20.10: BuildKit built in, /usr/bin/docker beside /usr/sbin/dockerd).
cli_has_buildkit() {
  local major
  "$1" buildx version >/dev/null 2>&1 && return 0
  major=$("$1" --version 2>/dev/null | sed -n 's/^Docker version \([0-9]*\)\..*/\1/p')
  [[ -n $major ]] && ((major < 23))
}
if ! cli_has_buildkit docker; then
  path_cli=$(command -v docker)
  package_cli=$(realpath -m "$(dirname "$(command -v dockerd)")/../bin/docker")
  if [[ ! -x $package_cli ]] || ! cli_has_buildkit "$package_cli"; then
    skip "$path_cli ($(docker --version)) has no buildx plugin and dockerd has no docker CLI with BuildKit beside it: the image needs BuildKit"
  fi
  mkdir "$WORK/bin"
  ln -s "$package_cli" "$WORK/bin/docker"
  PATH=$WORK/bin:$PATH
  echo "docker CLI: $package_cli ($(docker --version)): $path_cli has no buildx plugin"
fi
export DOCKER_BUILDKIT=1 COMPOSE_DOCKER_CLI_BUILD=1
export DOCKER_HOST=unix://$WORK/docker.sock
compose=(docker-compose -p adaptarm_test -f "$repo/docker/compose.yaml")
dockerd_pid=""

seconds_since() { echo $((SECONDS - $1)); }
elapsed_line() { printf '%-44s %4d s\n' "$1" "$2"; }
timings=()

# dockerd leaves its default bridge and that bridge's NAT/forward rules behind.
remove_bridge() {
  local table rule
  ip link delete "$1" 2>/dev/null || true
  for table in nat filter; do
    iptables -t "$table" -S 2>/dev/null | grep -w -e "$1" | sed 's/^-A //' | while read -r rule; do
      eval "iptables -t $table -D $rule" 2>/dev/null || true
    done || true  # grep finds no rule: not an error (pipefail)
  done
}

# Every container of the project: its last log lines (what a failing stack said).
print_last_logs() {
  local id
  for id in $(docker ps -aq --filter label=com.docker.compose.project=adaptarm_test 2>/dev/null); do
    echo "---- $(docker inspect --format '{{.Name}} exited {{.State.ExitCode}}' "$id"): last log lines"
    docker logs --tail 25 "$id" 2>&1 | sed 's/^/    /'
  done
}
cleanup_more() {
  if [[ -n $dockerd_pid ]] && kill -0 "$dockerd_pid" 2>/dev/null; then
    "${compose[@]}" --profile live down -v --remove-orphans >/dev/null 2>&1 || true
    kill "$dockerd_pid"
    wait "$dockerd_pid" 2>/dev/null || true
  fi
  # A daemon that died leaves its overlay and netns mounts: unmount them before deleting.
  awk -v root="$WORK" -v data="$data_root" 'index($2, root "/") == 1 || index($2, data "/") == 1 {print $2}' /proc/mounts |
    sort -r | while read -r mount; do umount -l "$mount" 2>/dev/null || true; done
  remove_bridge "$BRIDGE"
  [[ -n ${ADAPTARM_COMPOSE_DATA_ROOT:-} || -n ${KEEP_WORK:-} ]] || rm -rf "$data_root"
}

# ---- 1. a daemon of our own ----------------------------------------------------------------
# A run killed before its cleanup (ctest's timeout kills, no trap runs) leaves its bridge holding
# the same 172.31.254.1/24, and this run's containers then route through the dead one: their
# image build could not resolve deb.debian.org. Remove the bridges of runs whose process is gone;
# a run still alive holds the subnet: one compose test per machine.
for stale in $(ip -br link show type bridge 2>/dev/null | awk '$1 ~ /^adk[0-9]+$/ {print $1}'); do
  if kill -0 "${stale#adk}" 2>/dev/null; then
    fail "bridge $stale (172.31.254.0/24) belongs to a compose test still running (pid ${stale#adk}): one at a time"
  fi
  echo "removing bridge $stale left by a compose test that is gone (pid ${stale#adk})"
  remove_bridge "$stale"
done
ip link add "$BRIDGE" type bridge
ip addr add 172.31.254.1/24 dev "$BRIDGE"
ip link set "$BRIDGE" up
mkdir -p "$data_root" "$WORK/exec"
dockerd --data-root "$data_root" --exec-root "$WORK/exec" --pidfile "$WORK/dockerd.pid" \
  -H "$DOCKER_HOST" --bridge "$BRIDGE" > "$WORK/dockerd.log" 2>&1 &
dockerd_pid=$!
for _ in $(seq 300); do  # a bounded wait for the socket (dockerd has no readiness signal)
  docker version >/dev/null 2>&1 && break
  kill -0 "$dockerd_pid" 2>/dev/null || break
  sleep 0.1
done
docker version >/dev/null 2>&1 || { echo "FAIL: dockerd did not start"; tail -20 "$WORK/dockerd.log"; exit 1; }
echo "dockerd $(docker version --format '{{.Server.Version}}'), data root $data_root"

# ---- 2. the base image -----------------------------------------------------------------------
if ! docker image inspect debian:bookworm >/dev/null 2>&1; then
  started=$SECONDS
  mmdebstrap --quiet --variant=minbase bookworm "$WORK/bookworm.tar"
  docker import "$WORK/bookworm.tar" debian:bookworm >/dev/null
  rm -f "$WORK/bookworm.tar"
  timings+=("$(elapsed_line "base image (mmdebstrap + docker import)" "$(seconds_since $started)")")
fi

# ---- 3. the image once, then each pairing -----------------------------------------------------
started=$SECONDS
# The same build argument for `build` and every `up --build`, so those find the layers built here
# (a GIT_DESCRIBE already set is kept, as compose would).
GIT_DESCRIBE=${GIT_DESCRIBE-$(git -C "$repo" describe --tags --always --dirty 2>/dev/null || echo unknown)}
export GIT_DESCRIBE
"${compose[@]}" build > "$WORK/build.log" 2>&1 ||
  { tail -40 "$WORK/build.log"; echo "FAIL: image build"; exit 1; }
timings+=("$(elapsed_line "image build" "$(seconds_since $started)")")
docker image ls adaptarm --format 'image {{.Repository}}:{{.Tag}} {{.Size}}'
docker system df --format '{{.Type}}: {{.Size}}' | grep -F 'Build Cache' || true  # the build stage and the compiler cache

# up_stack NAME EXPECTED_EXIT [compose -f files...] -- [env...]: the README's command; on an exit
# other than EXPECTED_EXIT it prints the containers' last log lines and fails the test.
up_stack() {
  local name=$1 expected=$2 rc=0
  shift 2
  local files=()
  while [[ $1 != -- ]]; do files+=(-f "$1"); shift; done
  shift
  started=$SECONDS
  env "$@" "${compose[@]}" "${files[@]}" up --build --exit-code-from supervisor > "$WORK/$name.log" 2>&1 || rc=$?
  timings+=("$(elapsed_line "up $name" "$(seconds_since $started)")")
  if ((rc != expected)); then
    grep -E 'ERROR|error|exited with' "$WORK/$name.log" | tail -10 || true
    print_last_logs
    echo "FAIL: $name: up --exit-code-from supervisor exited $rc, expected $expected"
    exit 1
  fi
}

# check_recording NAME: the volume's recording holds the whole run and equals sim bit for bit.
check_recording() {
  local name=$1 recorder summary
  recorder=$("${compose[@]}" ps -q recorder)
  docker cp "$recorder:/opt/adaptarm/recordings/paper_lockstep.mcap" "$WORK/$name.mcap"
  summary=$("$equals_sim" "$repo/$RUN_FILE" "$WORK/$name.mcap" "$DURATION_S") || {
    echo "$summary"; print_last_logs; echo "FAIL: $name: the recording is not sim's run"; exit 1; }
  echo "$name: $summary"
  [[ $summary == "states=$EXPECTED_STATES expected=$EXPECTED_STATES mismatches=0 missing=0 "* ]] ||
    { echo "FAIL: $name: expected $EXPECTED_STATES states, each equal to sim"; exit 1; }
}
down() { "${compose[@]}" --profile live down -v --remove-orphans > /dev/null 2>&1; }

# The README's pairings: the compose default (plant and supervisor Cyclone, controller and recorder
# Fast DDS), the README's swap (plant Fast DDS, controller Cyclone, domain 7), and each vendor alone.
pairings=(
  "default:"
  "swapped:PLANT_DDS=fastdds CONTROLLER_DDS=cyclonedds ADAPTARM_DOMAIN=7"
  "fastdds:PLANT_DDS=fastdds CONTROLLER_DDS=fastdds SUPERVISOR_DDS=fastdds RECORDER_DDS=fastdds"
  "cyclonedds:PLANT_DDS=cyclonedds CONTROLLER_DDS=cyclonedds SUPERVISOR_DDS=cyclonedds RECORDER_DDS=cyclonedds"
)
for pairing in "${pairings[@]}"; do
  name=${pairing%%:*}
  read -ra vendors <<<"${pairing#*:}"
  echo "pairing $name: ${vendors[*]:-(compose defaults)}"
  up_stack "$name" 0 -- "${vendors[@]}"
  check_recording "$name"
  down
done

# ---- 4. the live profile: the bridge's port from the host -------------------------------------
if [[ -n $live_client ]]; then
  port=$((20000 + $$ % 20000))  # published on the host's loopback: a port no other test picks
  started=$SECONDS
  BRIDGE_PORT=$port "${compose[@]}" --profile live up -d bridge > "$WORK/live.log" 2>&1
  # The client connects once the bridge listens (its log line), subscribes, then says "subscribed".
  for _ in $(seq 600); do
    "${compose[@]}" --profile live logs bridge 2>/dev/null | grep -q 'ws://' && break
    sleep 0.1
  done
  # The live page from the image's package (web/, bundled in the image's web stage): index.html
  # as in the repository, and its bundle.
  http_get() { python3 -c 'import sys, urllib.request; sys.stdout.buffer.write(urllib.request.urlopen(sys.argv[1], timeout=10).read())' "$1"; }
  http_get "http://127.0.0.1:$port/" > "$WORK/index.html" ||
    { print_last_logs; echo "FAIL: live: no page at http://127.0.0.1:$port/"; exit 1; }
  cmp -s "$WORK/index.html" "$repo/web/index.html" ||
    { head -c 300 "$WORK/index.html"; echo; echo "FAIL: live: the page served is not web/index.html"; exit 1; }
  page_js=$(http_get "http://127.0.0.1:$port/app.js" | wc -c)
  (( page_js > 10000 )) || { echo "FAIL: live: app.js is $page_js bytes (the bundle is ~150 kB)"; exit 1; }
  echo "live page: http://127.0.0.1:$port/ serves web/index.html and app.js ($page_js bytes)"
  NODE_PATH=$node_modules node "$live_client" "$port" > "$WORK/live_client.log" 2>&1 &
  client_pid=$!
  BG+=("$client_pid")
  for _ in $(seq 600); do
    grep -q '^subscribed' "$WORK/live_client.log" && break
    kill -0 "$client_pid" 2>/dev/null || break
    sleep 0.1
  done
  grep -q '^subscribed' "$WORK/live_client.log" ||
    { cat "$WORK/live_client.log"; print_last_logs; echo "FAIL: live: no Foxglove client session on 127.0.0.1:$port"; exit 1; }
  BRIDGE_PORT=$port "${compose[@]}" up --exit-code-from supervisor recorder supervisor plant controller >> "$WORK/live.log" 2>&1 ||
    { print_last_logs; echo "FAIL: live: the stack failed"; exit 1; }
  check_recording live
  # The client checks what it received, then exits: on this signal, or already when the stack's
  # end stopped the bridge (its socket closed); its exit status is what counts.
  kill -TERM "$client_pid" 2>/dev/null || true
  rc=0; wait "$client_pid" || rc=$?
  cat "$WORK/live_client.log"
  ((rc == 0)) || { print_last_logs; echo "FAIL: live: the Foxglove client"; exit 1; }
  timings+=("$(elapsed_line "live profile (bridge + stack)" "$(seconds_since $started)")")
  down
fi

[[ -n $live_client ]] || echo "live profile: not checked (node/npm not found: no Foxglove client)"

# ---- 5. host networking ----------------------------------------------------------------------
compose_host=("$repo/docker/compose.host.yaml")
up_stack host 0 "${compose_host[@]}" -- ADAPTARM_DOMAIN=$HOST_DOMAIN PLANT_DDS=fastdds CONTROLLER_DDS=fastdds
check_recording host
down

# ---- 6. a failing stack fails ----------------------------------------------------------------
# A scenario 3 rad off the trajectory (the supervisor's tracking limit is 2 rad), bind-mounted.
mkdir "$WORK/estop"
sed 's/^initial:.*/initial: { q: [3.1, -3.1], qd: [0.0, 0.0] }/' "$repo/config/scenarios/paper_nominal.yaml" \
  > "$WORK/estop/scenario.yaml"
python3 - "$repo/docker/compose.yaml" "$WORK/estop" > "$WORK/estop/compose.override.yaml" <<'EOF'
import sys, yaml
# Each service's command with --scenario appended; the directory mounted read-only.
base = yaml.safe_load(open(sys.argv[1]))
services = {}
for name, s in base["services"].items():
    if s.get("profiles"):
        continue
    services[name] = {"command": s["command"] + ["--scenario", "/estop/scenario.yaml"],
                      "volumes": [sys.argv[2] + ":/estop:ro"]}
print(yaml.safe_dump({"version": base["version"], "services": services}))
EOF
up_stack estop 2 "$WORK/estop/compose.override.yaml" --
grep -q 'run failed: ' "$WORK/estop.log" || { cat "$WORK/estop.log"; echo "FAIL: estop: the supervisor did not say 'run failed: '"; exit 1; }
echo "estop: the supervisor's exit 2 came through --exit-code-from; its last lines:"
docker logs --tail 3 "$("${compose[@]}" ps -q supervisor)" 2>&1 | sed 's/^/    /'
down

printf '%s\n' "${timings[@]}"
echo "compose stack: OK"
