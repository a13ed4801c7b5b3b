# The paper's nominal case held for 30 s: a realtime run long enough to retune by hand
# (README "Retune live"; adaptarm param … while it runs).
name: paper_retune
duration: 30.0
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
metrics: { window_start: 5.0 }
