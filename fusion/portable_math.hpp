// Elementary functions written with only + - * / and sqrt, so that the fusion results are
// bit-identical on glibc (host) and newlib (target): the libm versions of atan2f/asinf/sinf/cosf
// are not correctly rounded and differ between the two libraries by up to 1 ulp on some inputs.
// IEEE 754 requires + - * / sqrt to be correctly rounded, so with -ffp-contract=off these
// functions give the same bits everywhere.
//
// Method: argument reduction with constants split into exactly-representable parts (Cody-Waite),
// then a truncated Taylor series on the reduced interval, evaluated by Horner's rule. The series
// length is chosen per scalar type so that truncation is far below one ulp.
//
// Accuracy (checked in tests/fusion/portable_math_test.cpp against std:: in a wider type):
//   sin, cos: within 2 ulp of the true value (or 1e-7 / 1e-15 absolute for float / double
//             where the result is near zero);
//   atan2, asin: within 3 ulp (measured worst on a dense grid: 2.4 / 2.7 ulp);
//   wrapPi: congruent to x modulo 2*pi within a few ulp of x.
//   The same bounds hold for float and double (each has its own series length).
// Valid range: sin/cos/tan/wrapPi for |x| <= 1e4 rad (reduction uses 3-part constants); beyond
// that, or for NaN, they return a defined value (no UB) but lose accuracy.
#pragma once

#include <cmath>
#include <cstdint>
#include <type_traits>

