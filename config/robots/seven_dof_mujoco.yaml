# The arm of seven_dof.yaml stepped by MuJoCo instead of adaptarm's RK4 (plant backend, docs/plant.md):
# MuJoCo loads the same URDF chain; the controllers keep the URDF's KDL model as their nominal one.
# The friction is MuJoCo's own: damping (viscous) and frictionloss (Coulomb, a constraint the solver
# sizes each step), the numbers of seven_dof.yaml; armature is the motors' reflected rotor inertia,
# which the URDF (and so the controller's nominal model) does not have.
name: seven_dof_mujoco
model: urdf
urdf: { file: seven_dof.urdf, base_link: base_link, tip_link: flange }
friction:
  - { coulomb: 0.4, viscous: 0.2 }
  - { coulomb: 0.4, viscous: 0.2 }
  - { coulomb: 0.2, viscous: 0.1 }
  - { coulomb: 0.2, viscous: 0.1 }
  - { coulomb: 0.05, viscous: 0.02 }
  - { coulomb: 0.02, viscous: 0.01 }
  - { coulomb: 0.01, viscous: 0.005 }
plant:
  backend: mujoco
  integrator: euler            # MuJoCo's default (semi-implicit Euler), timestep = the run's plant_substep
  armature: [0.02, 0.02, 0.01, 0.01, 0.002, 0.002, 0.0005]   # kg·m²
safety: { tracking_error: 1.0 }
