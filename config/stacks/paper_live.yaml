# The paper's scenario in real time with a live view: paper_lockstep's processes plus
# `adaptarm bridge` (Foxglove WebSocket on ws://127.0.0.1:8765). Open Foxglove, "Open connection" →
# Foxglove WebSocket → ws://localhost:8765, and import config/foxglove/adaptarm_layout.json.
#   adaptarm launch config/stacks/paper_live.yaml [--set dds=cyclonedds]
# The bridge reads a topic only while a client subscribes to it, so the waits below count the
# loop's own readers; it is stopped (SIGTERM) after the supervisor ends the run.
name: paper_live
environment: {}
defaults:
  run: ../runs/paper_nominal.yaml
  domain: "0"
  mode: realtime
processes:
  - name: bridge
    verb: bridge
    args: [--address, 127.0.0.1, --port, "8765"]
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
