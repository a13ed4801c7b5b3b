# KUKA LWR 4+ from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaign (docs/control-law.md).
name: kuka_lwr4
model: urdf
urdf: { file: kuka_lwr4.urdf, base_link: lwr_0_link, tip_link: lwr_tool }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
