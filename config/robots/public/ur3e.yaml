# Universal Robots UR3e from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaigns (docs/control-law.md).
name: ur3e
model: urdf
urdf: { file: ur3e.urdf, base_link: base_link_inertia, tip_link: flange }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
