#include "weight_kernels.hpp"

#include <cmath>
#include <cstddef>

// An AVX2 clone beside the baseline ISA, chosen at load time (GCC on x86-64; elsewhere one plain
// function). "avx2" does not enable FMA, and this file is compiled with -ffp-contract=off anyway.
// The weight-kernel test compiles this file once per ISA with both macros given (one clone each,
// called explicitly, the AVX2 one with this same target: tests/controller/weight_kernels_*.cpp).
#define ADAPTARM_AVX2_TARGET "avx2"
#ifndef ADAPTARM_ELEMENTWISE_CLONES
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ADAPTARM_ELEMENTWISE_CLONES __attribute__((target_clones(ADAPTARM_AVX2_TARGET, "default")))
#define ADAPTARM_INLINE inline __attribute__((always_inline))  // compiled into each clone
#else
#define ADAPTARM_ELEMENTWISE_CLONES
#define ADAPTARM_INLINE inline
#endif
#endif

namespace adaptarm::controller::kernels {

namespace {
// Four doubles as one value (GCC/Clang vector extension): one AVX2 register in the avx2 clone,
// two SSE2 registers in the baseline one; every operation is elementwise, so both give the same
// bits. Loaded and stored unaligned, and may alias double.
typedef double Vec4 __attribute__((vector_size(32), aligned(8), may_alias));

constexpr int kLanes = 8;  // partial sums per column: two Vec4
constexpr int kBlock = 4;  // columns per pass: independent chains, each load of h serves all four

ADAPTARM_INLINE Vec4 load(const double* p) { return *reinterpret_cast<const Vec4*>(p); }
ADAPTARM_INLINE void store(double* p, Vec4 v) { *reinterpret_cast<Vec4*>(p) = v; }
ADAPTARM_INLINE Vec4 splat(double x) { return Vec4{x, x, x, x}; }

typedef long long Long4 __attribute__((vector_size(32), aligned(8), may_alias));
typedef int Int4 __attribute__((vector_size(16), aligned(4), may_alias));

// Eigen 3.4's packet exp (pexp_double on SSE2, without FMA: the code the Gaussian layers ran
// through Eigen's array exp) lane by lane, operation for operation: its min/max (NaN order
// included), its floor by ±2^52 and its ldexp by four power-of-two factors.
ADAPTARM_INLINE Vec4 exp4(Vec4 x_in) {
  const Vec4 one = splat(1), zero = splat(0);
  const Vec4 high = splat(709.784), low = splat(-709.784);
  Vec4 x = high < x_in ? high : x_in;  // pmin(x, high)
  x = low > x ? low : x;               // pmax(x, low)
  Vec4 fx = splat(1.4426950408889634073599) * x + splat(0.5);
  {  // pfloor: print(fx) = (|fx| + 2^52) − 2^52 with fx's sign (fx itself past 2^52), less one where above
    const Vec4 limit = splat(4503599627370496.0);
    const Vec4 magnitude = reinterpret_cast<Vec4>(reinterpret_cast<Long4>(fx) & 0x7fffffffffffffffLL);
    Vec4 rounded = (magnitude + limit) - limit;  // (IEEE: not folded, there is no -ffast-math here)
    rounded = magnitude < limit ? (fx < zero ? -rounded : rounded) : fx;
    fx = rounded - (rounded > fx ? one : zero);
  }
  x = x - fx * splat(0.693145751953125);
  x = x - fx * splat(1.42860682030941723212e-6);
  const Vec4 x2 = x * x;
  Vec4 px = splat(1.26177193074810590878e-4) * x2 + splat(3.02994407707441961300e-2);
  px = px * x2 + splat(9.99999999999999999910e-1);
  px = px * x;
  Vec4 qx = splat(3.00198505138664455042e-6) * x2 + splat(2.52448340349684104192e-3);
  qx = qx * x2 + splat(2.27265548208155028766e-1);
  qx = qx * x2 + splat(2.00000000000000000009e0);
  x = px / (qx - px);
  x = splat(2) * x + one;
  // pldexp(x, fx): the exponent clamped to ±2099, then 2^b three times and 2^(e − 3b), b = ⌊e/4⌋.
  Vec4 e = splat(-2099) > fx ? splat(-2099) : fx;
  e = splat(2099) < e ? splat(2099) : e;
  const Int4 exponent = __builtin_convertvector(e, Int4);
  const Int4 quarter = exponent >> 2;
  const Int4 rest = exponent - quarter - quarter - quarter;
  const Vec4 c = reinterpret_cast<Vec4>(__builtin_convertvector(quarter + 1023, Long4) << 52);
  const Vec4 c_rest = reinterpret_cast<Vec4>(__builtin_convertvector(rest + 1023, Long4) << 52);
  const Vec4 out = x * c * c * c * c_rest;
  return x_in > out ? x_in : out;  // pmax(out, x): ±inf and NaN inputs
}

// The fixed combination of a column's eight partial sums (lanes 0–3 in lo, 4–7 in hi).
ADAPTARM_INLINE double combine(Vec4 lo, Vec4 hi) {
  const Vec4 pair = lo + hi;  // lanes l and l + 4
  return (pair[0] + pair[2]) + (pair[1] + pair[3]);
}

// Which row goes into which partial sum: rows 8g … 8g + 7 of the full groups into lanes 0 … 7;
// the r = rows mod 8 rows after them into lanes 8 − r … 7, read as the column's last eight rows
// with the first 8 − r lanes masked (rows ≥ 8: no copy, no read past the column).
struct Rows {
  int full = 0, rest = 0, last = 0;  // rows in full groups, rows after them, first of the last eight
  Vec4 keep_lo, keep_hi;             // 1 in the lanes of the last eight that are rest rows, else 0
  Vec4 h_lo, h_hi;                   // h of the last eight rows × keep
  Rows(int rows, const double* h) : full(rows / kLanes * kLanes), rest(rows % kLanes), last(rows - kLanes) {
    for (int l = 0; l < 4; ++l) {
      keep_lo[l] = l >= kLanes - rest ? 1.0 : 0.0;
      keep_hi[l] = l + 4 >= kLanes - rest ? 1.0 : 0.0;
      h_lo[l] = keep_lo[l] != 0 ? h[last + l] : 0.0;
      h_hi[l] = keep_hi[l] != 0 ? h[last + l + 4] : 0.0;
    }
  }
};

template <int Columns>
ADAPTARM_INLINE void dots_block(const double* w, int rows, const double* h, const Rows& r, double* out) {
  Vec4 lo[Columns], hi[Columns];
  for (int q = 0; q < Columns; ++q) lo[q] = hi[q] = splat(0);
  const int full = r.full;
  for (int j = 0; j < full; j += kLanes) {
    const Vec4 h_lo = load(h + j), h_hi = load(h + j + 4);
    for (int q = 0; q < Columns; ++q) {
      lo[q] += load(w + q * rows + j) * h_lo;
      hi[q] += load(w + q * rows + j + 4) * h_hi;
    }
  }
  if (r.rest > 0)
    for (int q = 0; q < Columns; ++q) {  // masked lanes add w·0 = ±0: the sums do not change
      lo[q] += load(w + q * rows + r.last) * r.h_lo;
      hi[q] += load(w + q * rows + r.last + 4) * r.h_hi;
    }
  for (int q = 0; q < Columns; ++q) out[q] = combine(lo[q], hi[q]);
}

// w[:, c] ← (w[:, c] + a_c h)·b_c on `Columns` columns. Elementwise: the rest rows run scalar
// (a masked vector over the last eight would load what the group before just stored, a
// store-forwarding stall).
template <int Columns>
ADAPTARM_INLINE void step_block(double* __restrict w, int rows, const double* __restrict h, int full,
                                const double* step, const double* scale) {
  Vec4 a[Columns], b[Columns];
  for (int q = 0; q < Columns; ++q) a[q] = splat(step[q]), b[q] = splat(scale[q]);
  for (int j = 0; j < full; j += kLanes) {
    const Vec4 h_lo = load(h + j), h_hi = load(h + j + 4);
    for (int q = 0; q < Columns; ++q) {
      double* x = w + q * rows + j;
      const Vec4 u_lo = (load(x) + a[q] * h_lo) * b[q], u_hi = (load(x + 4) + a[q] * h_hi) * b[q];
      store(x, u_lo);
      store(x + 4, u_hi);
    }
  }
  for (int j = full; j < rows; ++j)
    for (int q = 0; q < Columns; ++q) w[q * rows + j] = (w[q * rows + j] + a[q][0] * h[j]) * b[q][0];
}

template <int Columns>
ADAPTARM_INLINE void squared_norms_block(const double* w, int rows, const Rows& r, double* out) {
  Vec4 lo[Columns], hi[Columns];
  for (int q = 0; q < Columns; ++q) lo[q] = hi[q] = splat(0);
  const int full = r.full;
  for (int j = 0; j < full; j += kLanes)
    for (int q = 0; q < Columns; ++q) {
      const Vec4 x_lo = load(w + q * rows + j), x_hi = load(w + q * rows + j + 4);
      lo[q] += x_lo * x_lo;
      hi[q] += x_hi * x_hi;
    }
  if (r.rest > 0)
    for (int q = 0; q < Columns; ++q) {
      const Vec4 x_lo = load(w + q * rows + r.last) * r.keep_lo;  // x·0 = ±0 squares to 0
      const Vec4 x_hi = load(w + q * rows + r.last + 4) * r.keep_hi;
      lo[q] += x_lo * x_lo;
      hi[q] += x_hi * x_hi;
    }
  for (int q = 0; q < Columns; ++q) out[q] = combine(lo[q], hi[q]);
}

// Fewer than eight rows (small arms' layers): the same lanes (row j into lane 8 − rows + j), scalar.
inline double short_dot(const double* x, const double* y, int rows) {
  alignas(32) double lanes[kLanes] = {};
  for (int j = 0; j < rows; ++j) lanes[kLanes - rows + j] += x[j] * y[j];
  return combine(load(lanes), load(lanes + 4));
}
}  // namespace

ADAPTARM_ELEMENTWISE_CLONES
void column_dots(const double* w, int rows, int cols, const double* h, double* out) {
  if (rows < kLanes) {
    for (int c = 0; c < cols; ++c) out[c] = short_dot(w + static_cast<std::ptrdiff_t>(c) * rows, h, rows);
    return;
  }
  const Rows r(rows, h);
  int c = 0;
  for (; c + kBlock <= cols; c += kBlock)
    dots_block<kBlock>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, h, r, out + c);
  for (; c < cols; ++c) dots_block<1>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, h, r, out + c);
}

ADAPTARM_ELEMENTWISE_CLONES
void rank_one_step(double* w, int rows, int cols, const double* h, const double* step, const double* scale) {
  const int full = rows / kLanes * kLanes;
  int c = 0;
  for (; c + kBlock <= cols; c += kBlock)
    step_block<kBlock>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, h, full, step + c, scale + c);
  for (; c < cols; ++c) step_block<1>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, h, full, step + c, scale + c);
}

ADAPTARM_ELEMENTWISE_CLONES
void column_squared_norms(const double* w, int rows, int cols, double* out) {
  if (rows < kLanes) {
    for (int c = 0; c < cols; ++c) {
      const double* x = w + static_cast<std::ptrdiff_t>(c) * rows;
      out[c] = short_dot(x, x, rows);
    }
    return;
  }
  const Rows r(rows, w);  // (only its row split and masks are used)
  int c = 0;
  for (; c + kBlock <= cols; c += kBlock)
    squared_norms_block<kBlock>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, r, out + c);
  for (; c < cols; ++c) squared_norms_block<1>(w + static_cast<std::ptrdiff_t>(c) * rows, rows, r, out + c);
}

namespace {
// (The vector code in an inline helper, as the blocks above: Clang refuses 256-bit values in the
// clone function's own body when it is compiled for one ISA alone, weight_kernels_avx2.cpp.)
ADAPTARM_INLINE void coefficients(int cols, double rate, const double* gain, const double* grad, const double* extra,
                                  double leak, const double* projection, double basis2, const double* bound,
                                  double* norm2, double* step, double* scale) {
  // Leakage implicit, Ŵ_{k+1} = (Ŵ_k + a h)/(1 + μ leak): a contraction for every μ leak ≥ 0,
  // where the explicit factor 1 − μ leak flips the weights' sign past 1 and amplifies them.
  // Four columns per pass, each lane the scalar tail's expressions (a division per column: in
  // vector lanes that costs less than the branch that reused it along a run of equal gains).
  // Where a stepped column leaves its ball, the rescale bound/√n joins the leakage: columns that
  // sit on their balls do so in groups (a saturated part), so their square roots and divisions
  // go four at a time too.
  int c = 0;
  const Vec4 rate4 = splat(rate), leak4 = splat(leak), basis2_4 = splat(basis2), one = splat(1), zero = splat(0);
  for (; c + 4 <= cols; c += 4) {
    const Vec4 mu = rate4 * load(gain + c);
    const Vec4 a = extra ? mu * load(grad + c) + load(extra + c) : mu * load(grad + c);
    Vec4 b = one / (one + mu * leak4);
    Vec4 n2 = b * b * (load(norm2 + c) + a * (splat(2) * load(projection + c) + a * basis2_4));
    n2 = n2 > zero ? n2 : zero;
    const Vec4 radius = load(bound + c), radius2 = radius * radius;
    const auto outside = n2 > radius2;
    if (outside[0] | outside[1] | outside[2] | outside[3]) {
      Vec4 root;
      for (int l = 0; l < 4; ++l) root[l] = std::sqrt(n2[l]);
      b = outside ? b * (radius / root) : b;  // (the other lanes' quotients are not used)
      n2 = outside ? radius2 : n2;
    }
    store(step + c, a);
    store(scale + c, b);
    store(norm2 + c, n2);
  }
  for (; c < cols; ++c) {
    const double mu = rate * gain[c];
    const double a = extra ? mu * grad[c] + extra[c] : mu * grad[c];
    double b = 1 / (1 + mu * leak);
    double n2 = b * b * (norm2[c] + a * (2 * projection[c] + a * basis2));
    n2 = n2 > 0 ? n2 : 0;
    const double radius2 = bound[c] * bound[c];
    if (n2 > radius2) {
      b *= bound[c] / std::sqrt(n2);
      n2 = radius2;
    }
    step[c] = a;
    scale[c] = b;
    norm2[c] = n2;
  }
}

ADAPTARM_INLINE void exp_lanes(double* x, int count) {
  int i = 0;
  for (; i + 4 <= count; i += 4) store(x + i, exp4(load(x + i)));
  if (i < count) {  // the last one to three in the lanes of one more (each lane on its own)
    double lanes[4] = {0, 0, 0, 0};
    for (int l = 0; i + l < count; ++l) lanes[l] = x[i + l];
    store(lanes, exp4(load(lanes)));
    for (int l = 0; i + l < count; ++l) x[i + l] = lanes[l];
  }
}

}  // namespace

ADAPTARM_ELEMENTWISE_CLONES
void step_coefficients(int cols, double rate, const double* gain, const double* grad, const double* extra,
                       double leak, const double* projection, double basis2, const double* bound, double* norm2,
                       double* step, double* scale) {
  coefficients(cols, rate, gain, grad, extra, leak, projection, basis2, bound, norm2, step, scale);
}

ADAPTARM_ELEMENTWISE_CLONES
void exp_in_place(double* x, int count) { exp_lanes(x, count); }

}  // namespace adaptarm::controller::kernels
