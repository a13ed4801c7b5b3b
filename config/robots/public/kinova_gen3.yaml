# Kinova Gen3 7-DOF (no vision module) from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaign (docs/control-law.md).
name: kinova_gen3
model: urdf
urdf: { file: kinova_gen3.urdf, base_link: base_link, tip_link: EndEffector_Link }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
