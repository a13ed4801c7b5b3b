# adaptarm sim config/runs/three_link_disturbance.yaml [--controller config/controllers/<c>.yaml]
robot: ../robots/three_link.yaml
controller: ../controllers/rbf_smc.yaml
scenario: ../scenarios/three_link_disturbance.yaml
control_period: 0.001   # 1 kHz control, zero-order hold
