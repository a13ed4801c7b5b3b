# Host networking on one machine (docs/deployment.md), on top of docker/compose.yaml:
#   docker-compose -f docker/compose.yaml -f docker/compose.host.yaml up --build --exit-code-from supervisor
# Every container in the host's network namespace (no NAT, no bridge; DDS sees the host's
# interfaces, so use a domain of its own) and IPC namespace, so Fast DDS keeps its default
# transports: shared memory and data-sharing through the host's /dev/shm between Fast DDS
# processes, UDP to Cyclone ones. pid: host too: one PID namespace, as for processes on the host.
# The live bridge then listens on the host itself (its --address 0.0.0.0: every interface).
x-host: &host
  network_mode: host
  ipc: host
  pid: host
  environment:
    FASTRTPS_DEFAULT_PROFILES_FILE: ""  # Fast DDS's defaults: UDPv4 + shared memory

services:
  recorder: *host
  supervisor: *host
  plant: *host
  controller: *host
  bridge: *host
