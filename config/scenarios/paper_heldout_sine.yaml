# A held-out trajectory for the paper arm (not tuned on): larger, faster sines with phases and an
# offset, from a start 0.05 rad off (config/tune/paper_rbf_smc.yaml's robustness pass).
name: paper_heldout_sine
duration: 10.0
initial: { q: [0.192, 0.635], qd: [0.0, 0.0] }
trajectory: { type: sine, amplitude: [0.48, 0.32], omega: [1.36, 1.53], phase: [0.3, 1.1], offset: [0.0, 0.4] }
metrics: { window_start: 5.0 }
