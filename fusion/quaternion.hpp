// Quaternion and Euler-angle helpers of the fusion code (Hamilton, w-x-y-z; README "Frames and
// units"). Only + - * / sqrt and the portable functions, so float results match on host and target.
#pragma once

#include "fusion/portable_math.hpp"
#include "fusion/scalar.hpp"
#include "fusion/value_ops.hpp"

namespace armtwin::fusion {

// a x b written out (Eigen's cross() lives in Eigen/Geometry and has an SSE path on the host,
// whose rounding could differ from the target's).
template <typename T>
inline Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
  return Vec3<T>(a.y() * b.z() - a.z() * b.y(), a.z() * b.x() - a.x() * b.z(),
                 a.x() * b.y() - a.y() * b.x());
}

template <typename T>
inline Quat<T> multiply(const Quat<T>& a, const Quat<T>& b) {
  return Quat<T>{
      a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
      a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

template <typename T>
inline Quat<T> conjugate(const Quat<T>& q) {
  return Quat<T>{q.w, -q.x, -q.y, -q.z};
}

// Unit quaternion; a zero (or non-finite-norm) input gives the identity. On any value type V
// (value_ops.hpp).
template <typename V>
inline Quat<V> normalized(const Quat<V>& q) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  const V one = O::splat(S(1));
  const V zero = O::splat(S(0));
  const V n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  const typename O::Mask ok = n2 > S(0);
  if (!O::any(ok)) {
    return Quat<V>{one, zero, zero, zero};
  }
  const V inv = S(1) / O::sqrt(n2);
  const Quat<V> u{q.w * inv, q.x * inv, q.y * inv, q.z * inv};
  if (O::all(ok)) {
    return u;
  }
  return Quat<V>{O::select(ok, u.w, one), O::select(ok, u.x, zero), O::select(ok, u.y, zero),
                 O::select(ok, u.z, zero)};
}

// The entries of the rotation matrix of a unit q_AB (maps B-vectors into A), on any value type.
template <typename V>
struct Rotation3 {
  V r00, r01, r02, r10, r11, r12, r20, r21, r22;
};
template <typename V>
inline Rotation3<V> rotationOf(const Quat<V>& q) {
  using S = typename ValueOps<V>::Scalar;
  const V xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const V xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const V wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return Rotation3<V>{S(1) - S(2) * (yy + zz), S(2) * (xy - wz),        S(2) * (xz + wy),
                      S(2) * (xy + wz),        S(1) - S(2) * (xx + zz), S(2) * (yz - wx),
                      S(2) * (xz - wy),        S(2) * (yz + wx),        S(1) - S(2) * (xx + yy)};
}

template <typename T>
inline Mat3<T> toRotationMatrix(const Quat<T>& q) {
  const Rotation3<T> r = rotationOf(q);
  Mat3<T> m;
  m << r.r00, r.r01, r.r02,  //
      r.r10, r.r11, r.r12,   //
      r.r20, r.r21, r.r22;
  return m;
}

// r * v and r^T * v, written in the order of Eigen's 3x3 * vector, a0 + (a1 + a2); v may be of
// the scalar type of r's values.
template <typename V, typename W>
inline Values3<V> mulRowOf(const Rotation3<V>& r, const Values3<W>& v) {
  return Values3<V>{r.r00 * v.x + (r.r01 * v.y + r.r02 * v.z),
                    r.r10 * v.x + (r.r11 * v.y + r.r12 * v.z),
                    r.r20 * v.x + (r.r21 * v.y + r.r22 * v.z)};
}
template <typename V, typename W>
inline Values3<V> mulColOf(const Rotation3<V>& r, const Values3<W>& v) {
  return Values3<V>{r.r00 * v.x + (r.r10 * v.y + r.r20 * v.z),
                    r.r01 * v.x + (r.r11 * v.y + r.r21 * v.z),
                    r.r02 * v.x + (r.r12 * v.y + r.r22 * v.z)};
}

// a x b as cross(); a may be of the scalar type of b's values.
template <typename W, typename V>
inline Values3<V> crossOf(const Values3<W>& a, const Values3<V>& b) {
  return Values3<V>{a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// v_A = q_AB * v_B * conj(q_AB) for unit q_AB.
template <typename T>
inline Vec3<T> rotate(const Quat<T>& q, const Vec3<T>& v) {
  const T xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const T xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const T wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  return Vec3<T>(
      (T(1) - T(2) * (yy + zz)) * v.x() + T(2) * (xy - wz) * v.y() + T(2) * (xz + wy) * v.z(),
      T(2) * (xy + wz) * v.x() + (T(1) - T(2) * (xx + zz)) * v.y() + T(2) * (yz - wx) * v.z(),
      T(2) * (xz - wy) * v.x() + T(2) * (yz + wx) * v.y() + (T(1) - T(2) * (xx + yy)) * v.z());
}

// v_B = conj(q_AB) * v_A * q_AB for unit q_AB (the transpose rotation).
template <typename T>
inline Vec3<T> rotateInverse(const Quat<T>& q, const Vec3<T>& v) {
  return rotate(conjugate(q), v);
}

// exp of the rotation vector phi (rad): the unit quaternion turning by |phi| about phi/|phi|.
// Small angles use the series of cos(a) and sin(a)/a (a = |phi|/2), exact to rounding for
// a < 0.1; larger ones use the portable sin/cos. On any value type V (value_ops.hpp).
template <typename V>
inline Quat<V> expRotationVectorOf(V phi_x, V phi_y, V phi_z) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  // phi.squaredNorm() in Eigen's order of a 3-vector.
  const V a2 = S(0.25) * (phi_x * phi_x + (phi_y * phi_y + phi_z * phi_z));
  const typename O::Mask small = a2 < S(0.01);
  V c{};
  V s_over_a{};
  if (O::any(small)) {
    // Truncated after a^8: error < a^8/40320 < 3e-13.
    c = S(1) +
        a2 * (S(-0.5) + a2 * (S(1.0 / 24.0) + a2 * (S(-1.0 / 720.0) + a2 * S(1.0 / 40320.0))));
    s_over_a =
        S(1) + a2 * (S(-1.0 / 6.0) +
                     a2 * (S(1.0 / 120.0) + a2 * (S(-1.0 / 5040.0) + a2 * S(1.0 / 362880.0))));
  }
  if (!O::all(small)) {
    const V a = O::sqrt(a2);
    V s;
    V c_large;
    O::sinCos(a, s, c_large);
    c = O::select(small, c, c_large);
    s_over_a = O::select(small, s_over_a, s / a);
  }
  const V k = S(0.5) * s_over_a;  // sin(a)/|phi|
  return Quat<V>{c, k * phi_x, k * phi_y, k * phi_z};
}
template <typename T>
inline Quat<T> expRotationVector(const Vec3<T>& phi) {
  return expRotationVectorOf(phi.x(), phi.y(), phi.z());
}

// Paper eqs 6-8 (z-y-x): roll = atan2(2(wx + yz), 1 - 2(x^2 + y^2)), pitch = asin(2(wy - xz)),
// yaw = atan2(2(wz + xy), 1 - 2(y^2 + z^2)). The asin argument is clamped to [-1, 1].
template <typename V>
inline EulerAngles<V> toEuler(const Quat<V>& q) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  return EulerAngles<V>{
      O::atan2(S(2) * (q.w * q.x + q.y * q.z), S(1) - S(2) * (q.x * q.x + q.y * q.y)),
      O::asin(S(2) * (q.w * q.y - q.x * q.z)),
      O::atan2(S(2) * (q.w * q.z + q.x * q.y), S(1) - S(2) * (q.y * q.y + q.z * q.z))};
}

// q = Rz(yaw) * Ry(pitch) * Rx(roll) as a unit quaternion with w >= 0 for |angles| in range.
template <typename V>
inline Quat<V> fromEuler(const EulerAngles<V>& e) {
  using O = ValueOps<V>;
  using S = typename O::Scalar;
  V sr, cr, sp, cp, sy, cy;
  O::sinCos(S(0.5) * e.roll_rad, sr, cr);
  O::sinCos(S(0.5) * e.pitch_rad, sp, cp);
  O::sinCos(S(0.5) * e.yaw_rad, sy, cy);
  return Quat<V>{cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                 cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy};
}

template <typename T>
inline Vec3<T> toVector(const EulerAngles<T>& e) {
  return Vec3<T>(e.roll_rad, e.pitch_rad, e.yaw_rad);
}

template <typename T>
inline EulerAngles<T> toEulerAngles(const Vec3<T>& v) {
  return EulerAngles<T>{v.x(), v.y(), v.z()};
}

}  // namespace armtwin::fusion
