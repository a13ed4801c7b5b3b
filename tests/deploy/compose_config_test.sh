#!/usr/bin/env bash
# compose_config_test.sh REPO DOCKER_COMPOSE
# Validates docker/compose.yaml, alone and with docker/compose.host.yaml, with `docker-compose
# config` (no Docker engine needed). Exit 77 (ctest: skipped) when docker-compose is not installed.
set -euo pipefail
repo=$1 compose=${2:-}
if [[ -z $compose || ! -x $compose ]]; then
  echo "SKIPPED: docker-compose is not installed (tools/setup.sh installs it)"
  exit 77
fi
# The defaults of the compose file, not whatever the caller's shell selects.
unset ADAPTARM_DOMAIN PLANT_DDS CONTROLLER_DDS SUPERVISOR_DDS RECORDER_DDS BRIDGE_DDS BRIDGE_PORT GIT_DESCRIBE
"$compose" -f "$repo/docker/compose.yaml" config --quiet
"$compose" -f "$repo/docker/compose.yaml" -f "$repo/docker/compose.host.yaml" config --quiet
echo "docker-compose config: OK (compose.yaml, compose.yaml + compose.host.yaml)"
