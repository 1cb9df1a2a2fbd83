// Madgwick filter: the objective's gradient against finite differences, convergence to a static
// truth (9-axis), 6-axis fallback, gyro integration with beta = 0, initialisation, the zeta bias
// compensation, save and restore. Expected values come from Eigen's double geometry.
#include "fusion/madgwick.hpp"

#include <gtest/gtest.h>

#include <random>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class MadgwickTest : public ::testing::Test {
 public:
  static MadgwickParams<T> params(double beta, double zeta = 0.0) {
    MadgwickParams<T> p;
    p.beta_rad_s = T(beta);
    p.zeta_rad_s2 = T(zeta);
    p.declination_rad = T(declinationRad());
    return p;
  }
  static MadgwickState<T> startAt(const Eigen::Quaterniond& q) {
    return initialisedAt<MadgwickState<T>>(q);
  }
};
TYPED_TEST_SUITE(MadgwickTest, Scalars);

constexpr double kDt = 0.001;

TEST(MadgwickGradient, GivenRandomQuaternionsWhenGradientThenMatchesFiniteDifferences) {
  // GIVEN the objective 0.5 |R(q)^T d - s|^2 written with Eigen's rotation matrix (the same
  // 1 - 2(..) polynomial for any q, so the derivative includes the radial direction)
  auto objective = [](const Eigen::Vector4d& v, const Eigen::Vector3d& d,
                      const Eigen::Vector3d& s) {
    const Eigen::Quaterniond q(v(0), v(1), v(2), v(3));
    return 0.5 * (q.toRotationMatrix().transpose() * d - s).squaredNorm();
  };
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = 1e-6;
  auto draw = [&](int i) {  // the draws in a fixed order
    Eigen::Vector4d r = Eigen::Vector4d::Zero();
    for (int j = 0; j < i; ++j) {
      r(j) = n(rng);
    }
    return r;
  };
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector4d v = draw(4).normalized();
    const Eigen::Vector3d d = draw(3).head<3>().normalized();
    const Eigen::Vector3d s = draw(3).head<3>().normalized();
    // WHEN the gradient is computed
    double g[4] = {0, 0, 0, 0};
    addObjectiveGradient(Quat<double>{v(0), v(1), v(2), v(3)}, d, s, g);
    // THEN it equals central differences in each of the four directions
    for (int i = 0; i < 4; ++i) {
      Eigen::Vector4d dv = Eigen::Vector4d::Zero();
      dv(i) = h;
      const double fd = (objective(v + dv, d, s) - objective(v - dv, d, s)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-7) << "trial " << trial << " component " << i;
    }
  }
}

TYPED_TEST(MadgwickTest, GivenStaticTiltAndHeadingWhenStartedWrongThenConvergesToTruth) {
  using T = TypeParam;
  // GIVEN a node resting at roll 20, pitch -15, yaw 60 deg and a filter started at the identity
  const Eigen::Quaterniond truth = truthFromEuler(20 * kDeg, -15 * kDeg, 60 * kDeg);
  Madgwick<T> f(this->params(0.1), T(kDt));
  f.setState(this->startAt(Eigen::Quaterniond::Identity()));
  ASSERT_GT(angleBetween(f.quat_WS(), truth), 60 * kDeg);
  // WHEN it runs 60 s on the resting readings (each step moves q by at most beta dt)
  runAtRest(f, truth, Vec3<T>(Vec3<T>::Zero()), 60000, kDt);
  // THEN the attitude is the truth: within 0.01 deg in double; float stalls where the step's
  // share along the remaining error drops below half an ulp of q (allow 0.05 deg)
  const double tol = (std::is_same_v<T, float> ? 0.05 : 0.01) * kDeg;
  EXPECT_LT(angleBetween(f.quat_WS(), truth), tol);
  EXPECT_TRUE(f.lastMagUsed());
}

TYPED_TEST(MadgwickTest, GivenZeroBetaWhenConstantRateThenMatchesClosedFormQuaternion) {
  using T = TypeParam;
  // GIVEN beta = 0, start q0, constant body rate omega
  const Eigen::Quaterniond q0 = truthFromEuler(10 * kDeg, 5 * kDeg, -30 * kDeg);
  const Eigen::Vector3d omega(0.3, -0.2, 0.5);
  Madgwick<T> f(this->params(0.0), T(kDt));
  f.setState(this->startAt(q0));
  // WHEN it runs 2 s
  const int n = 2000;
  runAtRest(f, q0, cast<T>(omega), n, kDt);
  // THEN q = q0 * exp(omega t / 2), up to the first-order (Euler) step's angle error of
  // |omega dt|^3 / 12 per step (2e-8 rad here) and rounding
  const Eigen::Quaterniond expected = constantRateTruth(q0, omega, n * kDt);
  EXPECT_LT(angleBetween(f.quat_WS(), expected), Tol<T>::kAngle * 10 + 1e-7);
}

