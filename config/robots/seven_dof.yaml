# The 7-DOF arm of seven_dof.urdf (cobot proportions, 1.3 m reach). Only the URDF, friction and
# limits: the controller files derive their gains from the URDF's inertia.
name: seven_dof
model: urdf
urdf: { file: seven_dof.urdf, base_link: base_link, tip_link: flange }
# Joint friction shrinks with the joint (gearbox and bearing size): the wrist moves 0.001 kg·m².
friction:
  - { coulomb: 0.4, viscous: 0.2 }
  - { coulomb: 0.4, viscous: 0.2 }
  - { coulomb: 0.2, viscous: 0.1 }
  - { coulomb: 0.2, viscous: 0.1 }
  - { coulomb: 0.05, viscous: 0.02 }
  - { coulomb: 0.02, viscous: 0.01 }
  - { coulomb: 0.01, viscous: 0.005 }
safety: { tracking_error: 1.0 }
