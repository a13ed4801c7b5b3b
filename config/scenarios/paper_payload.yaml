# Paper §5.2 (a): the nominal case with 1 kg more on link 2 (index 1) from the start.
name: paper_payload
duration: 10.0
initial: { q: [0.1, -0.1], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: 0.5, omega: 1.0 }
payloads:
  - { at: 0.0, link: 1, mass: 1.0 }
metrics: { window_start: 5.0 }
