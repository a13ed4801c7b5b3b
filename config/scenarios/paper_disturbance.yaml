# Paper §5.2 (b): the nominal case plus d(t) = 20 sin(10 t) on both joints from t = 5 s.
name: paper_disturbance
duration: 10.0
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
disturbances:
  - { id: paper_d, kind: sine, amplitude: 20.0, omega: 10.0, start: 5.0 }
metrics: { window_start: 5.0 }
