# The three-link arm of three_link.urdf (yaw + two pitch joints, solid links). Only the URDF,
# friction and limits: the controller files derive their gains from the URDF's inertia.
name: three_link
model: urdf
urdf: { file: three_link.urdf, base_link: base_link, tip_link: tool }
friction:
  - { coulomb: 0.3, viscous: 0.1 }
  - { coulomb: 0.2, viscous: 0.1 }
  - { coulomb: 0.05, viscous: 0.02 }
# Supervisor limits (SPEC §8): the URDF's efforts and velocities are the torque clamp and the
# velocity limit; 1 rad of tracking error means the controller has lost the arm.
safety: { tracking_error: 1.0 }
