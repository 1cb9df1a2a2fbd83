// Euler-angle EKF: Jacobian (eq 23) against finite differences of eq 21, the R -> infinity and
// R -> 0 limits, innovation wrapping, adaptive R, angle normalisation, the near-gimbal branch.
#include "fusion/euler_ekf.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <limits>
#include <random>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class EulerEkfTest : public ::testing::Test {};
TYPED_TEST_SUITE(EulerEkfTest, Scalars);

// Eq 21 written here from the paper with std:: functions in double, independent of ours.
Eigen::Vector3d predictEq21(const Eigen::Vector3d& x, const Eigen::Vector3d& w, double dt) {
  const double sr = std::sin(x(0)), cr = std::cos(x(0)), tp = std::tan(x(1)),
               sec = 1.0 / std::cos(x(1));
  Eigen::Matrix3d W;
  W << 1, sr * tp, cr * tp, 0, cr, -sr, 0, sr * sec, cr * sec;
  return x + W * w * dt;
}

TYPED_TEST(EulerEkfTest, GivenGridOfAttitudesAndRatesWhenJacobianThenMatchesFiniteDifferences) {
  using T = TypeParam;
  const double dt = 0.01;
  const double h = 1e-6;
  int checked = 0;
  for (double roll : {-170.0, -90.0, -30.0, 0.0, 45.0, 120.0, 179.0}) {
    for (double pitch : {-80.0, -45.0, -10.0, 0.0, 20.0, 60.0, 85.0}) {
      for (const Eigen::Vector3d& w :
           {Eigen::Vector3d(0.5, -1.0, 2.0), Eigen::Vector3d(-3.0, 0.2, -0.7),
            Eigen::Vector3d(0.0, 5.0, 0.0), Eigen::Vector3d(1.0, 1.0, 1.0)}) {
        const Eigen::Vector3d x(roll * kDeg, pitch * kDeg, 0.3);
        // GIVEN central differences of eq 21 in double
        Eigen::Matrix3d fd;
        for (int j = 0; j < 3; ++j) {
          Eigen::Vector3d dx = Eigen::Vector3d::Zero();
          dx(j) = h;
          fd.col(j) = (predictEq21(x + dx, w, dt) - predictEq21(x - dx, w, dt)) / (2 * h);
        }
        // WHEN our Phi is evaluated in T
        const Mat3<T> phi = predictionJacobian(cast<T>(x), cast<T>(w), T(dt));
        // THEN they agree to the truncation/rounding of each (relative to the entry scale)
        const double scale = 1.0 + fd.cwiseAbs().maxCoeff();
        const double tol = (std::is_same_v<T, float> ? 2e-6 : 1e-8) * scale;
        for (int i = 0; i < 3; ++i) {
          for (int j = 0; j < 3; ++j) {
            ASSERT_NEAR(double(phi(i, j)), fd(i, j), tol)
                << "roll " << roll << " pitch " << pitch << " entry " << i << j;
          }
        }
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 7 * 7 * 4);
}

TYPED_TEST(EulerEkfTest, GivenHugeRWhenRunThenIntegratesGyroIgnoringMeasurement) {
  using T = TypeParam;
  // GIVEN R = 1e12 rad^2, a state at roll 10, pitch 20, yaw 30 deg, body rates of a turn about
  // world up at r = 0.5 rad/s (omega_S = r * third row of R(q)), and a useless measurement z = 0
  EulerEkfParams<T> p;
  p.r0_rad2 = Vec3<T>::Constant(T(1e12));
  EulerEkf<T> ekf(p, T(0.001));
  const double roll = 10 * kDeg, pitch = 20 * kDeg, yaw0 = 30 * kDeg, r = 0.5;
  ekf.initialise(Vec3<T>(T(roll), T(pitch), T(yaw0)));
  const Eigen::Vector3d omega_S =
      truthFromEuler(roll, pitch, yaw0).conjugate() * Eigen::Vector3d(0, 0, r);
  const Vec3<T> z = Vec3<T>::Zero();
  const Vec3<T> f_S(T(0), T(0), T(kG));
  // WHEN it runs 8 s
  const int n = 8000;
  for (int k = 0; k < n; ++k) {
    ekf.update(cast<T>(omega_S), z, f_S, T(0.001));
  }
  // THEN roll and pitch stay, yaw = yaw0 + r t wrapped to +-180 deg (here 259 deg -> -101 deg).
  // Float: 8000 additions to |yaw| ~ 3 rad lose up to half an ulp (1.2e-7) each -> 1e-3 rad.
  const double tol = std::is_same_v<T, float> ? 1e-3 : 1e-9;
  EXPECT_NEAR(double(ekf.x_rad()(0)), roll, tol);
  EXPECT_NEAR(double(ekf.x_rad()(1)), pitch, tol);
  EXPECT_NEAR(double(ekf.x_rad()(2)), wrap(yaw0 + r * n * 0.001), tol);
  EXPECT_LT(double(ekf.x_rad()(2)), 0.0);
}

TYPED_TEST(EulerEkfTest, GivenTinyRWhenRunThenFollowsMeasurement) {
  using T = TypeParam;
  // GIVEN R = 1e-12 rad^2 and a gyro reading zero while the measurement moves
  EulerEkfParams<T> p;
  p.r0_rad2 = Vec3<T>::Constant(T(1e-12));
  EulerEkf<T> ekf(p, T(0.001));
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.001;
    const Vec3<T> z(T(0.3 * std::sin(t)), T(0.2 * std::cos(t)), T(wrap(1.0 + 1.5 * t)));
    // WHEN each update runs
    ekf.update(Vec3<T>::Zero(), z, Vec3<T>(T(0), T(0), T(kG)), T(0.001));
    // THEN the state is the measurement (K ~ I)
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::fabs(wrap(double(ekf.x_rad()(i)) - double(z(i)))));
    }
  }
  // Residual lag R / (Q dt + R) * (measurement step 1.5e-3 rad) = 1.5e-7 rad; float adds
  // rounding of a 3 rad state (ulp 2.4e-7).
  EXPECT_LT(worst, (std::is_same_v<T, float> ? 1e-6 : 3e-7));
}

