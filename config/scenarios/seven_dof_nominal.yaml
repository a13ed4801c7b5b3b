# The 7-DOF arm (seven_dof.urdf): a joint-space sine around a bent posture, amplitudes 0.2–0.3 rad,
# a different frequency per joint (|q̇_d| ≤ 0.42 rad/s, a quarter of the slowest URDF limit),
# offsets away from the zero pose, and a start 0.05 rad off the reference on every joint.
name: seven_dof_nominal
duration: 10.0
initial: { q: [0.05, 0.35, -0.35, 0.35, -0.15, 0.35, 0.05], qd: [0.0] }
trajectory:
  type: sine
  amplitude: [0.3, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3]
  omega: [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]
  offset: [0.0, 0.4, -0.4, 0.4, -0.2, 0.4, 0.0]
metrics: { window_start: 5.0 }
