// Mahony filter in the paper's form (paperMahonyParams; the robust parts are tested in
// robust_gates_test.cpp): convergence, exact integration of a constant rotation, bias removal by
// the integral term, 6-axis fallback, initialisation. Expected values come from Eigen's double
// geometry (axis-angle products), not from our quaternion code.
#include "fusion/mahony.hpp"

#include <gtest/gtest.h>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class MahonyTest : public ::testing::Test {
 public:
  static MahonyParams<T> params(double kp, double ki) {
    MahonyParams<T> p = paperMahonyParams<T>();
    p.kp = T(kp);
    p.ki = T(ki);
    p.declination_rad = T(declinationRad());
    return p;
  }
  static MahonyState<T> startAt(const Eigen::Quaterniond& q) {
    return initialisedAt<MahonyState<T>>(q);
  }
};
TYPED_TEST_SUITE(MahonyTest, Scalars);

constexpr double kDt = 0.001;

TYPED_TEST(MahonyTest, GivenStaticTiltAndHeadingWhenStartedWrongThenConvergesToTruth) {
  using T = TypeParam;
  // GIVEN a node resting at roll 20, pitch -15, yaw 60 deg, a proportional-only filter (the
  // integral's slow pole is tested on its own below) started at the identity
  const Eigen::Quaterniond truth = truthFromEuler(20 * kDeg, -15 * kDeg, 60 * kDeg);
  Mahony<T> f(this->params(1.0, 0.0), T(kDt));
  f.setState(this->startAt(Eigen::Quaterniond::Identity()));
  ASSERT_GT(angleBetween(f.quat_WS(), truth), 60 * kDeg);
  // WHEN it runs 60 s on the resting readings (heading converges with a time constant near
  // 4 s at kp = 1: the magnetic error's vertical part scales with cos^2(inclination))
  runAtRest(f, truth, Vec3<T>(Vec3<T>::Zero()), 60000, kDt);
  // THEN attitude (tilt and heading) is the truth within 0.01 deg (double) and 9-axis was used.
  // Float stalls earlier: a correction below half an ulp of q per step (kp*e*dt/2 < 3e-8) is
  // lost, i.e. near 0.02 deg of heading at kp = 1, 1 kHz (docs/fusion.md); allow 0.03 deg.
  const double tol = (std::is_same_v<T, float> ? 0.03 : 0.01) * kDeg;
  EXPECT_LT(angleBetween(f.quat_WS(), truth), tol);
  EXPECT_NEAR(double(f.euler().yaw_rad), 60 * kDeg, tol);
  EXPECT_TRUE(f.lastMagUsed());
  EXPECT_TRUE(f.lastAccelUsed());
}

TYPED_TEST(MahonyTest, GivenZeroGainsWhenConstantRateThenMatchesClosedFormQuaternion) {
  using T = TypeParam;
  // GIVEN kp = ki = 0, start q0, constant body rate omega
  const Eigen::Quaterniond q0 = truthFromEuler(10 * kDeg, 5 * kDeg, -30 * kDeg);
  const Eigen::Vector3d omega(0.3, -0.2, 0.5);
  Mahony<T> f(this->params(0.0, 0.0), T(kDt));
  f.setState(this->startAt(q0));
  // WHEN it runs 2 s
  const int n = 2000;
  runAtRest(f, q0, cast<T>(omega), n, kDt);
  // THEN q = q0 * exp(omega t / 2) (body rates multiply on the right)
  const Eigen::Quaterniond expected = constantRateTruth(q0, omega, n * kDt);
  EXPECT_LT(angleBetween(f.quat_WS(), expected), Tol<T>::kAngle * 10);
}

TYPED_TEST(MahonyTest, GivenConsistentSensorsWhenTurningAboutVerticalThenTracksClosedForm) {
  using T = TypeParam;
  // GIVEN a node tilted by roll 10, pitch -20 deg turning about world up at 0.8 rad/s, with
  // gyro, accelerometer and magnetometer all consistent with that motion, and kp, ki on
  const Eigen::Quaterniond q0 = truthFromEuler(10 * kDeg, -20 * kDeg, 0.0);
  const double r = 0.8;
  const Eigen::Vector3d omega_S = q0.conjugate() * Eigen::Vector3d(0, 0, r);
  Mahony<T> f(this->params(1.0, 0.05), T(kDt));
  f.setState(this->startAt(q0));
  auto truthAt = [&](double t) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(r * t, Eigen::Vector3d::UnitZ())) * q0;
  };
  // WHEN it runs 3 s (sensors sampled at the start of each step, where the estimate is)
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    const Eigen::Quaterniond qk = truthAt(k * kDt);
    f.update(cast<T>(omega_S), cast<T>(restingF(qk)), cast<T>(restingM(qk)), T(kDt));
  }
  // THEN q(t) = Rz(r t) q0 (the correction stays at zero)
  EXPECT_LT(angleBetween(f.quat_WS(), truthAt(n * kDt)), Tol<T>::kAngle * 10);
  EXPECT_LT(f.lastError().norm(), T(1e-3));
}

// Steady state of a static node whose gyro reads a constant bias.
template <typename T>
double biasedRunError(double ki, Vec3<T>* integral_term) {
  Mahony<T> f(MahonyTest<T>::params(1.0, ki), T(kDt));
  const double error_rad = biasedRestError<MahonyState<T>>(f, 60000, kDt);
  *integral_term = f.params().ki * f.getState().integral_e;
  return error_rad;
}

TYPED_TEST(MahonyTest, GivenConstantGyroBiasWhenIntegralOnThenBiasRemovedAndErrorVanishes) {
  using T = TypeParam;
  Vec3<T> integral_term;
  // GIVEN a static node, gyro bias b; WHEN it runs 60 s with ki = 0.2 (PI poles ~ 4 s)
  const double err_pi = biasedRunError<T>(0.2, &integral_term);
  // THEN the integral term equals -b and the attitude error is gone. In float the integrator
  // stalls once e*dt is below an ulp of the sum: floor 5e-5 rad/s (0.003 deg/s).
  const double tol = std::is_same_v<T, float> ? 5e-5 : 1e-5;
  EXPECT_NEAR(double(integral_term.x()), -0.01, tol);
  EXPECT_NEAR(double(integral_term.y()), 0.02, tol);
  EXPECT_NEAR(double(integral_term.z()), -0.015, tol);
  EXPECT_LT(err_pi, 1e-4);
  // ... whereas with ki = 0 the proportional term must hold the bias: error ~ |b| / kp
  Vec3<T> unused;
  const double err_p = biasedRunError<T>(0.0, &unused);
  EXPECT_GT(err_p, 0.005);
}

TYPED_TEST(MahonyTest, GivenImplausibleMagnetometerWhenRunThenSixAxisKeepsHeadingFixesTilt) {
  using T = TypeParam;
  // GIVEN a resting node at roll 15, pitch 5, yaw 40 deg and a filter started at yaw 10 with
  // the right tilt wrong by 10 deg, and a magnetometer reading 200 uT (outside 20..80 uT)
  const Eigen::Quaterniond truth = truthFromEuler(15 * kDeg, 5 * kDeg, 40 * kDeg);
  const Eigen::Quaterniond start = truthFromEuler(5 * kDeg, -5 * kDeg, 10 * kDeg);
  Mahony<T> f(this->params(1.0, 0.0), T(kDt));
  f.setState(this->startAt(start));
  const Vec3<T> m_bad = cast<T>(restingM(truth).normalized() * 200.0);
  runOnReadings(f, Vec3<T>(Vec3<T>::Zero()), cast<T>(restingF(truth)), m_bad, 20000, kDt);
  // THEN the magnetometer is not used, tilt converges (gravity direction right) ...
  EXPECT_FALSE(f.lastMagUsed());
  EXPECT_LT(tiltErrorRad(f.quat_WS(), truth), 0.01 * kDeg);
  // ... and heading is not pulled to the truth (gravity carries no heading information)
  EXPECT_GT(std::fabs(wrap(double(f.euler().yaw_rad) - 40 * kDeg)), 20 * kDeg);
}

