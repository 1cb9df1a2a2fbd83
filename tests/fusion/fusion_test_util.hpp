// Shared helpers of the fusion tests: the scalar types every test runs in, and an independent
// truth built with Eigen's double-precision geometry (not our quaternion code).
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "fusion/fusion.hpp"

namespace armtwin::fusion::test {

using Scalars = ::testing::Types<float, double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.80665;

// README default field, ENU [uT]; its declination (east of north) is atan2(E, N).
inline Eigen::Vector3d fieldW() {
  return Eigen::Vector3d(-2.58, 33.95, -37.01);
}
inline double declinationRad() {
  return std::atan2(-2.58, 33.95);
}

// q_WS = Rz(yaw) Ry(pitch) Rx(roll), built from Eigen's axis-angle rotations.
inline Eigen::Quaterniond truthFromEuler(double roll, double pitch, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
}

template <typename T>
Vec3<T> cast(const Eigen::Vector3d& v) {
  return Vec3<T>(T(v.x()), T(v.y()), T(v.z()));
}

template <typename T>
Quat<T> cast(const Eigen::Quaterniond& q) {
  return Quat<T>{T(q.w()), T(q.x()), T(q.y()), T(q.z())};
}

template <typename T>
Eigen::Quaterniond toEigen(const Quat<T>& q) {
  return Eigen::Quaterniond(double(q.w), double(q.x), double(q.y), double(q.z));
}

// Rotation angle between two attitudes [rad], insensitive to the quaternion sign.
template <typename T>
double angleBetween(const Quat<T>& q, const Eigen::Quaterniond& truth) {
  const Eigen::Quaterniond d = truth.conjugate() * toEigen(q).normalized();
  return 2.0 * std::asin(std::min(1.0, d.vec().norm()));
}

// Resting sensor readings for attitude q_WS: f_S = R^T (0, 0, g), m_S = R^T m_W.
inline Eigen::Vector3d restingF(const Eigen::Quaterniond& q_WS) {
  return q_WS.conjugate() * Eigen::Vector3d(0, 0, kG);
}
inline Eigen::Vector3d restingM(const Eigen::Quaterniond& q_WS) {
  return q_WS.conjugate() * fieldW();
}

inline double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

// Per-type tolerances: what rounding over a run of a few thousand steps can reach.
template <typename T>
struct Tol;
template <>
struct Tol<float> {
  static constexpr double kAngle = 1e-4;  // [rad]
};
template <>
struct Tol<double> {
  static constexpr double kAngle = 1e-9;  // [rad]
};

}  // namespace armtwin::fusion::test
