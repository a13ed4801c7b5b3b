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
    verb: record
    args: [--output, paper_lockstep.mcap, --overwrite]   # a re-run of this stack replaces its own recording
  - name: supervisor
    verb: supervisor
    args: [--expect, "3"]                       # event readers: plant, controller, recorder
    ends_run: true
  - name: plant
    verb: plant
    # joint_state readers: controller, supervisor, recorder; plant_truth: recorder
    args: [--wait-for-supervisor, --wait-for-readers, "3", --wait-for-truth-readers, "1"]
  - name: controller
    verb: controller
    # joint_command readers: plant, recorder; controller_status: recorder, supervisor
    args: [--wait-for-readers, "2", --wait-for-status-readers, "2"]
