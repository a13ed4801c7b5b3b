# Paper §5.1 simulation case: q_d = 0.5 sin t on both joints, q(0) = [0.1, -0.1], q̇(0) = 0.
name: paper_nominal
duration: 10.0
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
metrics: { window_start: 5.0 }
