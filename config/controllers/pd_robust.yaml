# Floor: f̂ = 0, only K s + K_s sw(s).
type: pd_robust
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
