# Default grid of `adaptarm tune` for an rbf_smc controller file: one adaptation gain for the four
# networks (log-spaced), × the leakage. Extend it when tune notes a winner on its edge.
# On config/runs/seven_dof_nominal.yaml the best score is at Φ = 3000, k = 0.1, interior on both
# axes (Φ = 10000 is e-stopped within 10 steps, k = 1 tracks worse); the robustness pass below
# picks Φ = 1000, k = 0.1 (docs/control-law.md).
params:
  rbf_smc.gain_mass: [1, 3, 10, 30, 100, 300, 1000, 3000, 10000]
  rbf_smc.leakage: [0, 0.01, 0.1, 1]
same_as:
  rbf_smc.gain_coriolis: rbf_smc.gain_mass
  rbf_smc.gain_gravity: rbf_smc.gain_mass
  rbf_smc.gain_friction: rbf_smc.gain_mass
  rbf_smc.gain_coulomb: rbf_smc.gain_mass   # the Coulomb feature learnt with F̂ (its own gain since issue 19)
# The tuning run's arm at the held-out campaign's two friction levels (docs/control-law.md,
# "Friction that learns"): the same Coulomb + viscous on every joint, low and uniform.
held_out:
  - { name: low_friction, friction: { coulomb: 0.02, viscous: 0.01 } }
  - { name: uniform_friction, friction: { coulomb: 0.25, viscous: 0.3 } }
# No winner next to its divergence point: the next larger Φ must complete every case too (and
# held-out cases given with --held-out stay within 0.05 rad).
robustness:
  held_out_limit: 0.05
  margin: [rbf_smc.gain_mass]
