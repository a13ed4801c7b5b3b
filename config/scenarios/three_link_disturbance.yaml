# The three-link nominal case plus d(t) = a_i sin(10 t) from t = 5 s, sized to the arm: a_i =
# 5 rad/s² × m_ii at the start posture (m_ii = 0.89, 0.94, 0.079 kg·m²), the relative size of the
# paper's 20 N·m on its 2–8 kg·m² joints.
name: three_link_disturbance
duration: 10.0
initial: { q: [0.05, 0.35, -0.35], qd: [0.0] }
trajectory: { type: sine, amplitude: [0.3, 0.2, 0.3], omega: [0.8, 0.9, 1.0], offset: [0.0, 0.4, -0.4] }
disturbances:
  - { id: three_link_d, kind: sine, amplitude: [4.5, 4.7, 0.4], omega: 10.0, start: 5.0 }
metrics: { window_start: 5.0 }
