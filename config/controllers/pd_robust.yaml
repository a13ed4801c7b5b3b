# Floor: no estimate, only K s + K_s sw(s) (and the frame's nominal G(q): PD + gravity compensation).
type: pd_robust
# Frame gains (Λ, K, K_s) are derived from the arm the file runs on (docs/control-law.md,
# "Gains that follow the arm"); the same rule for every method (SPEC §2.3). φ = 0.025 rad/s: the
# dead zone φ/Λ is 1 mrad of e at the derived Λ = 25 rad/s ("The dead zone is an error budget").
# f̂ = the nominal G(q) + what the method learns (or models), for every method ("Nominal gravity +
# learnt residual").
frame: { boundary_layer: tanh, phi: 0.025, start_blend: 1.0, gravity_feedforward: true }
