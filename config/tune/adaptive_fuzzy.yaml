# Default grid of `adaptarm tune` for a adaptive_fuzzy controller file: the adaptation gain (log-spaced) ×
# the leakage. Extend it when tune notes a winner on its edge.
params:
  adaptive_fuzzy.gain: [1, 3, 10, 30, 100, 300, 1000, 3000]
  adaptive_fuzzy.leakage: [0, 0.01, 0.1]
