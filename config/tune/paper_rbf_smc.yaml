# The declared grid of the paper comparison (docs/control-law.md, "Comparison protocol"): one
# adaptation gain Φ for all four RBF-SMC networks × the leakage, 27 points. Reproduce the shipped
# defaults: adaptarm tune config/runs/paper_nominal.yaml --grid config/tune/paper_rbf_smc.yaml -o out/
description: paper RBF-SMC grid (Φ_M = Φ_C = Φ_G = Φ_F = Φ, leakage k)
params:
  rbf_smc.gain_mass: [1, 2, 5, 10, 20, 50, 100, 200, 500]
  rbf_smc.leakage: [0, 0.01, 0.1]
same_as:
  rbf_smc.gain_coriolis: rbf_smc.gain_mass
  rbf_smc.gain_gravity: rbf_smc.gain_mass
  rbf_smc.gain_friction: rbf_smc.gain_mass
held_out:
  - { run: ../runs/paper_payload.yaml }
  - { run: ../runs/paper_disturbance.yaml }
  - { name: start_off, initial: { q: [0.3, -0.4], qd: [0.5, -0.5] } }