TYPED_TEST(EulerEkfTest, GivenYawAcrossPlusMinus180WhenCorrectedThenInnovationWrapped) {
  using T = TypeParam;
  // GIVEN x yaw = 179 deg, P = R (so K = 1/2 with Q = 0), no rotation, z yaw = -179 deg
  EulerEkfParams<T> p;
  p.q_rad2_s = Vec3<T>::Zero();
  p.r0_rad2 = Vec3<T>::Constant(T(0.01));
  p.p0_rad2 = Vec3<T>::Constant(T(0.01));
  EulerEkf<T> ekf(p, T(0.001));
  ekf.initialise(Vec3<T>(T(179 * kDeg), T(0), T(179 * kDeg)));
  // WHEN one update runs
  ekf.update(Vec3<T>::Zero(), Vec3<T>(T(-179 * kDeg), T(0), T(-179 * kDeg)),
             Vec3<T>(T(0), T(0), T(kG)), T(0.001));
  // THEN roll and yaw move the short way, to 180 deg (either sign), not through 0
  EXPECT_NEAR(std::fabs(double(ekf.x_rad()(0))), kPi, 1e-6);
  EXPECT_NEAR(std::fabs(double(ekf.x_rad()(2))), kPi, 1e-6);
  EXPECT_NEAR(double(ekf.getState().P_rad2(2, 2)), 0.005, 1e-8);
}

TYPED_TEST(EulerEkfTest, GivenSpecificForceWhenRScaleThenMatchesFormula) {
  using T = TypeParam;
  EulerEkf<T> ekf;  // c = 400, d = 0.02
  // |f| = g and inside the dead zone: factor 1
  EXPECT_EQ(ekf.rScale(Vec3<T>(T(0), T(0), T(kG))), T(1));
  EXPECT_EQ(ekf.rScale(Vec3<T>(T(0), T(0), T(1.015 * kG))), T(1));
  // |f| = 1.5 g: 1 + 400 * (0.5 - 0.02)^2 = 93.16; |f| = 0.8 g: 1 + 400 * 0.18^2 = 13.96
  EXPECT_NEAR(double(ekf.rScale(Vec3<T>(T(0.9 * kG), T(0), T(1.2 * kG)))), 93.16, 1e-3);
  EXPECT_NEAR(double(ekf.rScale(Vec3<T>(T(0), T(-0.8 * kG), T(0)))), 13.96, 1e-3);
}

