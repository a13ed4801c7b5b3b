# adaptarm sim config/runs/seven_dof_mujoco.yaml [--controller config/controllers/<c>.yaml]
# The 7-DOF arm on the MuJoCo plant: payload and disturbance (the demo's MuJoCo case).
robot: ../robots/seven_dof_mujoco.yaml
controller: ../controllers/rbf_smc.yaml
scenario: ../scenarios/seven_dof_mujoco.yaml
control_period: 0.001   # 1 kHz control, zero-order hold
plant_substep: 0.0001   # MuJoCo timestep: 10 kHz inside each period
