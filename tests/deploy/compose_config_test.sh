#!/usr/bin/env bash
# compose_config_test.sh REPO DOCKER_COMPOSE [--check-mirror]
# Validates docker/compose.yaml with `docker-compose config` (no Docker engine needed) and, with
# --check-mirror, that config/stacks/compose_mirror.yaml describes the same processes
# (compose_stack_sync.py). Exit 77 (ctest: skipped) when docker-compose is not installed.
set -euo pipefail
repo=$1 compose=${2:-}
if [[ -z $compose || ! -x $compose ]]; then
  echo "SKIPPED: docker-compose is not installed (tools/setup.sh installs it)"
  exit 77
fi
# The defaults of the compose file, not whatever the caller's shell selects.
unset ADAPTARM_DOMAIN PLANT_DDS CONTROLLER_DDS SUPERVISOR_DDS RECORDER_DDS
resolved=$(mktemp)
trap 'rm -f "$resolved"' EXIT
"$compose" -f "$repo/docker/compose.yaml" config > "$resolved"
echo "docker-compose config: OK"
if [[ ${3:-} == --check-mirror ]]; then
  python3 "$(dirname "$0")/compose_stack_sync.py" "$resolved" "$repo/config/stacks/compose_mirror.yaml"
fi