TYPED_TEST(EulerEkfTest, GivenPitchBeyond90WhenNormalisedThenSameRotationInRange) {
  using T = TypeParam;
  // GIVEN (roll, pitch, yaw) = (0.4, 1.9, -2.8) rad, pitch past 90 deg
  Vec3<T> x(T(0.4), T(1.9), T(-2.8));
  Mat3<T> P = Mat3<T>::Constant(T(0.1));
  P.diagonal().setConstant(T(1));
  // WHEN normalised
  EulerEkf<T>::normaliseAngles(x, P);
  // THEN pitch in [-pi/2, pi/2], roll and yaw in (-pi, pi], same rotation, P's pitch
  // couplings flipped
  EXPECT_NEAR(double(x(1)), kPi - 1.9, 1e-6);
  EXPECT_NEAR(double(x(0)), 0.4 - kPi, 1e-6);
  EXPECT_NEAR(double(x(2)), -2.8 + kPi, 1e-6);
  const Eigen::Quaterniond a = truthFromEuler(0.4, 1.9, -2.8);
  const Eigen::Quaterniond b = truthFromEuler(double(x(0)), double(x(1)), double(x(2)));
  EXPECT_LT(a.angularDistance(b), 1e-5);
  EXPECT_EQ(P(0, 1), T(-0.1));
  EXPECT_EQ(P(2, 1), T(-0.1));
  EXPECT_EQ(P(0, 2), T(0.1));
}

TYPED_TEST(EulerEkfTest, GivenPitchNear90WhenUpdatedThenTakesMeasurementWithoutNaN) {
  using T = TypeParam;
  EulerEkf<T> ekf;  // gimbal band |pitch| > 87 deg
  ekf.initialise(Vec3<T>(T(0.1), T(88 * kDeg), T(0.2)));
  // GIVEN the state inside the band and a fast rate that would blow up tan/sec
  const Vec3<T> z(T(0.3), T(89.9 * kDeg), T(-0.5));
  // WHEN updated
  ekf.update(Vec3<T>(T(1), T(30), T(-30)), z, Vec3<T>(T(0), T(0), T(kG)), T(0.001));
  // THEN x = z, P = R, and the branch is reported
  EXPECT_TRUE(ekf.lastNearGimbal());
  EXPECT_EQ(ekf.x_rad(), z);
  EXPECT_EQ(ekf.getState().P_rad2, Mat3<T>(ekf.params().r0_rad2.asDiagonal()));
  // ... and exactly at 90 deg nothing becomes NaN either
  ekf.update(Vec3<T>(T(1), T(30), T(-30)), Vec3<T>(T(0), T(kPi / 2), T(0)),
             Vec3<T>(T(0), T(0), T(kG)), T(0.001));
  EXPECT_TRUE(ekf.x_rad().allFinite());
  EXPECT_TRUE(ekf.getState().P_rad2.allFinite());
}

}  // namespace
}  // namespace armtwin::fusion::test

