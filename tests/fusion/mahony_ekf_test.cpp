// Mahony-EKF in the paper's form (paperMahonyEkfParams): the EKF limits against the Mahony output,
// both outputs consistent, the pitch sweep through 90 deg, and a saved and restored State
// reproducing a run bit for bit.
#include "fusion/mahony_ekf.hpp"

#include <gtest/gtest.h>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class MahonyEkfTest : public ::testing::Test {
 protected:
  static MahonyEkfParams<T> params() {
    MahonyEkfParams<T> p = paperMahonyEkfParams<T>();
    p.mahony.declination_rad = T(declinationRad());
    return p;
  }
};
TYPED_TEST_SUITE(MahonyEkfTest, Scalars);

constexpr double kDt = 0.001;

// A node turning about world up at r rad/s from a tilted start; sensors sampled at step start.
struct Turn {
  Eigen::Quaterniond q0 = truthFromEuler(15 * kDeg, -10 * kDeg, 20 * kDeg);
  double r = 0.6;
  Eigen::Quaterniond at(double t) const {
    return Eigen::Quaterniond(Eigen::AngleAxisd(r * t, Eigen::Vector3d::UnitZ())) * q0;
  }
  Eigen::Vector3d omega_S() const { return q0.conjugate() * Eigen::Vector3d(0, 0, r); }
};

TYPED_TEST(MahonyEkfTest, GivenTinyRWhenRunThenAfterFollowsBefore) {
  using T = TypeParam;
  // GIVEN R0 = 1e-12 rad^2 and a gyro with a bias the EKF prediction would integrate
  auto p = this->params();
  p.ekf.r0_rad2 = Vec3<T>::Constant(T(1e-12));
  MahonyEkf<T> f(p, T(kDt));
  const Turn turn;
  const Eigen::Vector3d bias(0.02, -0.01, 0.03);
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {
    const Eigen::Quaterniond q = turn.at(k * kDt);
    // WHEN each update runs
    f.update(cast<T>(turn.omega_S() + bias), cast<T>(restingF(q)), cast<T>(restingM(q)), T(kDt));
    // THEN the EKF output is Mahony's (to the one-step lag R / (Q dt + R) ~ 1e-4 of a step)
    const EulerAngles<T> b = f.eulerBefore();
    const EulerAngles<T> a = f.eulerAfter();
    worst = std::max({worst, std::fabs(wrap(double(a.roll_rad - b.roll_rad))),
                      std::fabs(wrap(double(a.pitch_rad - b.pitch_rad))),
                      std::fabs(wrap(double(a.yaw_rad - b.yaw_rad)))});
  }
  EXPECT_LT(worst, 1e-6);
}

TYPED_TEST(MahonyEkfTest, GivenHugeRWhenGyroBiasedThenAfterIsGyroIntegralBeforeIsCorrected) {
  using T = TypeParam;
  // GIVEN R0 = 1e12 rad^2, a static level node at yaw 30 deg, and a yaw-rate bias 0.01 rad/s
  auto p = this->params();
  p.ekf.r0_rad2 = Vec3<T>::Constant(T(1e12));
  MahonyEkf<T> f(p, T(kDt));
  const Eigen::Quaterniond truth = truthFromEuler(0.0, 0.0, 30 * kDeg);
  const Vec3<T> w(T(0), T(0), T(0.01));
  // WHEN it runs 10 s (the first update initialises both filters to the truth)
  runAtRest(f, truth, w, 10001, kDt);
  // THEN after correction = gyro integral: yaw 30 deg + 0.01 * 10 s; roll, pitch 0
  // (float: 10^4 additions of 1e-5 rad to 0.6 rad each round by up to 3e-8 -> 3e-4 rad)
  const double tol = std::is_same_v<T, float> ? 3e-4 : 1e-9;
  EXPECT_NEAR(double(f.eulerAfter().yaw_rad), 30 * kDeg + 0.1, tol);
  EXPECT_NEAR(double(f.eulerAfter().roll_rad), 0.0, 1e-6);
  EXPECT_NEAR(double(f.eulerAfter().pitch_rad), 0.0, 1e-6);
  // ... while Mahony's magnetometer holds the heading to within bias / (kp * yaw gain) ~ 2 deg
  EXPECT_LT(std::fabs(double(f.eulerBefore().yaw_rad) - 30 * kDeg), 3 * kDeg);
}

