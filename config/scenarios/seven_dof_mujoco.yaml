# The 7-DOF payload case (seven_dof_payload.yaml: 1 kg tool at the flange at t = 2 s) on the MuJoCo
# plant, with the disturbance of seven_dof_disturbance.yaml from t = 5 s: both events reach MuJoCo as
# they reach the RK4 plant (a point mass joining the link's body; a torque subtracted from τ).
name: seven_dof_mujoco
duration: 10.0
initial: { q: [0.05, 0.35, -0.35, 0.35, -0.15, 0.35, 0.05], qd: [0.0] }
trajectory:
  type: sine
  amplitude: [0.3, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3]
  omega: [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]
  offset: [0.0, 0.4, -0.4, 0.4, -0.2, 0.4, 0.0]
payloads:
  - { at: 2.0, link: 6, mass: 1.0 }
disturbances:
  - { id: seven_dof_d, kind: sine, amplitude: [1.9, 16.0, 0.6, 2.6, 0.06, 0.038, 0.005], omega: 10.0, start: 5.0 }
metrics: { window_start: 5.0 }
