# Baseline WN: product Mexican-hat wavelet network on [q_i, q̇_i], adaptive translations/dilations.
type: wavelet
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
wavelet: {}
