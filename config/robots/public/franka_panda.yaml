# Franka Emika Panda (FER) from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaigns (docs/control-law.md).
name: franka_panda
model: urdf
urdf: { file: franka_panda.urdf, base_link: panda_link0, tip_link: panda_link8 }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
