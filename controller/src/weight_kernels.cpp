#include "weight_kernels.hpp"

#include <cmath>
#include <cstddef>

// AVX-512 and AVX2 clones beside the baseline ISA, chosen at load time (GCC on x86-64; elsewhere
// one plain function). Neither "avx512f" nor "avx2" enables FMA, and this file is compiled with
// -ffp-contract=off anyway. The weight-kernel test compiles this file once per ISA with both
// macros given (one clone each, called explicitly, with these same targets:
// tests/controller/weight_kernels_*.cpp).
#define ADAPTARM_AVX2_TARGET "avx2"
#define ADAPTARM_AVX512_TARGET "avx512f"
#ifndef ADAPTARM_ELEMENTWISE_CLONES
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define ADAPTARM_ELEMENTWISE_CLONES \
  __attribute__((target_clones(ADAPTARM_AVX512_TARGET, ADAPTARM_AVX2_TARGET, "default")))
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

constexpr int kLanes = 8;  // partial sums per column: one Vec8
constexpr int kBlock = 4;  // columns per pass: independent chains, each load of h serves all four

// Eight doubles, a column's eight partial sums (and the exponential's widest pass): one AVX-512
// register in the avx512f clone, two AVX2 or four SSE2 registers in the others.
typedef double Vec8 __attribute__((vector_size(64), aligned(8), may_alias));

ADAPTARM_INLINE Vec4 load(const double* p) { return *reinterpret_cast<const Vec4*>(p); }
ADAPTARM_INLINE void store(double* p, Vec4 v) { *reinterpret_cast<Vec4*>(p) = v; }
ADAPTARM_INLINE Vec4 splat(double x) { return Vec4{x, x, x, x}; }
ADAPTARM_INLINE Vec8 load8(const double* p) { return *reinterpret_cast<const Vec8*>(p); }
ADAPTARM_INLINE void store8(double* p, Vec8 v) { *reinterpret_cast<Vec8*>(p) = v; }
ADAPTARM_INLINE Vec8 splat8(double x) { return Vec8{} + x; }

typedef long long Long4 __attribute__((vector_size(32), aligned(8), may_alias));
typedef int Int4 __attribute__((vector_size(16), aligned(4), may_alias));
typedef long long Long8 __attribute__((vector_size(64), aligned(8), may_alias));
typedef int Int8 __attribute__((vector_size(32), aligned(4), may_alias));
template <int N> struct Lanes;  // (by count: a vector type with attributes is no template argument)
template <> struct Lanes<4> { typedef Vec4 Double; typedef Long4 Long; typedef Int4 Int; };
template <> struct Lanes<8> { typedef Vec8 Double; typedef Long8 Long; typedef Int8 Int; };

// Eigen 3.4's packet exp (pexp_double on SSE2, without FMA: the code the Gaussian layers ran
// through Eigen's array exp) lane by lane, operation for operation: its min/max (NaN order
// included), its floor by ±2^52 and its ldexp by four power-of-two factors.
template <int N>
ADAPTARM_INLINE typename Lanes<N>::Double exp_packet(typename Lanes<N>::Double x_in) {
  typedef typename Lanes<N>::Double V;
  typedef typename Lanes<N>::Long Long;
  typedef typename Lanes<N>::Int Int;
  const auto splat = [](double value) { return V{} + value; };
  const V one = splat(1), zero = splat(0);
  const V high = splat(709.784), low = splat(-709.784);
  V x = high < x_in ? high : x_in;  // pmin(x, high)
  x = low > x ? low : x;            // pmax(x, low)
  V fx = splat(1.4426950408889634073599) * x + splat(0.5);
  {  // pfloor: print(fx) = (|fx| + 2^52) − 2^52 with fx's sign (fx itself past 2^52), less one where above
    const V limit = splat(4503599627370496.0);
    const V magnitude = reinterpret_cast<V>(reinterpret_cast<Long>(fx) & 0x7fffffffffffffffLL);
    V rounded = (magnitude + limit) - limit;  // (IEEE: not folded, there is no -ffast-math here)
    rounded = magnitude < limit ? (fx < zero ? -rounded : rounded) : fx;
    fx = rounded - (rounded > fx ? one : zero);
  }
  x = x - fx * splat(0.693145751953125);
  x = x - fx * splat(1.42860682030941723212e-6);
  const V x2 = x * x;
  V px = splat(1.26177193074810590878e-4) * x2 + splat(3.02994407707441961300e-2);
  px = px * x2 + splat(9.99999999999999999910e-1);
  px = px * x;
  V qx = splat(3.00198505138664455042e-6) * x2 + splat(2.52448340349684104192e-3);
  qx = qx * x2 + splat(2.27265548208155028766e-1);
  qx = qx * x2 + splat(2.00000000000000000009e0);
  x = px / (qx - px);
  x = splat(2) * x + one;
  // pldexp(x, fx): the exponent clamped to ±2099, then 2^b three times and 2^(e − 3b), b = ⌊e/4⌋.
  V e = splat(-2099) > fx ? splat(-2099) : fx;
  e = splat(2099) < e ? splat(2099) : e;
  const Int exponent = __builtin_convertvector(e, Int);
  const Int quarter = exponent >> 2;
  const Int rest = exponent - quarter - quarter - quarter;
  const V c = reinterpret_cast<V>(__builtin_convertvector(quarter + 1023, Long) << 52);
  const V c_rest = reinterpret_cast<V>(__builtin_convertvector(rest + 1023, Long) << 52);
  const V out = x * c * c * c * c_rest;
  return x_in > out ? x_in : out;  // pmax(out, x): ±inf and NaN inputs
}

// The fixed combination of a column's eight partial sums.
ADAPTARM_INLINE double combine(Vec8 lanes) {
  const Vec4 pair = Vec4{lanes[0], lanes[1], lanes[2], lanes[3]} + Vec4{lanes[4], lanes[5], lanes[6], lanes[7]};  // l, l + 4
  return (pair[0] + pair[2]) + (pair[1] + pair[3]);
}

// Which row goes into which partial sum: rows 8g … 8g + 7 of the full groups into lanes 0 … 7;
// the r = rows mod 8 rows after them into lanes 8 − r … 7, read as the column's last eight rows
// with the first 8 − r lanes masked (rows ≥ 8: no copy, no read past the column).
struct Rows {
  int full = 0, rest = 0, last = 0;  // rows in full groups, rows after them, first of the last eight
  Vec8 keep;                         // 1 in the lanes of the last eight that are rest rows, else 0
  Vec8 h_last;                       // h of the last eight rows × keep
  Rows(int rows, const double* h) : full(rows / kLanes * kLanes), rest(rows % kLanes), last(rows - kLanes) {
    for (int l = 0; l < kLanes; ++l) {
      keep[l] = l >= kLanes - rest ? 1.0 : 0.0;
      h_last[l] = keep[l] != 0 ? h[last + l] : 0.0;
    }
  }
};

template <int Columns>
ADAPTARM_INLINE void dots_block(const double* w, int rows, const double* h, const Rows& r, double* out) {
  Vec8 sum[Columns];
  for (int q = 0; q < Columns; ++q) sum[q] = splat8(0);
  const int full = r.full;
  for (int j = 0; j < full; j += kLanes) {
    const Vec8 h8 = load8(h + j);
    for (int q = 0; q < Columns; ++q) sum[q] += load8(w + q * rows + j) * h8;
  }
  if (r.rest > 0)  // masked lanes add w·0 = ±0: the sums do not change
    for (int q = 0; q < Columns; ++q) sum[q] += load8(w + q * rows + r.last) * r.h_last;
  for (int q = 0; q < Columns; ++q) out[q] = combine(sum[q]);
}

// w[:, c] ← (w[:, c] + a_c h)·b_c on `Columns` columns. Elementwise: the rest rows run scalar
// (a masked vector over the last eight would load what the group before just stored, a
// store-forwarding stall; the last full group and the last eight loaded together and both stored
// measured slower still).
template <int Columns>
ADAPTARM_INLINE void step_block(double* __restrict w, int rows, const double* __restrict h, int full,
                                const double* step, const double* scale) {
  Vec8 a[Columns], b[Columns];
  for (int q = 0; q < Columns; ++q) a[q] = splat8(step[q]), b[q] = splat8(scale[q]);
  for (int j = 0; j < full; j += kLanes) {
    const Vec8 h8 = load8(h + j);
    for (int q = 0; q < Columns; ++q) {
      double* x = w + q * rows + j;
      store8(x, (load8(x) + a[q] * h8) * b[q]);
    }
  }
  for (int j = full; j < rows; ++j)
    for (int q = 0; q < Columns; ++q) w[q * rows + j] = (w[q * rows + j] + step[q] * h[j]) * scale[q];
}

template <int Columns>
ADAPTARM_INLINE void squared_norms_block(const double* w, int rows, const Rows& r, double* out) {
  Vec8 sum[Columns];
  for (int q = 0; q < Columns; ++q) sum[q] = splat8(0);
  const int full = r.full;
  for (int j = 0; j < full; j += kLanes)
    for (int q = 0; q < Columns; ++q) {
      const Vec8 x = load8(w + q * rows + j);
      sum[q] += x * x;
    }
  if (r.rest > 0)
    for (int q = 0; q < Columns; ++q) {
      const Vec8 x = load8(w + q * rows + r.last) * r.keep;  // x·0 = ±0 squares to 0
      sum[q] += x * x;
    }
  for (int q = 0; q < Columns; ++q) out[q] = combine(sum[q]);
}

// Fewer than eight rows (small arms' layers): the same lanes (row j into lane 8 − rows + j), scalar.
inline double short_dot(const double* x, const double* y, int rows) {
  alignas(64) double lanes[kLanes] = {};
  for (int j = 0; j < rows; ++j) lanes[kLanes - rows + j] += x[j] * y[j];
  return combine(load8(lanes));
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
  for (; i + 8 <= count; i += 8) store8(x + i, exp_packet<8>(load8(x + i)));
  for (; i + 4 <= count; i += 4) store(x + i, exp_packet<4>(load(x + i)));
  if (i < count) {  // the last one to three in the lanes of one more (each lane on its own)
    double lanes[4] = {0, 0, 0, 0};
    for (int l = 0; i + l < count; ++l) lanes[l] = x[i + l];
    store(lanes, exp_packet<4>(load(lanes)));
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
