# PD + robust term with gains a 1 kHz loop can carry on the light distal links of the 7- and
# 16-joint bench arms (K·T / m_ii < 1 at their smallest inertias). For the lockstep-rate rows only:
# it does not track well (no gravity model); the rate and the equality with `sim` are measured.
type: pd_robust
frame: { lambda: 5.0, K: 0.2, Ks: 0.05, boundary_layer: tanh, phi: 0.05 }
