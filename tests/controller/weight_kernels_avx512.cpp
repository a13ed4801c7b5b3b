// controller/src/weight_kernels.cpp compiled as its AVX-512 clone alone, in namespace
// kernels_avx512, so test_weight_kernels.cpp calls it explicitly whatever clone the loader picks.
// (ADAPTARM_AVX512_TARGET: the library's own clone target, defined in the file included below)
#define ADAPTARM_ELEMENTWISE_CLONES __attribute__((target(ADAPTARM_AVX512_TARGET)))
#define ADAPTARM_INLINE inline __attribute__((always_inline))
#define kernels kernels_avx512
#include "weight_kernels.cpp"