namespace armtwin::fusion::test {
namespace {

// The textbook step in Eigen matrix expressions (the form predict() and correct() replaced):
// x- = x + W w dt, P- = Phi P Phi^T + Q; K = P-(P- + R)^-1, x = x- + K y, P = sym((I - K) P-).
template <typename T>
void textbookStep(Vec3<T>& x, Mat3<T>& p, const Vec3<T>& w, const Vec3<T>& z, const Vec3<T>& r,
                  const Vec3<T>& q_step, T dt) {
  Mat3<T> wm, phi;
  predictionMatrices(x, w, dt, wm, phi);
  x += wm * (w * dt);
  Mat3<T> pm_ = phi * p * phi.transpose();
  pm_.diagonal() += q_step;
  p = pm_;
  EulerEkf<T>::normaliseAngles(x, p);
  Vec3<T> y = z - x;
  y.x() = pm::wrapPi(y.x());
  y.z() = pm::wrapPi(y.z());
  Mat3<T> s = p;
  s.diagonal() += r;
  const Mat3<T> k = p * s.inverse();
  x += k * y;
  const Mat3<T> pn = (Mat3<T>::Identity() - k) * p;
  p = T(0.5) * (pn + pn.transpose());
  EulerEkf<T>::normaliseAngles(x, p);
}

TYPED_TEST(EulerEkfTest, GivenRandomStatesWhenStepThenMatchesTheTextbookMatrixExpressions) {
  using T = TypeParam;
  // GIVEN random states with a full (correlated) P, rates, measurements and R
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    EulerEkfParams<T> params;
    params.q_rad2_s = Vec3<T>(T(1e-5 * (1.5 + u(rng))), T(2e-5), T(1e-3 * (1.1 + u(rng))));
    EulerEkf<T> ekf(params, T(0.001));
    EulerEkfState<T> st;
    st.x_rad = Vec3<T>(T(3.0 * u(rng)), T(1.4 * u(rng)), T(3.0 * u(rng)));
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i) = 0.01 * u(rng) * (trial % 2 ? 1.0 : 10.0);
    st.P_rad2 = (a * a.transpose() + 1e-4 * Eigen::Matrix3d::Identity()).cast<T>();
    st.initialised = true;
    ekf.setState(st);
    const Vec3<T> w(T(3.0 * u(rng)), T(3.0 * u(rng)), T(3.0 * u(rng)));
    const Vec3<T> z(T(3.1 * u(rng)), T(1.5 * u(rng)), T(3.1 * u(rng)));
    const Vec3<T> r(T(1e-4 * (1.2 + u(rng))), T(1e-4), T(1e-2 * (1.2 + u(rng))));
    // WHEN our written-out step runs in T, and the Eigen expressions in double on the same inputs
    ekf.predict(w, T(0.001));
    ekf.correct(z, r);
    Eigen::Vector3d x = st.x_rad.template cast<double>();
    Eigen::Matrix3d p = st.P_rad2.template cast<double>();
    textbookStep<double>(x, p, w.template cast<double>(), z.template cast<double>(),
                         r.template cast<double>(),
                         ekf.coefficients().q_step_rad2.template cast<double>(), 0.001);
    // ... and the same expressions in T, for the rounding T itself brings
    Vec3<T> xt = st.x_rad;
    Mat3<T> pt = st.P_rad2;
    textbookStep<T>(xt, pt, w, z, r, ekf.coefficients().q_step_rad2, T(0.001));
    // THEN ours is as close to the double result as the textbook form in T is (within 4x, plus
    // 128 / 64 eps for x / P, P relative to the largest entry of P-: P- - K P- and (I - K) P- cancel
    // differently when R << P-), and exactly symmetric
    const double eps = std::numeric_limits<T>::epsilon();
    const double p_scale = st.P_rad2.template cast<double>().cwiseAbs().maxCoeff();  // ~ P-
    for (int i = 0; i < 3; ++i) {
      const double ref_x = std::abs(double(xt[i]) - x[i]);
      ASSERT_LE(std::abs(double(ekf.x_rad()[i]) - x[i]), 4 * ref_x + 128 * eps * (1.0 + std::abs(x[i])))
          << "trial " << trial;
      for (int j = 0; j < 3; ++j) {
        const double ref_p = std::abs(double(pt(i, j)) - p(i, j));
        ASSERT_LE(std::abs(double(ekf.getState().P_rad2(i, j)) - p(i, j)),
                  4 * ref_p + 64 * eps * p_scale)
            << "trial " << trial << " P" << i << j;
        ASSERT_EQ(ekf.getState().P_rad2(i, j), ekf.getState().P_rad2(j, i));
      }
    }
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
}

}  // namespace
}  // namespace armtwin::fusion::test
