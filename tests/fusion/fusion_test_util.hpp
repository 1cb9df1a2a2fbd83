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

// A filter's State at attitude q_WS, marked initialised; its other members at their defaults.
template <typename State>
State initialisedAt(const Eigen::Quaterniond& q_WS) {
  State s;
  s.q_WS = cast<decltype(s.q_WS.w)>(q_WS);
  s.initialised = true;
  return s;
}

// Steps `f` `steps` times on the same readings.
template <typename Filter, typename T>
void runOnReadings(Filter& f, const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S,
                   int steps, double dt_s) {
  for (int k = 0; k < steps; ++k) {
    f.update(omega_S, f_S, m_S, T(dt_s));
  }
}

// Steps `f` `steps` times on the resting readings of attitude `truth`, the gyro reading omega_S.
template <typename Filter, typename T>
void runAtRest(Filter& f, const Eigen::Quaterniond& truth, const Vec3<T>& omega_S, int steps,
               double dt_s) {
  runOnReadings(f, omega_S, cast<T>(restingF(truth)), cast<T>(restingM(truth)), steps, dt_s);
}

// A static node at roll -25, pitch 10, yaw 120 deg whose gyro reads the constant bias
// (0.01, -0.02, 0.015) rad/s (about 1 deg/s): `f` started at the truth (State initialised there)
// and run `steps` steps on its resting readings. Returns the attitude error [rad].
template <typename State, typename Filter>
double biasedRestError(Filter& f, int steps, double dt_s) {
  using T = decltype(State{}.q_WS.w);
  const Eigen::Quaterniond truth = truthFromEuler(-25 * kDeg, 10 * kDeg, 120 * kDeg);
  f.setState(initialisedAt<State>(truth));
  const Vec3<T> bias(T(0.01), T(-0.02), T(0.015));
  runAtRest(f, truth, bias, steps, dt_s);
  return angleBetween(f.quat_WS(), truth);
}

// q0 turned at the constant body rate omega_S for t_s: q0 * exp(omega t / 2).
inline Eigen::Quaterniond constantRateTruth(const Eigen::Quaterniond& q0,
                                            const Eigen::Vector3d& omega_S, double t_s) {
  return q0 * Eigen::Quaterniond(Eigen::AngleAxisd(omega_S.norm() * t_s, omega_S.normalized()));
}

// Angle between the estimated and the true up direction seen in S [rad]: the tilt error alone.
template <typename T>
double tiltErrorRad(const Quat<T>& q_WS, const Eigen::Quaterniond& truth) {
  const Eigen::Vector3d up_S_est = toEigen(q_WS).conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_S_true = truth.conjugate() * Eigen::Vector3d::UnitZ();
  return std::acos(std::min(1.0, up_S_est.dot(up_S_true)));
}

// The save-and-restore tests' inputs: rates, specific force and field that keep moving, so that
// every part of a filter's state carries information; a fresh magnetometer sample every
// mag_every-th step.
struct WanderingInput {
  double dt_s = 0.001;
  double f_x_m_s2 = 1.0;       // amplitude of the specific force's x wave
  double omega_z_rad_s = 0.2;  // constant rate about z
  int mag_every = 10;

  template <typename T>
  void at(int k, Vec3<T>& w, Vec3<T>& f, Vec3<T>& m) const {
    const double t = k * dt_s;
    w = Vec3<T>(T(0.5 * std::sin(t)), T(0.3 * std::cos(2 * t)), T(omega_z_rad_s));
    f = Vec3<T>(T(f_x_m_s2 * std::sin(0.5 * t)), T(0.5), T(9.7));
    m = Vec3<T>(T(20 * std::cos(t)), T(20 * std::sin(t)), T(-35));
  }

  // Steps every filter through steps [from, to) on the same inputs.
  template <template <typename> class Filter, typename T, typename... More>
  void run(int from, int to, Filter<T>& first, More&... more) const {
    Vec3<T> w, f, m;
    for (int k = from; k < to; ++k) {
      at(k, w, f, m);
      first.update(w, f, m, T(dt_s), k % mag_every == 0);
      (more.update(w, f, m, T(dt_s), k % mag_every == 0), ...);
    }
  }
};

// Each component of the two quaternions holds the same bits.
template <typename T>
void expectSameBits(const Quat<T>& a, const Quat<T>& b) {
  EXPECT_TRUE(sameBits(a.w, b.w));
  EXPECT_TRUE(sameBits(a.x, b.x));
  EXPECT_TRUE(sameBits(a.y, b.y));
  EXPECT_TRUE(sameBits(a.z, b.z));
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
