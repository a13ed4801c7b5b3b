# The 7-DOF arm of config/robots/seven_dof.urdf for the scale bench (lockstep rate vs joints).
name: seven_dof
model: urdf
urdf: { file: ../../config/robots/seven_dof.urdf, base_link: base_link, tip_link: flange, gravity: [0, 0, -9.81] }
friction: { coulomb: 0.1, viscous: 0.5 }
safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0 }
