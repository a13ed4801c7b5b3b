# The paper's lockstep run as one container per process on the project's bridge network
# (config/stacks/compose_mirror.yaml is the same stack for `adaptarm launch`; a test keeps them equal):
#   docker-compose -f docker/compose.yaml up --build --exit-code-from supervisor
#   PLANT_DDS=fastdds CONTROLLER_DDS=cyclonedds ADAPTARM_DOMAIN=7 docker-compose -f docker/compose.yaml up
# The image builds with BuildKit (docker/Dockerfile): `export DOCKER_BUILDKIT=1` first with
# docker.io 20.10 (Docker 23+ with buildx uses it by default).
# The recording lands in the named volume `recordings` (recordings/paper_lockstep.mcap).
# Containers share no /dev/shm: Fast DDS uses the UDP-only profile (FASTRTPS_DEFAULT_PROFILES_FILE),
# Cyclone (no shared memory in Debian's build) config/qos/cyclonedds.xml. Host networking with
# shared memory instead: add -f docker/compose.host.yaml. See docs/deployment.md.
# tests/deploy/compose_run_test.sh runs this file for real (every vendor pairing equal to sim).
version: "3.8"

x-adaptarm: &adaptarm
  image: adaptarm:latest
  build:
    context: ..
    dockerfile: docker/Dockerfile
    args:  # the context has no .git: GIT_DESCRIBE=$(git describe --tags --always --dirty)
      GIT_DESCRIBE: ${GIT_DESCRIBE:-}
  restart: "no"

x-dds-environment: &dds-environment
  FASTRTPS_DEFAULT_PROFILES_FILE: config/qos/fastdds_udp_only.xml
  CYCLONEDDS_URI: file://config/qos/cyclonedds.xml
  # Who is in the stack (what `launch` derives from a stack file's process list): each process
  # waits for the readers of its topics among these, and names the missing ones if they never come.
  ADAPTARM_ROSTER: plant,controller,supervisor,recorder

services:
  recorder:
    <<: *adaptarm
    environment:
      <<: *dds-environment
      ADAPTARM_DDS: ${RECORDER_DDS:-fastdds}
    command: [record, --domain, "${ADAPTARM_DOMAIN:-0}", --mode, lockstep,
              --run, config/runs/paper_nominal.yaml, --output, recordings/paper_lockstep.mcap]
    volumes:
      - recordings:/opt/adaptarm/recordings

  supervisor:
    <<: *adaptarm
    labels:  # its exit ends the run (ends_run in the stack): the others stop on run_end
      adaptarm.ends_run: "true"
    environment:
      <<: *dds-environment
      ADAPTARM_DDS: ${SUPERVISOR_DDS:-cyclonedds}
    command: [supervisor, --domain, "${ADAPTARM_DOMAIN:-0}", --mode, lockstep,
              --run, config/runs/paper_nominal.yaml]
    depends_on: [recorder]

  plant:
    <<: *adaptarm
    environment:
      <<: *dds-environment
      ADAPTARM_DDS: ${PLANT_DDS:-cyclonedds}
    command: [plant, --domain, "${ADAPTARM_DOMAIN:-0}", --mode, lockstep,
              --run, config/runs/paper_nominal.yaml, --wait-for-supervisor]
    depends_on: [supervisor]

  controller:
    <<: *adaptarm
    environment:
      <<: *dds-environment
      ADAPTARM_DDS: ${CONTROLLER_DDS:-fastdds}
    command: [controller, --domain, "${ADAPTARM_DOMAIN:-0}", --mode, lockstep,
              --run, config/runs/paper_nominal.yaml]
    depends_on: [plant]

  # Live view (optional): `docker-compose -f docker/compose.yaml --profile live up` adds the Foxglove
  # bridge, published on the host's loopback only (ws://localhost:8765, or BRIDGE_PORT). Not part
  # of the mirrored stack.
  bridge:
    <<: *adaptarm
    profiles: [live]
    environment:
      <<: *dds-environment
      ADAPTARM_DDS: ${BRIDGE_DDS:-fastdds}
    command: [bridge, --domain, "${ADAPTARM_DOMAIN:-0}", --mode, lockstep,
              --run, config/runs/paper_nominal.yaml, --address, 0.0.0.0, --port, "8765"]
    ports:
      - "127.0.0.1:${BRIDGE_PORT:-8765}:8765"

volumes:
  recordings:
