#include "weight_kernels.hpp"

#include <cstddef>

// An AVX2 clone beside the baseline ISA, chosen at load time (GCC on x86-64; elsewhere one plain
// function). "avx2" does not enable FMA, and this file is compiled with -ffp-contract=off anyway.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ADAPTARM_ELEMENTWISE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define ADAPTARM_ELEMENTWISE_CLONES
#endif

namespace adaptarm::controller::kernels {

ADAPTARM_ELEMENTWISE_CLONES
void rank_one_step(double* w, int rows, int cols, const double* h, const double* step, const double* shrink) {
  for (int c = 0; c < cols; ++c) {
    double* __restrict column = w + static_cast<std::ptrdiff_t>(c) * rows;
    const double* __restrict basis = h;
    const double a = step[c], b = shrink[c];
    for (int j = 0; j < rows; ++j) column[j] = (column[j] + a * basis[j]) * b;
  }
}

ADAPTARM_ELEMENTWISE_CLONES
void rank_one_add(double* w, int rows, int cols, const double* h, const double* step) {
  for (int c = 0; c < cols; ++c) {
    double* __restrict column = w + static_cast<std::ptrdiff_t>(c) * rows;
    const double* __restrict basis = h;
    const double a = step[c];
    for (int j = 0; j < rows; ++j) column[j] = column[j] + a * basis[j];
  }
}

}  // namespace adaptarm::controller::kernels