TYPED_TEST(MadgwickTest, GivenImplausibleMagnetometerWhenRunThenSixAxisKeepsHeadingFixesTilt) {
  using T = TypeParam;
  // GIVEN a resting node at roll 15, pitch 5, yaw 40 deg, a filter started at yaw 10 with the
  // tilt wrong by 10 deg, and a magnetometer reading 200 uT (outside 20..80 uT)
  const Eigen::Quaterniond truth = truthFromEuler(15 * kDeg, 5 * kDeg, 40 * kDeg);
  const Eigen::Quaterniond start = truthFromEuler(5 * kDeg, -5 * kDeg, 10 * kDeg);
  Madgwick<T> f(this->params(0.1), T(kDt));
  f.setState(this->startAt(start));
  const Vec3<T> m_bad = cast<T>(restingM(truth).normalized() * 200.0);
  runOnReadings(f, Vec3<T>(Vec3<T>::Zero()), cast<T>(restingF(truth)), m_bad, 20000, kDt);
  // THEN the magnetometer is not used, the tilt converges ...
  EXPECT_FALSE(f.lastMagUsed());
  EXPECT_LT(tiltErrorRad(f.quat_WS(), truth), 0.05 * kDeg);
  // ... and the heading is not pulled to the truth (gravity carries no heading information)
  EXPECT_GT(std::fabs(wrap(double(f.euler().yaw_rad) - 40 * kDeg)), 20 * kDeg);
}

TYPED_TEST(MadgwickTest, GivenOneRestingSampleWhenFirstUpdateThenInitialisedToTruth) {
  using T = TypeParam;
  // GIVEN an uninitialised filter and a node resting at roll 5, pitch -3, yaw 140 deg
  const Eigen::Quaterniond truth = truthFromEuler(5 * kDeg, -3 * kDeg, 140 * kDeg);
  Madgwick<T> f(this->params(0.1), T(kDt));
  ASSERT_FALSE(f.getState().initialised);
  // WHEN the first update sees it
  runAtRest(f, truth, Vec3<T>(Vec3<T>::Zero()), 1, kDt);
  // THEN the attitude is the truth (tilt from gravity, heading from the levelled field)
  EXPECT_TRUE(f.getState().initialised);
  EXPECT_LT(angleBetween(f.quat_WS(), truth), Tol<T>::kAngle * 10);
}

// Steady state of a static node whose gyro reads a constant bias.
template <typename T>
double biasedRunError(double zeta, Vec3<T>* bias_est) {
  Madgwick<T> f(MadgwickTest<T>::params(0.005, zeta), T(kDt));
  const double error_rad = biasedRestError<MadgwickState<T>>(f, 120000, kDt);
  *bias_est = f.getState().bias_rad_s;
  return error_rad;
}

TYPED_TEST(MadgwickTest, GivenConstantGyroBiasWhenZetaOnThenBiasEstimatedAndErrorShrinks) {
  using T = TypeParam;
  // GIVEN a static node with gyro bias b, |b| / 2 = 0.0135 above beta = 0.005 rad/s (the
  // normalised gradient step has the fixed size beta, so a smaller bias would simply be held);
  // WHEN it runs 120 s with zeta = 0.01 rad/s^2
  Vec3<T> est;
  const double err_z = biasedRunError<T>(0.01, &est);
  // THEN the estimate is b (within 1e-4 rad/s: the integrator only moves while the normalised
  // gradient has a direction, and that direction is noisy near convergence) ...
  EXPECT_NEAR(double(est.x()), 0.01, 1e-4);
  EXPECT_NEAR(double(est.y()), -0.02, 1e-4);
  EXPECT_NEAR(double(est.z()), 0.015, 1e-4);
  // ... and the attitude error is far below the zeta = 0 case, where the gradient step cannot
  // hold the bias and the attitude drifts away
  Vec3<T> unused;
  const double err_0 = biasedRunError<T>(0.0, &unused);
  EXPECT_GT(err_0, 0.1);
  EXPECT_LT(err_z, 0.1 * err_0);
}

TYPED_TEST(MadgwickTest, GivenSavedStateWhenRestoredThenRunContinuesBitIdentically) {
  using T = TypeParam;
  Madgwick<T> a(this->params(0.1, 0.005), T(kDt));
  Madgwick<T> b(this->params(0.1, 0.005), T(kDt));
  const WanderingInput input{.dt_s = kDt};
  input.run(0, 1000, a);
  // GIVEN b restored from a's state; WHEN both continue on the same inputs; THEN equal bits
  b.setState(a.getState());
  input.run(1000, 2000, a, b);
  expectSameBits(a.quat_WS(), b.quat_WS());
  EXPECT_EQ(a.getState().bias_rad_s, b.getState().bias_rad_s);
}

}  // namespace
}  // namespace armtwin::fusion::test
