# The same arm from its URDF (urdfdom + KDL): must match two_link_paper.yaml to 1e-9.
name: two_link_paper_urdf
model: urdf
urdf: { file: two_link_paper.urdf, base_link: base_link, tip_link: tip, gravity: [0, 0, -10] }
friction: { coulomb: 0.5, viscous: 0.0 }
disturbances:
  - { id: paper_td, kind: sine, amplitude: 0.5, omega: 1.0 }
safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0 }
# The actuators saturate at the supervisor's torque limit: a controller clamps there (and stops
# adapting into the limit) instead of commanding more and being e-stopped.
effort_limit: 500.0
