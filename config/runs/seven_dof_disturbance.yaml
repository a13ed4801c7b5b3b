# adaptarm sim config/runs/seven_dof_disturbance.yaml [--controller config/controllers/<c>.yaml]
robot: ../robots/seven_dof.yaml
controller: ../controllers/rbf_smc.yaml
scenario: ../scenarios/seven_dof_disturbance.yaml
control_period: 0.001   # 1 kHz control, zero-order hold
