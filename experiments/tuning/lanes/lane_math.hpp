// Values side by side in one AVX2 register (GCC vector extensions): eight floats or four doubles,
// and the portable elementary functions of fusion/portable_math.hpp on them: its reduction and
// kernels themselves, and its branches as selects, so each lane gives the bits the scalar
// function gives (tests/experiments/tuning/lanes).
// (Eight doubles would span two registers, and GCC lowers comparisons of such vectors lane by
// lane, so double work goes four lanes at a time.)
// Branches of the scalar code become selects: both sides are computed, each lane keeps the side
// its own condition takes, so a lane never sees another lane's arithmetic.
// Host-only: include it under `#pragma GCC target("avx2")` (lanes/lane_replay.cpp), after every
// other header, so only these functions need AVX2.
#pragma once

#include "fusion/portable_math.hpp"
#include "fusion/value_ops.hpp"

#include <immintrin.h>

#include <cstdint>

namespace armtwin::experiments::tuning::lanes {

inline constexpr int kLanes = 8;  // float lanes; double work runs on two halves of four

using F8 = float __attribute__((vector_size(32)));
using F4 = float __attribute__((vector_size(16)));
using D4 = double __attribute__((vector_size(32)));
using I8 = std::int32_t __attribute__((vector_size(32)));  // also the mask of F8 comparisons
using I4 = std::int32_t __attribute__((vector_size(16)));  // the rounded integers of D4
using L4 = std::int64_t __attribute__((vector_size(32)));  // the mask of D4 comparisons

// Lanes in a vector.
template <typename V>
inline constexpr int kCount = static_cast<int>(sizeof(V) / sizeof(V{}[0]));

// The vector, mask and conversions of one scalar type.
template <typename S>
struct Lanes;
template <>
struct Lanes<float> {
  using V = F8;
  using M = I8;
  using I = I8;  // rounded integers
  static M mask(I m) { return m; }
  static V from_int(I8 j) { return __builtin_convertvector(j, F8); }
  static I8 to_int(V v) { return __builtin_convertvector(v, I8); }  // truncates, as static_cast
  static V sqrt(V v) { return reinterpret_cast<V>(_mm256_sqrt_ps(reinterpret_cast<__m256>(v))); }
};
template <>
struct Lanes<double> {
  using V = D4;
  using M = L4;
  using I = I4;
  static M mask(I m) { return __builtin_convertvector(m, L4); }
  static V from_int(I j) { return __builtin_convertvector(j, D4); }
  static I to_int(V v) { return __builtin_convertvector(v, I4); }
  static V sqrt(V v) { return reinterpret_cast<V>(_mm256_sqrt_pd(reinterpret_cast<__m256d>(v))); }
};

template <typename V>
inline V splat(decltype(V{}[0]) s) {
  return fusion::pm::detail::splat<V>(s);
}

// Per lane m ? a : b.
template <typename V, typename M>
inline V sel(M m, V a, V b) {
  return m ? a : b;
}

template <typename M>
inline bool any(M m) {
  for (int i = 0; i < kCount<M>; ++i)
    if (m[i]) return true;
  return false;
}
template <typename M>
inline bool all(M m) {
  for (int i = 0; i < kCount<M>; ++i)
    if (!m[i]) return false;
  return true;
}

// Lanes 4h..4h+3 of v as doubles (exact).
inline D4 to_double(F8 v, int h) {
  const F4 f = h == 0 ? F4{v[0], v[1], v[2], v[3]} : F4{v[4], v[5], v[6], v[7]};
  return __builtin_convertvector(f, D4);
}

// pm::abs: x < 0 ? -x : x (keeps -0).
template <typename V>
inline V abs(V x) {
  return sel(x < 0, -x, x);
}

// pm::roundToInt.
template <typename S>
inline typename Lanes<S>::I roundToInt(typename Lanes<S>::V v) {
  return Lanes<S>::to_int(sel(v >= S(0), v + S(0.5), v - S(0.5)));
}

namespace detail {

// pm::detail::reducePio2 with j given as lanes of integers.
template <typename S>
inline typename Lanes<S>::V reducePio2(typename Lanes<S>::V x, typename Lanes<S>::I j) {
  return fusion::pm::detail::reducePio2<S>(x, Lanes<S>::from_int(j));
}

// pm::detail::atanUnit: one kernel evaluation on the argument each lane's branch takes.
template <typename S>
inline typename Lanes<S>::V atanUnit(typename Lanes<S>::V a) {
  using C = fusion::pm::Consts<S>;
  const auto small = a <= C::tan_pio12;
  const auto t = ((a - C::inv_sqrt3_hi) - C::inv_sqrt3_lo) / (S(1) + a * C::inv_sqrt3_hi);
  const auto k = fusion::pm::detail::atanKernel<S>(sel(small, a, t));
  return sel(small, k, C::pio6_hi + (C::pio6_lo + k));
}

}  // namespace detail

// pm::sinCos.
template <typename S>
inline void sinCos(typename Lanes<S>::V x, typename Lanes<S>::V& s, typename Lanes<S>::V& c) {
  using C = fusion::pm::Consts<S>;
  using V = typename Lanes<S>::V;
  const auto in_range = abs(x) <= fusion::pm::detail::kMaxReduce<S>;
  const auto is_nan = x != x;
  const V xr = sel(in_range, x, V{});  // beyond the range (or NaN): reduced as 0, as the scalar
  const auto j = roundToInt<S>(xr * C::two_over_pi);
  const V r = detail::reducePio2<S>(xr, j);
  V sr, cr;
  fusion::pm::detail::sinCosKernel<S>(r, sr, cr);
  const auto quadrant = j & 3;
  const auto q1 = Lanes<S>::mask(quadrant == 1), q2 = Lanes<S>::mask(quadrant == 2),
             q3 = Lanes<S>::mask(quadrant == 3);
  s = sel(q1, cr, sel(q2, -sr, sel(q3, -cr, sr)));
  c = sel(q1, -sr, sel(q2, -cr, sel(q3, sr, cr)));
  s = sel(is_nan, x, s);
  c = sel(is_nan, x, c);
}

// pm::atan2.
template <typename S>
inline typename Lanes<S>::V atan2(typename Lanes<S>::V y, typename Lanes<S>::V x) {
  using C = fusion::pm::Consts<S>;
  using V = typename Lanes<S>::V;
  const V ax = abs(x);
  const V ay = abs(y);
  const auto both_zero = (ax == S(0)) & (ay == S(0));
  const auto y_le_x = ay <= ax;
  const V u = detail::atanUnit<S>(sel(y_le_x, ay, ax) / sel(y_le_x, ax, ay));
  V a = sel(y_le_x, u, (C::pio2_hi - u) + C::pio2_lo);
  a = sel(x < S(0), (C::pi_hi - a) + C::pi_lo, a);
  a = sel(y < S(0), -a, a);
  return sel(both_zero, V{}, a);
}

// pm::asin.
template <typename S>
inline typename Lanes<S>::V asin(typename Lanes<S>::V x) {
  using V = typename Lanes<S>::V;
  x = sel(x > S(1), splat<V>(S(1)), sel(x < S(-1), splat<V>(S(-1)), x));
  return atan2<S>(x, Lanes<S>::sqrt((S(1) - x) * (S(1) + x)));
}

// pm::wrapPi; the reduction runs only when some lane needs it.
template <typename S>
inline typename Lanes<S>::V wrapPi(typename Lanes<S>::V x) {
  using C = fusion::pm::Consts<S>;
  using V = typename Lanes<S>::V;
  const auto common = (x <= C::pi_hi) & (x > -C::pi_hi);
  if (all(common)) return x;
  const auto in_range = abs(x) <= fusion::pm::detail::kMaxReduce<S>;
  const V xr = sel(in_range, x, V{});
  const auto k = roundToInt<S>(xr * (S(0.5) * C::two_over_pi * S(0.5)));
  V r = detail::reducePio2<S>(xr, 4 * k);
  r = sel(r > C::pi_hi, r - S(2) * C::pi_hi, sel(r <= -C::pi_hi, r + S(2) * C::pi_hi, r));
  return sel(common, x, sel(in_range, r, x));
}

// The filters' value operations (fusion/value_ops.hpp) on the lanes of scalar type S.
template <typename S>
struct LaneValueOps {
  using V = typename Lanes<S>::V;
  using Scalar = S;
  using Mask = typename Lanes<S>::M;
  static V splat(S s) { return lanes::splat<V>(s); }
  static V select(Mask m, V a, V b) { return sel(m, a, b); }
  static bool any(Mask m) { return lanes::any(m); }
  static bool all(Mask m) { return lanes::all(m); }
  static V sqrt(V x) { return Lanes<S>::sqrt(x); }
  static V abs(V x) { return lanes::abs(x); }
  static V fabs(V x) {  // std::fabs: the sign bit cleared
    using I = std::conditional_t<std::is_same_v<S, float>, I8, L4>;
    using U = std::conditional_t<std::is_same_v<S, float>, std::int32_t, std::int64_t>;
    return reinterpret_cast<V>(reinterpret_cast<I>(x) & static_cast<U>(~(U(1) << (8 * sizeof(U) - 1))));
  }
  static void sinCos(V x, V& s, V& c) { lanes::sinCos<S>(x, s, c); }
  static V atan2(V y, V x) { return lanes::atan2<S>(y, x); }
  static V asin(V x) { return lanes::asin<S>(x); }
  static V wrapPi(V x) { return lanes::wrapPi<S>(x); }
};

}  // namespace armtwin::experiments::tuning::lanes

namespace armtwin::fusion {
template <>
struct ValueOps<experiments::tuning::lanes::F8>
    : experiments::tuning::lanes::LaneValueOps<float> {};
template <>
struct ValueOps<experiments::tuning::lanes::D4>
    : experiments::tuning::lanes::LaneValueOps<double> {};
}  // namespace armtwin::fusion
