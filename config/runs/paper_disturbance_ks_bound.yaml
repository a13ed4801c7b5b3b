# Paper §5.2 (b) with the robust gain at the theory's bound for this case instead of K_s = 1
# (docs/control-law.md): K_s ≥ ε0 + |T_d| + F_c = 0 + (0.5 + 20) + 0.5 = 21 N·m, with ε0 = 0 assumed
# as for K_s = 1 in the other paper runs (whose bound, 0.5 + 0.5 = 1 N·m, is the K_s they use).
# The same K_s and φ for every method.
# adaptarm sim config/runs/paper_disturbance_ks_bound.yaml [--controller config/controllers/<c>.yaml]
extends: paper_disturbance.yaml
controller_overrides:
  frame: { Ks: 21.0 }
