# Paper §5.1 on the paper's two-link arm, with the paper's gains (the controller files derive theirs
# from the arm; these are the numbers the paper table is reported with, docs/control-law.md).
# adaptarm sim config/runs/paper_nominal.yaml [--controller config/controllers/<c>.yaml]
robot: ../robots/two_link_paper.yaml
controller: ../controllers/rbf_smc.yaml
scenario: ../scenarios/paper_nominal.yaml
control_period: 0.001   # 1 kHz control, zero-order hold
plant_substep: 0.0001   # RK4 at 10 kHz inside each period
controller_overrides:   # applied to whichever controller runs this case
  # The paper's frame (λ = 5, K = 20) and K_s = 1 (the theory's bound assuming ε0 = 0), the
  # same for every method; adaptation on s itself (no dead zone) and the paper's f̂ (no nominal
  # gravity feed-forward), as in the paper.
  frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05, dead_zone: false, start_blend: 0,
           gravity_feedforward: false }
  # Each method's gains as tuned on the declared grid (docs/control-law.md), raw (not
  # inertia-scaled); RBF-SMC with the paper's diagonal layouts and the plain gradient law.
  rbf_smc:
    mass: { layout: diagonal, levels: [-1.0, -0.5, 0.0, 0.5, 1.0], widths: [1.0] }
    coriolis: { layout: diagonal, levels: [-1.0, -0.5, 0.0, 0.5, 1.0], widths: [1.0] }
    gravity: { layout: diagonal, levels: [-1.0, -0.5, 0.0, 0.5, 1.0], widths: [1.0] }
    friction: { layout: diagonal, levels: [-1.0, -0.5, 0.0, 0.5, 1.0], widths: [1.0] }
    gain_mass: 500.0
    gain_coriolis: 500.0
    gain_gravity: 500.0
    gain_friction: 500.0
    leakage: 0.01
    scale_by_inertia: false
    normalisation: 0.0
    project_mass: false
    weight_bound_margin: 0.0
    coulomb_width: 0.0       # the paper's smooth F̂ (no Coulomb feature, docs/control-law.md)
    friction_at_reference: false  # the paper's F̂(q̇), at the measured velocity
    symmetric_mass: false    # the paper's n² M̂ columns
  rbf_global: { gain: 500.0, leakage: 0.0, scale_by_inertia: false }
  adaptive_fuzzy: { gain: 200.0, leakage: 0.0, scale_by_inertia: false }
  wavelet: { gain: 200.0, leakage: 0.0, scale_by_inertia: false }
