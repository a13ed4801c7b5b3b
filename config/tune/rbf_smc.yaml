# Default grid of `adaptarm tune` for an rbf_smc controller file: one adaptation gain for the four
# networks (log-spaced), × the leakage. Extend it when tune notes a winner on its edge.
params:
  rbf_smc.gain_mass: [1, 3, 10, 30, 100, 300, 1000, 3000]
  rbf_smc.leakage: [0, 0.01, 0.1]
same_as:
  rbf_smc.gain_coriolis: rbf_smc.gain_mass
  rbf_smc.gain_gravity: rbf_smc.gain_mass
  rbf_smc.gain_friction: rbf_smc.gain_mass
