# Ideal: f̂ = f with the exact model and friction (the plant's own; not available on a real arm).
type: computed_torque
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
