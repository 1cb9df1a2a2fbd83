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

}  // namespace armtwin::fusion
