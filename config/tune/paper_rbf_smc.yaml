# The declared grid of the paper comparison (docs/control-law.md, "Comparison protocol"): one
# adaptation gain Φ for all four RBF-SMC networks × the leakage, 33 points, with the robustness
# pass a default must survive. Reproduce the shipped defaults:
#   adaptarm tune config/runs/paper_nominal.yaml --grid config/tune/paper_rbf_smc.yaml -o out/
description: paper RBF-SMC grid (Φ_M = Φ_C = Φ_G = Φ_F = Φ, leakage k)
params:
  rbf_smc.gain_mass: [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000]
  rbf_smc.leakage: [0, 0.01, 0.1]
  # The paper's start (zero weights, 0.1 rad off the reference) and f̂ (no nominal gravity), as
  # config/runs/paper_*.yaml set them: a point's file is the shipped rbf_smc.yaml, whose own keys
  # win over the run's overrides.
  frame.start_blend: [0]
  frame.gravity_feedforward: [false]
same_as:
  rbf_smc.gain_coriolis: rbf_smc.gain_mass
  rbf_smc.gain_gravity: rbf_smc.gain_mass
  rbf_smc.gain_friction: rbf_smc.gain_mass
  rbf_smc.gain_coulomb: rbf_smc.gain_mass   # the Coulomb feature learnt with F̂ (its own gain since issue 19)
held_out:
  - { run: ../runs/paper_payload.yaml }
  - { run: ../runs/paper_disturbance.yaml }
  - { scenario: ../scenarios/paper_heldout_sine.yaml }
  - { name: start_off, initial: { q: [0.3, -0.4], qd: [0.5, -0.5] } }
  # Starts far from the reference (1–1.5 rad off): where M̂ winds up (no projection in the
  # paper's law), a joint saturates and stays there (≈ 0.135 rad RMS: Φ = 2000, or k = 0).
  - { name: start_far_down, initial: { q: [-1.0, -1.0] } }
  - { name: start_far_up, initial: { q: [1.5, 0.0] } }
# A default must pass every case with margin: held-out worst RMS e ≤ 0.05 rad (the bound of the
# shipped-arm tests: a tenth of the PD floor's deflection), and the next larger Φ passes too.
robustness:
  held_out_limit: 0.05
  margin: [rbf_smc.gain_mass]
