# Default grid of `adaptarm tune` for a rbf_global controller file: the adaptation gain (log-spaced) ×
# the leakage. Extend it when tune notes a winner on its edge.
params:
  rbf_global.gain: [1, 3, 10, 30, 100, 300, 1000, 3000]
  rbf_global.leakage: [0, 0.01, 0.1]
