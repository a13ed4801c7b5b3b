# The paper's two-link arm (§5.1): point masses at the link tips, vertical plane, q1 from the
# horizontal. G1 uses cos(q1) (the Lagrangian); paper_typo_g1: true reproduces the printed cos(q2).
name: two_link_paper
model: two_link_paper
two_link: { m1: 3.0, m2: 2.0, l1: 0.8, l2: 1.0, g: 10.0, paper_typo_g1: false }
friction: { coulomb: 0.5, viscous: 0.0 }       # F(q̇) = 0.5 sgn(q̇)
disturbances:                                  # T_d = 0.5 sin t on both joints, always on
  - { id: paper_td, kind: sine, amplitude: 0.5, omega: 1.0 }
# Supervisor limits (SPEC §8): generous for the paper's experiments, tight enough to catch a
# diverging controller (the paper's torques stay below ~300 N·m, errors below 1 rad).
safety: { torque: 500.0, velocity: 20.0, tracking_error: 2.0 }
# The actuators saturate at the supervisor's torque limit: a controller clamps there (and stops
# adapting into the limit) instead of commanding more and being e-stopped.
effort_limit: 500.0
