# Option: one RBF network per joint on z_i = [e_i, ė_i, q_d,i, q̇_d,i, q̈_d,i].
type: rbf_global
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
rbf_global: {}