TYPED_TEST(MahonyEkfTest, GivenBiasCorrectedOptionWhenGyroBiasedThenEkfDoesNotDrift) {
  using T = TypeParam;
  // GIVEN R0 = 1e12 rad^2 (the EKF only predicts), a biased gyro, and the EKF fed with the gyro
  // minus Mahony's bias estimate
  auto p = this->params();
  p.ekf.r0_rad2 = Vec3<T>::Constant(T(1e12));
  p.mahony.ki = T(0.5);
  p.ekf_uses_bias_corrected_gyro = true;
  MahonyEkf<T> f(p, T(kDt));
  const Eigen::Quaterniond truth = truthFromEuler(0.0, 0.0, 30 * kDeg);
  const Vec3<T> w(T(0), T(0), T(0.01));
  // WHEN it runs 60 s
  runAtRest(f, truth, w, 60000, kDt);
  // THEN the EKF differs from Mahony only by the proportional term it does not get:
  // yaw_after - yaw_before = -kp * integral(e_z) -> kp * b / ki = 0.02 rad once Mahony's
  // integral has settled at -b/ki (Mahony itself back on 30 deg); the raw integral would be 0.6.
  EXPECT_NEAR(double(f.eulerAfter().yaw_rad), 30 * kDeg + 0.01 / 0.5, 1e-3);
  EXPECT_NEAR(double(f.eulerBefore().yaw_rad), 30 * kDeg, 1e-3);
  EXPECT_NEAR(double(p.mahony.ki * f.mahony().getState().integral_e.z()), -0.01, 1e-4);
}

TYPED_TEST(MahonyEkfTest, GivenAnyRunWhenReadingOutputsThenQuaternionsMatchEulerAngles) {
  using T = TypeParam;
  MahonyEkf<T> f(this->params(), T(kDt));
  const Turn turn;
  for (int k = 0; k < 1500; ++k) {
    const Eigen::Quaterniond q = turn.at(k * kDt);
    f.update(cast<T>(turn.omega_S()), cast<T>(restingF(q)), cast<T>(restingM(q)), T(kDt));
  }
  // GIVEN the four outputs; THEN each quaternion is the rotation of its Euler triple, and
  // with consistent sensors both equal the truth
  auto fromE = [](const EulerAngles<T>& e) {
    return truthFromEuler(double(e.roll_rad), double(e.pitch_rad), double(e.yaw_rad));
  };
  EXPECT_LT(angleBetween(f.quatBefore_WS(), fromE(f.eulerBefore())), 1e-5);
  EXPECT_LT(angleBetween(f.quatAfter_WS(), fromE(f.eulerAfter())), 1e-5);
  const Eigen::Quaterniond truth = turn.at(1500 * kDt);
  EXPECT_LT(angleBetween(f.quatBefore_WS(), truth), 1e-3);
  EXPECT_LT(angleBetween(f.quatAfter_WS(), truth), 1e-3);
}

TYPED_TEST(MahonyEkfTest, GivenPitchSweepThrough90WhenRunThenFiniteAndBackOnTrack) {
  using T = TypeParam;
  // GIVEN a node rotating about its own y axis at 0.5 rad/s from level: pitch passes 90 deg at
  // t = pi, and the node ends upside down at t = 5 s (pitch 180 - 143 deg, roll, yaw flipped)
  MahonyEkf<T> f(this->params(), T(kDt));
  const Eigen::Quaterniond q0 = truthFromEuler(0.0, 0.0, 45 * kDeg);
  const Eigen::Vector3d w(0, 0.5, 0);
  auto at = [&](double t) {
    return q0 * Eigen::Quaterniond(Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d::UnitY()));
  };
  bool saw_gimbal = false;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Quaterniond q = at(k * kDt);
    // WHEN it runs
    f.update(cast<T>(w), cast<T>(restingF(q)), cast<T>(restingM(q)), T(kDt));
    // THEN every output stays finite; inside the band after == before
    const EulerAngles<T> a = f.eulerAfter();
    ASSERT_TRUE(std::isfinite(a.roll_rad) && std::isfinite(a.pitch_rad) && std::isfinite(a.yaw_rad))
        << "step " << k;
    ASSERT_TRUE(f.ekf().getState().P_rad2.allFinite()) << "step " << k;
    if (f.ekf().lastNearGimbal()) {
      saw_gimbal = true;
      EXPECT_EQ(a.pitch_rad, f.eulerBefore().pitch_rad);
    }
  }
  EXPECT_TRUE(saw_gimbal);
  // ... and after the pass both outputs are the truth again
  const Eigen::Quaterniond truth = at(5000 * kDt);
  EXPECT_LT(angleBetween(f.quatAfter_WS(), truth), 0.05 * kDeg);
  EXPECT_LT(angleBetween(f.quatBefore_WS(), truth), 0.05 * kDeg);
}