TYPED_TEST(MahonyTest, GivenStaleMagnetometerWhenOlderThanMaxAgeThenNotUsed) {
  using T = TypeParam;
  const Eigen::Quaterniond truth = truthFromEuler(0.0, 0.0, 30 * kDeg);
  Mahony<T> f(this->params(1.0, 0.0), T(kDt));
  f.setState(this->startAt(truth));
  const Vec3<T> f_S = cast<T>(restingF(truth));
  const Vec3<T> m_S = cast<T>(restingM(truth));
  // GIVEN one fresh sample; WHEN repeated without a new one, 1 ms apart (max age 50 ms)
  f.update(Vec3<T>::Zero(), f_S, m_S, T(kDt), true);
  EXPECT_TRUE(f.lastMagUsed());
  for (int k = 0; k < 49; ++k) {
    f.update(Vec3<T>::Zero(), f_S, m_S, T(kDt), false);
  }
  // THEN it is still used at 49 ms, and dropped at 51 ms (50 ms itself is at rounding's mercy)
  EXPECT_TRUE(f.lastMagUsed());
  f.update(Vec3<T>::Zero(), f_S, m_S, T(kDt), false);
  f.update(Vec3<T>::Zero(), f_S, m_S, T(kDt), false);
  EXPECT_FALSE(f.lastMagUsed());
  // ... and a fresh sample brings it back
  f.update(Vec3<T>::Zero(), f_S, m_S, T(kDt), true);
  EXPECT_TRUE(f.lastMagUsed());
}

TYPED_TEST(MahonyTest, GivenOneRestingSampleWhenFirstUpdateThenInitialisedToTruth) {
  using T = TypeParam;
  // GIVEN an uninitialised filter and a node resting at roll 5, pitch -3, yaw 140 deg
  const Eigen::Quaterniond truth = truthFromEuler(5 * kDeg, -3 * kDeg, 140 * kDeg);
  Mahony<T> f(this->params(1.0, 0.02), T(kDt));
  ASSERT_FALSE(f.getState().initialised);
  // WHEN the first update sees it
  runAtRest(f, truth, Vec3<T>(Vec3<T>::Zero()), 1, kDt);
  // THEN the attitude is the truth (tilt from gravity, heading from the levelled field)
  EXPECT_TRUE(f.getState().initialised);
  EXPECT_LT(angleBetween(f.quat_WS(), truth), Tol<T>::kAngle * 10);
}

TYPED_TEST(MahonyTest, GivenSavedStateWhenRestoredThenRunContinuesBitIdentically) {
  using T = TypeParam;
  Mahony<T> a(this->params(1.0, 0.1), T(kDt));
  Mahony<T> b(this->params(1.0, 0.1), T(kDt));
  const WanderingInput input{.dt_s = kDt};
  input.run(0, 1000, a);
  // GIVEN b restored from a's state; WHEN both continue on the same inputs; THEN equal bits
  b.setState(a.getState());
  input.run(1000, 2000, a, b);
  EXPECT_EQ(a.quat_WS().w, b.quat_WS().w);
  EXPECT_EQ(a.quat_WS().x, b.quat_WS().x);
  EXPECT_EQ(a.quat_WS().y, b.quat_WS().y);
  EXPECT_EQ(a.quat_WS().z, b.quat_WS().z);
  EXPECT_EQ(a.getState().integral_e, b.getState().integral_e);
}

}  // namespace
}  // namespace armtwin::fusion::test
