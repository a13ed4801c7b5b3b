# The three-link nominal case, and 0.5 kg more at the tool (last link, index 2) from t = 2 s:
# m_33 doubles (0.079 → 0.16 kg·m²), the gravity load on joints 2 and 3 grows.
name: three_link_payload
duration: 10.0
initial: { q: [0.05, 0.35, -0.35], qd: [0.0] }
trajectory: { type: sine, amplitude: [0.3, 0.2, 0.3], omega: [0.8, 0.9, 1.0], offset: [0.0, 0.4, -0.4] }
payloads:
  - { at: 2.0, link: 2, mass: 0.5 }
metrics: { window_start: 5.0 }
