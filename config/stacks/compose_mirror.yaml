# docker/compose.yaml as a stack for `adaptarm launch`: the same four processes, verbs, flags and
# environment (tests/deploy checks that the two stay equal), mixed vendors over UDP-only Fast DDS.
# Relative paths mean what they mean in the image's /opt/adaptarm: run it from a directory holding
# config/ and recordings/, e.g. the repository root:
#   mkdir -p recordings && adaptarm launch config/stacks/compose_mirror.yaml [--set domain=7]
name: compose_mirror
environment:
  FASTRTPS_DEFAULT_PROFILES_FILE: config/qos/fastdds_udp_only.xml
  CYCLONEDDS_URI: file://config/qos/cyclonedds.xml
defaults:          # no run/vendor-config here: the loader would make them absolute paths
  domain: "0"
  mode: lockstep
processes:
  - name: recorder
    verb: record
    args: [--run, config/runs/paper_nominal.yaml, --output, recordings/paper_lockstep.mcap]
    env: { ADAPTARM_DDS: fastdds }
  - name: supervisor
    verb: supervisor
    args: [--run, config/runs/paper_nominal.yaml]
    env: { ADAPTARM_DDS: cyclonedds }
    ends_run: true
  - name: plant
    verb: plant
    args: [--run, config/runs/paper_nominal.yaml, --wait-for-supervisor]
    env: { ADAPTARM_DDS: cyclonedds }
  - name: controller
    verb: controller
    args: [--run, config/runs/paper_nominal.yaml]
    env: { ADAPTARM_DDS: fastdds }
