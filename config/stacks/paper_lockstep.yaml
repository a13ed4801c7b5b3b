# The paper's scenario as a distributed lockstep run on this machine: recorder, supervisor, plant
# and controller as separate processes over DDS. Mirrors docker/compose.yaml.
#   adaptarm launch config/stacks/paper_lockstep.yaml [--set dds=fastdds] [--set run=...]
name: paper_lockstep
environment: {}
defaults:
  run: ../runs/paper_nominal.yaml
  domain: "0"
  mode: lockstep
processes:
  - name: recorder
    verb: record   # writes <run>_YYYY_MM_DD-HH_MM_SS.mcap here: a re-launch never replaces a recording
  - name: supervisor
    verb: supervisor
    ends_run: true
  - name: plant
    verb: plant
    args: [--wait-for-supervisor]
  - name: controller
    verb: controller
