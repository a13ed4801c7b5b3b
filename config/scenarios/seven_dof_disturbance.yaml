# The 7-DOF nominal case plus d(t) = a_i sin(10 t) from t = 5 s, sized to the arm: a_i = 5 rad/s² ×
# m_ii at the start posture (m_ii = 0.37, 3.2, 0.12, 0.51, 0.012, 0.0077, 0.001 kg·m²), the
# relative size of the paper's 20 N·m on its 2–8 kg·m² joints. A flat 20 N·m would be 20 000 rad/s²
# on joint 7.
name: seven_dof_disturbance
duration: 10.0
initial: { q: [0.05, 0.35, -0.35, 0.35, -0.15, 0.35, 0.05], qd: [0.0] }
trajectory:
  type: sine
  amplitude: [0.3, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3]
  omega: [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]
  offset: [0.0, 0.4, -0.4, 0.4, -0.2, 0.4, 0.0]
disturbances:
  - { id: seven_dof_d, kind: sine, amplitude: [1.9, 16.0, 0.6, 2.6, 0.06, 0.038, 0.005], omega: 10.0, start: 5.0 }
metrics: { window_start: 5.0 }
