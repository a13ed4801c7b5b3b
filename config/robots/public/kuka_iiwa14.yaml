# KUKA LBR iiwa 14 R820 from public descriptions (README.md here names the source).
# Friction: the same Coulomb + viscous on every joint, wrist included (what harmonic-drive
# joints show): the "uniform" level of the held-out campaign (docs/control-law.md).
name: kuka_iiwa14
model: urdf
urdf: { file: kuka_iiwa14.urdf, base_link: iiwa_link_0, tip_link: iiwa_link_ee }
friction: { coulomb: 0.25, viscous: 0.3 }
safety: { tracking_error: 1.0 }
