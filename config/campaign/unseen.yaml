# The second held-out campaign (docs/control-law.md, "The second held-out set"): written after
# every tuning decision of the first one (heldout.yaml) had been taken, run once and reported as
# it came, never tuned on. Two arms the first set did not have (Franka Panda, UR3e: the lightest
# wrists yet) beside its four, a new seed (new trajectories and start states on every arm), the
# same friction levels, plants and pass rule as heldout.yaml.
#   adaptarm campaign config/campaign/unseen.yaml -j2 -o out/unseen
description: unseen public arms and draws x {low, uniform friction} x 20 random cases x plants
seed: 2026
cases_per_arm: 20
duration: 7.0          # short runs: metrics over the last 2 s, after the start-up transient
window_start: 5.0
control_period: 0.001
plant_substep: 0.0001
plants: [rk4, mujoco]  # the robot file's plant backend replaced, each case on both
arms:
  - ../robots/public/kuka_iiwa14.yaml
  - ../robots/public/kuka_lwr4.yaml
  - ../robots/public/ur5e.yaml
  - ../robots/public/kinova_gen3.yaml
  - ../robots/public/franka_panda.yaml
  - ../robots/public/ur3e.yaml
controllers:
  - ../controllers/rbf_smc.yaml
  - ../controllers/rbf_global.yaml
  - ../controllers/adaptive_fuzzy.yaml
  - ../controllers/wavelet.yaml
  - ../controllers/pd_robust.yaml
  - ../controllers/computed_torque.yaml
friction:
  # low: what config/robots/seven_dof.yaml gives a wrist; uniform: harmonic-drive joints, wrist included
  - { name: low, coulomb: [0.01, 0.03], viscous: [0.005, 0.02] }
  - { name: uniform, coulomb: [0.2, 0.3], viscous: [0.1, 0.5] }
# The controllers are told a friction off the plant's (a real arm's is known to ± tens of % and
# drifts with temperature): per joint and component, the plant's draw × (1 + u), u in [-0.5, 0.5],
# from its own stream (trajectories, starts and plant frictions as without the key).
nominal_friction_error: [-0.5, 0.5]
trajectory:
  amplitude: [0.1, 0.3]
  omega: [0.5, 1.5]
  velocity_fraction: 0.25   # |q̇_d| ≤ a quarter of each joint's velocity limit
  offset_fraction: 0.3
  start_error: [0.01, 0.05]  # rad, and at most 0.016 s × the joint's velocity limit (Λ|e(0)| ≤ 40 % of it)
  start_error_time: 0.016
pass: { worst_rms: 0.05 }
