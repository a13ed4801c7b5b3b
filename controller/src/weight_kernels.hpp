#pragma once
// The adaptive laws' per-weight loops (thousands of weights at 7 joints: the step's bulk), as
// plain contiguous loops the compiler vectorises. Each output element is one fixed sequence of
// IEEE operations — no reductions, no FMA contraction (-ffp-contract=off on weight_kernels.cpp)
// — so the AVX2 clone the CPU may pick gives bit-identical results to the baseline (SSE2) one:
// a lockstep run on one machine equals its sim on another.

namespace adaptarm::controller::kernels {

/// w[:, c] ← (w[:, c] + step[c]·h)·shrink[c] for every column c < cols of the column-major
/// rows × cols matrix w (h: rows): the laws' gradient step with implicit leakage.
void rank_one_step(double* w, int rows, int cols, const double* h, const double* step, const double* shrink);

/// w[:, c] ← w[:, c] + step[c]·h (the projection's minimum-norm weight change).
void rank_one_add(double* w, int rows, int cols, const double* h, const double* step);

}  // namespace adaptarm::controller::kernels
