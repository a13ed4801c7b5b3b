# PD + robust term for the lockstep-rate rows of the scale bench (7- and 16-joint arms): no model
# (no gravity term), a slow sliding surface (λ = 5), and K, K_s left to the arm: each joint's
# gains derived from its effective inertia (K·T/m_eff = 0.1, K_s = K·φ), so the light distal
# links (down to 4e-4 kg·m² on sixteen_dof) pass the discrete-time check a 1 kHz loop needs.
# It does not track well; the rate and the equality with `sim` are what is measured.
type: pd_robust
frame: { lambda: 5.0, boundary_layer: tanh, phi: 0.05 }
