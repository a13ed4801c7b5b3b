// controller/src/weight_kernels.cpp compiled as its baseline (x86-64 SSE2) clone alone, in
// namespace kernels_baseline, so test_weight_kernels.cpp calls it explicitly on an AVX2 machine.
#define ADAPTARM_ELEMENTWISE_CLONES
#define ADAPTARM_INLINE inline __attribute__((always_inline))
#define kernels kernels_baseline
#include "weight_kernels.cpp"
