// The operations the filters' arithmetic needs beyond + - * /, per value type V. Here: a scalar
// (float, double), where a mask is a bool and select(m, a, b) is m ? a : b. The tuner's SIMD
// lanes specialise ValueOps for their vector types (experiments/tuning/lanes/lane_math.hpp), so
// the same function templates run one parameter set per lane: a branch on data is written as a
// select (both sides computed, each lane keeping its own), guarded by any()/all() so that the
// scalar instantiation still takes one side only.
#pragma once

#include "fusion/portable_math.hpp"

namespace armtwin::fusion {

template <typename V>
struct ValueOps {
  using Scalar = V;  // the type of one value (constants are written in it)
  using Mask = bool;
  static V splat(Scalar s) { return s; }
  static V select(bool m, V a, V b) { return m ? a : b; }
  static bool any(bool m) { return m; }
  static bool all(bool m) { return m; }
  static V sqrt(V x) { return pm::sqrt(x); }
  static V abs(V x) { return pm::abs(x); }
  static V fabs(V x) { return pm::fabs(x); }
  static void sinCos(V x, V& s, V& c) { pm::sinCos(x, s, c); }
  static V atan2(V y, V x) { return pm::atan2(y, x); }
  static V asin(V x) { return pm::asin(x); }
  static V wrapPi(V x) { return pm::wrapPi(x); }
};

// Three values of one type: a vector's components where the value type is not Eigen's scalar.
template <typename V>
struct Values3 {
  V x, y, z;
};

// A symmetric 3x3 matrix of values by its upper triangle.
template <typename V>
struct Symmetric3 {
  V m00, m01, m02, m11, m12, m22;
};

// The inverse of a symmetric 3x3 matrix, adj(s) / det(s) from its 6 cofactors (symmetric too).
template <typename V>
inline Symmetric3<V> symmetricInverse(const Symmetric3<V>& s) {
  using S = typename ValueOps<V>::Scalar;
  const V c00 = s.m11 * s.m22 - s.m12 * s.m12;
  const V c01 = s.m12 * s.m02 - s.m01 * s.m22;
  const V c02 = s.m01 * s.m12 - s.m11 * s.m02;
  const V inv_det = S(1) / (s.m00 * c00 + s.m01 * c01 + s.m02 * c02);
  return Symmetric3<V>{c00 * inv_det,
                       c01 * inv_det,
                       c02 * inv_det,
                       (s.m00 * s.m22 - s.m02 * s.m02) * inv_det,
                       (s.m01 * s.m02 - s.m00 * s.m12) * inv_det,
                       (s.m00 * s.m11 - s.m01 * s.m01) * inv_det};
}

}  // namespace armtwin::fusion