namespace armtwin::fusion::pm {

template <typename T>
struct Consts;

template <>
struct Consts<float> {
  // pi/2 split so that j * pio2_1 and j * pio2_2 are exact for |j| < 2^15 (Cody-Waite).
  static constexpr float pio2_1 = 1.5703125f;
  static constexpr float pio2_2 = 4.837512969970703125e-4f;
  static constexpr float pio2_3 = 7.54978995489188216e-8f;
  // pi and pi/2 as float plus the rounding residual, for sums near pi.
  static constexpr float pi_hi = 3.14159274101257324219f;
  static constexpr float pi_lo = -8.74227800037248300e-8f;
  static constexpr float pio2_hi = 1.57079637050628662109f;
  static constexpr float pio2_lo = -4.37113900018624150e-8f;
  static constexpr float pio6_hi = 0.5235987901687622f;
  static constexpr float pio6_lo = -1.457046305830545e-08f;
  static constexpr float tan_pio12 = 0.26794919243112270647f;
  static constexpr float inv_sqrt3_hi = 0.5773502588272095f;
  static constexpr float inv_sqrt3_lo = 1.0362416702491828e-08f;
  static constexpr float two_over_pi = 0.63661977236758134308f;
};

template <>
struct Consts<double> {
  // fdlibm's split of pi/2 into 33-bit parts: j * pio2_1, j * pio2_2 exact for |j| < 2^20.
  static constexpr double pio2_1 = 1.57079632673412561417e+00;
  static constexpr double pio2_2 = 6.07710050630396597660e-11;
  static constexpr double pio2_3 = 2.02226624879595063154e-21;
  static constexpr double pi_hi = 3.14159265358979311600e+00;
  static constexpr double pi_lo = 1.22464679914735317720e-16;
  static constexpr double pio2_hi = 1.57079632679489655800e+00;
  static constexpr double pio2_lo = 6.12323399573676588610e-17;
  static constexpr double pio6_hi = 0.5235987755982989;
  static constexpr double pio6_lo = -5.360408832255455e-17;
  static constexpr double tan_pio12 = 0.26794919243112270647;
  static constexpr double inv_sqrt3_hi = 0.5773502691896257;
  static constexpr double inv_sqrt3_lo = 3.3450280739356345e-17;
  static constexpr double two_over_pi = 0.63661977236758134308;
};

template <typename T>
constexpr T kPi = T(3.14159265358979323846L);

template <typename T>
inline T sqrt(T x) {
  return std::sqrt(x);
}

// |x|, keeping the sign of a zero (abs(-0) = -0) as atan2 relies on.
template <typename T>
inline T abs(T x) {
  return x < T(0) ? -x : x;
}

// |x| by clearing the sign bit (one instruction; exact, as IEEE 754 requires). Differs from abs
// only for -0 and NaN, so it is for comparisons and for values that are never -0.
template <typename T>
inline T fabs(T x) {
  return std::fabs(x);
}

// Nearest integer (halves away from zero) as an int32; |v| must be < 2^30 (callers check).
template <typename T>
inline std::int32_t roundToInt(T v) {
  return static_cast<std::int32_t>(v >= T(0) ? v + T(0.5) : v - T(0.5));
}

namespace detail {

// Largest |x| the reductions accept; beyond it (or NaN) x is returned unreduced.
template <typename T>
constexpr T kMaxReduce = T(1e4);

// The reduction and the kernels take a value type V on which + - * / act element by element with
// scalars of T: T itself, or the tuner's SIMD lanes of T (experiments/tuning/lanes/lane_math.hpp),
// so every lane runs exactly these operations.

// The scalar s in every element of V (V{} + s is exact: 0 + s = s for every s but -0).
template <typename V, typename T>
inline V splat(T s) {
  if constexpr (std::is_same_v<V, T>) {
    return s;
  } else {
    return V{} + s;
  }
}

// x - j*pi/2 with the 3-part constant; fj is the integer j as a T.
template <typename T, typename V>
inline V reducePio2(V x, V fj) {
  using C = Consts<T>;
  return ((x - fj * C::pio2_1) - fj * C::pio2_2) - fj * C::pio2_3;
}

// sin(r) and cos(r) for |r| <= pi/4 (a little more is fine) by Taylor series.
template <typename T, typename V>
inline void sinCosKernel(V r, V& s, V& c) {
  const V z = r * r;
  if constexpr (std::is_same_v<T, float>) {
    // Truncation after r^9 / r^10: < 2e-9 relative at pi/4.
    const V ps =
        T(-1.0 / 6.0) + z * (T(1.0 / 120.0) + z * (T(-1.0 / 5040.0) + z * T(1.0 / 362880.0)));
    const V pc =
        T(-0.5) + z * (T(1.0 / 24.0) +
                       z * (T(-1.0 / 720.0) + z * (T(1.0 / 40320.0) + z * T(-1.0 / 3628800.0))));
    s = r + r * (z * ps);
    c = T(1) + z * pc;
  } else {
    // Truncation after r^17 / r^16: < 1e-16 relative at pi/4.
    const V ps =
        T(-1.0 / 6.0) +
        z * (T(1.0 / 120.0) +
             z * (T(-1.0 / 5040.0) +
                  z * (T(1.0 / 362880.0) +
                       z * (T(-1.0 / 39916800.0) +
                            z * (T(1.0 / 6227020800.0) + z * (T(-1.0 / 1307674368000.0) +
                                                              z * T(1.0 / 355687428096000.0)))))));
    const V pc =
        T(-0.5) +
        z * (T(1.0 / 24.0) +
             z * (T(-1.0 / 720.0) +
                  z * (T(1.0 / 40320.0) +
                       z * (T(-1.0 / 3628800.0) +
                            z * (T(1.0 / 479001600.0) +
                                 z * (T(-1.0 / 87178291200.0) + z * T(1.0 / 20922789888000.0)))))));
    s = r + r * (z * ps);
    c = T(1) + z * pc;
  }
}

// atan(t) for |t| <= tan(pi/12) by Taylor series.
template <typename T, typename V>
inline V atanKernel(V t) {
  const V z = t * t;
  V p;
  if constexpr (std::is_same_v<T, float>) {
    // Truncation after t^11: < 1.2e-8 relative.
    p = T(-1.0 / 3.0) +
        z * (T(1.0 / 5.0) + z * (T(-1.0 / 7.0) + z * (T(1.0 / 9.0) + z * T(-1.0 / 11.0))));
  } else {
    // Truncation after t^27: < 4e-18 relative.
    p = splat<V>(T(-1.0 / 27.0));
    p = T(1.0 / 25.0) + z * p;
    p = T(-1.0 / 23.0) + z * p;
    p = T(1.0 / 21.0) + z * p;
    p = T(-1.0 / 19.0) + z * p;
    p = T(1.0 / 17.0) + z * p;
    p = T(-1.0 / 15.0) + z * p;
    p = T(1.0 / 13.0) + z * p;
    p = T(-1.0 / 11.0) + z * p;
    p = T(1.0 / 9.0) + z * p;
    p = T(-1.0 / 7.0) + z * p;
    p = T(1.0 / 5.0) + z * p;
    p = T(-1.0 / 3.0) + z * p;
  }
  return t + t * (z * p);
}

// atan(a) for 0 <= a <= 1.
template <typename T>
inline T atanUnit(T a) {
  using C = Consts<T>;
  if (a <= C::tan_pio12) {
    return atanKernel<T>(a);
  }
  // atan(a) = pi/6 + atan((a - 1/sqrt3) / (1 + a/sqrt3)); 1/sqrt3 and pi/6 carry a low part
  // so that neither constant's rounding shows in the result.
  const T t = ((a - C::inv_sqrt3_hi) - C::inv_sqrt3_lo) / (T(1) + a * C::inv_sqrt3_hi);
  return C::pio6_hi + (C::pio6_lo + atanKernel<T>(t));
}

}  // namespace detail

// sin and cos of x together (one reduction).
template <typename T>
inline void sinCos(T x, T& s, T& c) {
  using C = Consts<T>;
  if (!(fabs(x) <= detail::kMaxReduce<T>)) {
    if (x != x) {  // NaN in, NaN out (and no float-to-int conversion of a NaN below)
      s = x;
      c = x;
      return;
    }
    x = T(0);  // beyond the stated range: a defined, meaningless value
  }
  const std::int32_t j = roundToInt(x * C::two_over_pi);
  const T r = detail::reducePio2<T>(x, static_cast<T>(j));
  T sr;
  T cr;
  detail::sinCosKernel<T>(r, sr, cr);
  switch (j & 3) {
    case 0:
      s = sr;
      c = cr;
      break;
    case 1:
      s = cr;
      c = -sr;
      break;
    case 2:
      s = -sr;
      c = -cr;
      break;
    default:
      s = -cr;
      c = sr;
      break;
  }
}

// sin and cos of x as one value, for the single-function forms below.
template <typename T>
struct SinCos {
  T s, c;
  explicit SinCos(T x) { sinCos(x, s, c); }
};

template <typename T>
inline T sin(T x) {
  return SinCos<T>(x).s;
}

template <typename T>
inline T cos(T x) {
  return SinCos<T>(x).c;
}

template <typename T>
inline T tan(T x) {
  const SinCos<T> sc(x);
  return sc.s / sc.c;
}

// atan2(y, x) in (-pi, pi]; atan2(0, 0) = 0 (either sign of zero).
template <typename T>
inline T atan2(T y, T x) {
  using C = Consts<T>;
  const T ax = abs(x);
  const T ay = abs(y);
  if (ax == T(0) && ay == T(0)) {
    return T(0);
  }
  T a;
  if (ay <= ax) {
    a = detail::atanUnit(ay / ax);
  } else {
    a = (C::pio2_hi - detail::atanUnit(ax / ay)) + C::pio2_lo;
  }
  if (x < T(0)) {
    a = (C::pi_hi - a) + C::pi_lo;
  }
  return y < T(0) ? -a : a;
}

template <typename T>
inline T atan(T x) {
  return atan2(x, T(1));
}

// asin(x) for x clamped to [-1, 1] (so a rounding excess never gives NaN).
template <typename T>
inline T asin(T x) {
  if (x > T(1)) {
    x = T(1);
  } else if (x < T(-1)) {
    x = T(-1);
  }
  return atan2(x, sqrt((T(1) - x) * (T(1) + x)));
}

// x wrapped to (-pi, pi] (up to rounding at the ends): x - k*2*pi with the 3-part constant.
template <typename T>
inline T wrapPi(T x) {
  using C = Consts<T>;
  if (x <= C::pi_hi && x > -C::pi_hi) {  // the common case first (NaN fails it)
    return x;
  }
  if (!(fabs(x) <= detail::kMaxReduce<T>)) {
    return x;
  }
  const std::int32_t k = roundToInt(x * (T(0.5) * C::two_over_pi * T(0.5)));
  T r = detail::reducePio2<T>(x, static_cast<T>(4 * k));
  if (r > C::pi_hi) {
    r = r - T(2) * C::pi_hi;
  } else if (r <= -C::pi_hi) {
    r = r + T(2) * C::pi_hi;
  }
  return r;
}

}  // namespace armtwin::fusion::pm
