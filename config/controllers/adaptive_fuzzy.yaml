# Baseline AF: normalised Gaussian fuzzy basis on [q_i, q̇_i], 25 rules per joint.
type: adaptive_fuzzy
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
adaptive_fuzzy: {}
