# Default grid of `adaptarm tune` for a wavelet controller file: the adaptation gain (log-spaced) ×
# the leakage. Extend it when tune notes a winner on its edge.
params:
  wavelet.gain: [1, 3, 10, 30, 100, 300, 1000, 3000]
  wavelet.leakage: [0, 0.01, 0.1]
