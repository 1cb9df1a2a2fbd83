// Quaternion and Euler-angle helpers of the fusion code (Hamilton, w-x-y-z; README "Frames and
// units"). Only + - * / sqrt and the portable functions, so float results match on host and target.
#pragma once

#include "fusion/portable_math.hpp"
#include "fusion/scalar.hpp"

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

// Unit quaternion; a zero (or non-finite-norm) input gives the identity.
template <typename T>
inline Quat<T> normalized(const Quat<T>& q) {
  const T n2 = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
  if (!(n2 > T(0))) {
    return Quat<T>{};
  }
  const T inv = T(1) / pm::sqrt(n2);
  return Quat<T>{q.w * inv, q.x * inv, q.y * inv, q.z * inv};
}

// Rotation matrix of a unit q_AB (maps B-vectors into A).
template <typename T>
inline Mat3<T> toRotationMatrix(const Quat<T>& q) {
  const T xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
  const T xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
  const T wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
  Mat3<T> r;
  r << T(1) - T(2) * (yy + zz), T(2) * (xy - wz), T(2) * (xz + wy),  //
      T(2) * (xy + wz), T(1) - T(2) * (xx + zz), T(2) * (yz - wx),   //
      T(2) * (xz - wy), T(2) * (yz + wx), T(1) - T(2) * (xx + yy);
  return r;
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
// a < 0.1; larger ones use the portable sin/cos.
template <typename T>
inline Quat<T> expRotationVector(const Vec3<T>& phi) {
  const T a2 = T(0.25) * phi.squaredNorm();
  T c;
  T s_over_a;
  if (a2 < T(0.01)) {
    // Truncated after a^8: error < a^8/40320 < 3e-13.
    c = T(1) +
        a2 * (T(-0.5) + a2 * (T(1.0 / 24.0) + a2 * (T(-1.0 / 720.0) + a2 * T(1.0 / 40320.0))));
    s_over_a =
        T(1) + a2 * (T(-1.0 / 6.0) +
                     a2 * (T(1.0 / 120.0) + a2 * (T(-1.0 / 5040.0) + a2 * T(1.0 / 362880.0))));
  } else {
    const T a = pm::sqrt(a2);
    T s;
    pm::sinCos(a, s, c);
    s_over_a = s / a;
  }
  const T k = T(0.5) * s_over_a;  // sin(a)/|phi|
  return Quat<T>{c, k * phi.x(), k * phi.y(), k * phi.z()};
}

// Paper eqs 6-8 (z-y-x): roll = atan2(2(wx + yz), 1 - 2(x^2 + y^2)), pitch = asin(2(wy - xz)),
// yaw = atan2(2(wz + xy), 1 - 2(y^2 + z^2)). The asin argument is clamped to [-1, 1].
template <typename T>
inline EulerAngles<T> toEuler(const Quat<T>& q) {
  EulerAngles<T> e;
  e.roll_rad = pm::atan2(T(2) * (q.w * q.x + q.y * q.z), T(1) - T(2) * (q.x * q.x + q.y * q.y));
  e.pitch_rad = pm::asin(T(2) * (q.w * q.y - q.x * q.z));
  e.yaw_rad = pm::atan2(T(2) * (q.w * q.z + q.x * q.y), T(1) - T(2) * (q.y * q.y + q.z * q.z));
  return e;
}

// q = Rz(yaw) * Ry(pitch) * Rx(roll) as a unit quaternion with w >= 0 for |angles| in range.
template <typename T>
inline Quat<T> fromEuler(const EulerAngles<T>& e) {
  T sr, cr, sp, cp, sy, cy;
  pm::sinCos(T(0.5) * e.roll_rad, sr, cr);
  pm::sinCos(T(0.5) * e.pitch_rad, sp, cp);
  pm::sinCos(T(0.5) * e.yaw_rad, sy, cy);
  return Quat<T>{cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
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
