#pragma once
// The adaptive laws' per-weight loops (thousands of weights at 7 joints: the step's bulk), as
// plain contiguous loops the compiler vectorises. Each output element is one fixed sequence of
// IEEE operations — no reassociated reductions, no FMA contraction (-ffp-contract=off on
// weight_kernels.cpp) — so the AVX-512 or AVX2 clone the CPU may pick gives bit-identical results
// to the baseline (SSE2) one: a lockstep run on one machine equals its sim on another.
//
// Matrices are column-major rows × cols (Eigen's default), one column per network output.

namespace adaptarm::controller::kernels {

/// out[c] = w[:, c]ᵀh for every column c < cols. Each sum runs in one fixed order whatever the
/// vector width: eight partial sums, rows of the full groups of eight into lane j mod 8, the
/// r = rows mod 8 rows after them into lanes 8 − r … 7 (row j into lane j − rows + 8), each lane
/// in row order, then ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)).
void column_dots(const double* w, int rows, int cols, const double* h, double* out);

/// w[:, c] ← (w[:, c] + step[c]·h)·scale[c] for every column c < cols (h: rows): the laws'
/// gradient step with implicit leakage (and the ball's rescale folded into scale).
void rank_one_step(double* w, int rows, int cols, const double* h, const double* step, const double* scale);

/// out[c] = ‖w[:, c]‖², each sum in column_dots' order.
void column_squared_norms(const double* w, int rows, int cols, double* out);

/// The per-column coefficients of one step of the laws (the O(columns) part, four columns per
/// pass; a square root and a division more where a column of the four leaves its ball). With μ_c = rate·gain[c], a_c = μ_c·grad[c] + extra[c] (extra may be null) and the
/// implicit leakage b_c = 1/(1 + μ_c·leak), the stepped column b(w + a h) has the squared norm
/// n_c = b²(‖w‖² + a(2 wᵀh + a‖h‖²)) — from norm2[c] = ‖w‖², projection[c] = wᵀh and
/// basis2 = ‖h‖², without a pass over w. Where n_c exceeds bound[c]², the ball's rescale
/// bound/√n_c joins the leakage. Writes step[c] = a_c, scale[c] = b_c·(rescale) and
/// norm2[c] = the stepped column's squared norm (bound² where rescaled).
void step_coefficients(int cols, double rate, const double* gain, const double* grad, const double* extra,
                       double leak, const double* projection, double basis2, const double* bound, double* norm2,
                       double* step, double* scale);

/// x[i] ← e^{x[i]} for i < count, each exactly as Eigen 3.4's packet exp on SSE2 without FMA
/// (pexp_double: the value the Gaussian layers got from Eigen's array exp), in every clone; within
/// 2 ulp of std::exp, not equal to it. Eight per pass (one register in the AVX-512 clone), then four.
void exp_in_place(double* x, int count);

}  // namespace adaptarm::controller::kernels
