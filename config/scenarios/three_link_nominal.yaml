# The three-link arm (three_link.urdf: yaw + two pitch joints): a joint-space sine around a bent
# posture, amplitudes 0.2–0.3 rad, a frequency per joint, offsets, a start 0.05 rad off.
name: three_link_nominal
duration: 10.0
initial: { q: [0.05, 0.35, -0.35], qd: [0.0] }
trajectory: { type: sine, amplitude: [0.3, 0.2, 0.3], omega: [0.8, 0.9, 1.0], offset: [0.0, 0.4, -0.4] }
metrics: { window_start: 5.0 }
