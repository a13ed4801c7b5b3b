# Universal Robots UR5e from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaign (docs/control-law.md).
name: ur5e
model: urdf
urdf: { file: ur5e.urdf, base_link: base_link_inertia, tip_link: flange }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