TYPED_TEST(MahonyEkfTest, GivenSavedStateWhenRestoredThenRunContinuesBitIdentically) {
  using T = TypeParam;
  const WanderingInput input{.dt_s = kDt, .f_x_m_s2 = 2.0};
  MahonyEkf<T> a(this->params(), T(kDt));
  input.run(0, 1500, a);
  // GIVEN a second filter restored from the saved State (a fresh object, same Params)
  const MahonyEkfState<T> saved = a.getState();
  MahonyEkf<T> b(this->params(), T(kDt));
  b.setState(saved);
  EXPECT_EQ(a.eulerBefore().yaw_rad, b.eulerBefore().yaw_rad);
  // WHEN both continue on the same inputs
  input.run(1500, 3000, a, b);
  // THEN every output and the whole state are equal bit for bit
  EXPECT_EQ(a.eulerAfter().roll_rad, b.eulerAfter().roll_rad);
  EXPECT_EQ(a.eulerAfter().pitch_rad, b.eulerAfter().pitch_rad);
  EXPECT_EQ(a.eulerAfter().yaw_rad, b.eulerAfter().yaw_rad);
  EXPECT_EQ(a.quatBefore_WS().w, b.quatBefore_WS().w);
  EXPECT_EQ(a.quatBefore_WS().z, b.quatBefore_WS().z);
  EXPECT_EQ(a.getState().ekf.P_rad2, b.getState().ekf.P_rad2);
  EXPECT_EQ(a.getState().mahony.integral_e, b.getState().mahony.integral_e);
  // ... and the restored run differs from one that was reset (the state mattered)
  MahonyEkf<T> c(this->params(), T(kDt));
  input.run(1500, 3000, c);
  EXPECT_NE(a.eulerAfter().yaw_rad, c.eulerAfter().yaw_rad);
}

// Not typed: float against double on the same stream (the target's scalar against an
// independent, more precise run of the same algorithm).
TEST(MahonyEkfFloatVsDouble, GivenSameMovingStreamWhenRunInFloatAndDoubleThenOutputsAgree) {
  MahonyEkfParams<float> pf;
  MahonyEkfParams<double> pd;
  pf.mahony.declination_rad = float(declinationRad());
  pd.mahony.declination_rad = declinationRad();
  MahonyEkf<float> ff(pf, 0.001f);
  MahonyEkf<double> fd(pd, 0.001);
  // GIVEN a node swinging in pitch and yaw (30 deg back and forth, as the paper's stepper test),
  // with a gyro bias and an accelerating phase, all from Eigen's double geometry
  Eigen::Quaterniond q = truthFromEuler(5 * kDeg, 0.0, 20 * kDeg);
  double worst = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double t = k * kDt;
    const Eigen::Vector3d w(0.1 * std::sin(0.7 * t), 0.52 * std::cos(t), 0.3 * std::sin(t));
    const Eigen::Vector3d a_S(0.5 * std::sin(3 * t), 0.0, 0.0);
    const Eigen::Vector3d f = restingF(q) + a_S;
    const Eigen::Vector3d m = restingM(q);
    const Eigen::Vector3d w_meas = w + Eigen::Vector3d(0.005, -0.003, 0.004);
    // WHEN both run
    ff.update(cast<float>(w_meas), cast<float>(f), cast<float>(m), 0.001f, k % 10 == 0);
    fd.update(w_meas, f, m, 0.001, k % 10 == 0);
    q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm() * kDt, w.normalized()))).normalized();
    const EulerAngles<float> a = ff.eulerAfter();
    const EulerAngles<double> b = fd.eulerAfter();
    worst = std::max({worst, std::fabs(wrap(double(a.roll_rad) - b.roll_rad)),
                      std::fabs(wrap(double(a.pitch_rad) - b.pitch_rad)),
                      std::fabs(wrap(double(a.yaw_rad) - b.yaw_rad))});
  }
  // THEN they agree within 0.005 deg all the way (measured 0.001 deg; float floors: docs/fusion.md)
  EXPECT_LT(worst, 0.005 * kDeg);
  ::testing::Test::RecordProperty("worst_float_vs_double_rad", std::to_string(worst));
}

}  // namespace
}  // namespace armtwin::fusion::test
