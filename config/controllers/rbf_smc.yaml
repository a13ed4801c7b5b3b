# The paper's controller: structured RBF networks for M̂(q), Ĉ(q,q̇), Ĝ(q), F̂(q̇) + sliding-mode
# robust term (docs/control-law.md). Adaptation gains from the declared tuning grid.
type: rbf_smc
frame: { lambda: 5.0, K: 20.0, Ks: 1.0, boundary_layer: tanh, phi: 0.05 }   # shared by every method (SPEC §2.3)
rbf_smc: {}
