# The 7-DOF nominal case, and a 1 kg tool picked up at the flange (last link, index 6) at t = 2 s:
# m_66 triples, m_44 +50 %, and the shoulder/elbow gravity load grows (the controller's nominal
# model never sees it).
name: seven_dof_payload
duration: 10.0
initial: { q: [0.05, 0.35, -0.35, 0.35, -0.15, 0.35, 0.05], qd: [0.0] }
trajectory:
  type: sine
  amplitude: [0.3, 0.2, 0.3, 0.2, 0.3, 0.2, 0.3]
  omega: [0.8, 0.9, 1.0, 1.1, 1.2, 1.3, 1.4]
  offset: [0.0, 0.4, -0.4, 0.4, -0.2, 0.4, 0.0]
payloads:
  - { at: 2.0, link: 6, mass: 1.0 }
metrics: { window_start: 5.0 }
