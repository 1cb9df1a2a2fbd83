// The robust parts of the fusion (fusion/robust_gates.hpp) on their own and inside Mahony: rest
// detection and the bias learned at rest, the magnetic disturbance detector's hysteresis and new
// field, the accelerometer rejection's recovery, and the bounded heading re-acquisition. Expected
// values are worked out from each part's definition (times, closed-form low-passes) and from
// Eigen's double geometry.
#include "fusion/robust_gates.hpp"

#include <gtest/gtest.h>

#include "fusion/mahony.hpp"
#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class RobustGatesTest : public ::testing::Test {};
TYPED_TEST_SUITE(RobustGatesTest, Scalars);

constexpr double kDt = 0.001;

TYPED_TEST(RobustGatesTest, GivenAStillNodeWhenRunThenRestAfterMinTimeAndBiasConverges) {
  using T = TypeParam;
  // GIVEN a still node whose gyro reads a constant bias b (below rate_max, 2 deg/s)
  RestBiasParams<T> p;
  RestBiasState<T> s;
  const Vec3<T> b(T(0.01), T(-0.02), T(0.005));  // [rad/s]
  const Vec3<T> f(T(0), T(0), T(kG));
  // WHEN it runs: the low-passes start on the first sample, so rest time counts from the second
  int first_rest = -1;
  const int n = 30000;
  for (int k = 0; k < n; ++k) {
    const bool rest = RestBias<T>::update(p, s, b, f, T(kDt));
    if (rest && first_rest < 0) first_rest = k;
  }
  // THEN rest starts once min_s (1.5 s) has been accumulated, within a tick of rounding
  EXPECT_NEAR(first_rest, 1500, 1);
  // AND the bias follows b as a first-order low-pass of bias_tau_s (3 s) from then on:
  // |b - bias| = |b| (1 - a)^(steps), a = dt / (tau + dt)
  const double a = kDt / (3.0 + kDt);
  const double left = std::pow(1.0 - a, n - first_rest);
  // (float: the sum's rounding over 28,500 steps, a few ulp of 0.02)
  const double tol = std::is_same_v<T, float> ? 5e-6 : 1e-9;
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(double(s.bias_S[i]), double(b[i]) * (1.0 - left), tol) << i;
}

TYPED_TEST(RobustGatesTest, GivenASteadySlowRotationWhenRunThenNeverRestAndNoBias) {
  using T = TypeParam;
  // GIVEN a steady rotation of 3 deg/s about the vertical (deviations from the low-pass vanish,
  // but the rate exceeds rate_max, 2 deg/s)
  RestBiasParams<T> p;
  RestBiasState<T> s;
  const Vec3<T> w(T(0), T(0), T(3 * kDeg));
  // WHEN it runs 10 s THEN it is never at rest and learns no bias
  for (int k = 0; k < 10000; ++k)
    ASSERT_FALSE(RestBias<T>::update(p, s, w, Vec3<T>(T(0), T(0), T(kG)), T(kDt))) << k;
  EXPECT_EQ(s.bias_S.norm(), T(0));
}

TYPED_TEST(RobustGatesTest, GivenANormStepWhenItReturnsThenUndisturbedOnlyAfterMinTimeInside) {
  using T = TypeParam;
  // GIVEN a reference of 50 uT, dip -60 deg, learned from the first sample
  MagDisturbanceParams<T> p;
  MagDisturbanceState<T> s;
  const T dip = T(-60 * kDeg);
  ASSERT_TRUE(MagDisturbance<T>::update(p, s, T(50), dip, T(kDt)));
  // WHEN the norm steps to 56 uT (12 %, above norm_tol 10 %) for 1 s
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(MagDisturbance<T>::update(p, s, T(56), dip, T(kDt)));
  // THEN disturbed; back at 53 uT (6 %: inside the tolerance, outside hysteresis * tol = 5 %) it
  // stays disturbed however long
  for (int k = 0; k < 2000; ++k) EXPECT_FALSE(MagDisturbance<T>::update(p, s, T(53), dip, T(kDt)));
  // AND back at 50 uT it is undisturbed once undisturbed_min_s (0.5 s) has passed
  int freed = -1;
  for (int k = 0; k < 1000 && freed < 0; ++k)
    if (MagDisturbance<T>::update(p, s, T(50), dip, T(kDt))) freed = k;
  EXPECT_NEAR(freed, 499, 1);
  EXPECT_FALSE(s.disturbed);
}

TYPED_TEST(RobustGatesTest, GivenADipChangeAtTheSameNormWhenRunThenDisturbed) {
  using T = TypeParam;
  // GIVEN a reference field; WHEN only its dip moves by 20 deg (above dip_tol, 15 deg), as beside
  // the stationary magnet of BROAD trial 30 whose norm stays within 3 %
  MagDisturbanceParams<T> p;
  MagDisturbanceState<T> s;
  ASSERT_TRUE(MagDisturbance<T>::update(p, s, T(44), T(-69 * kDeg), T(kDt)));
  // THEN the sample is rejected
  EXPECT_FALSE(MagDisturbance<T>::update(p, s, T(44), T(-49 * kDeg), T(kDt)));
  EXPECT_TRUE(s.disturbed);
}

TYPED_TEST(RobustGatesTest, GivenASteadyDisturbanceWhenItLastsNewFieldTimeThenItIsTheReference) {
  using T = TypeParam;
  // GIVEN a reference of 45 uT, and then a steady field of 30 uT (a magnet that stays)
  MagDisturbanceParams<T> p;
  MagDisturbanceState<T> s;
  const T dip = T(-65 * kDeg);
  ASSERT_TRUE(MagDisturbance<T>::update(p, s, T(45), dip, T(kDt)));
  // WHEN it lasts: rejected for new_field_s (20 s, counted from its second sample), then accepted
  int accepted = -1;
  for (int k = 0; k < 25000 && accepted < 0; ++k)
    if (MagDisturbance<T>::update(p, s, T(30), dip, T(kDt))) accepted = k;
  EXPECT_NEAR(accepted, 20000, 2);
  // THEN the new field is the reference
  EXPECT_NEAR(double(s.ref_norm_uT), 30.0, 1e-4);
  EXPECT_NEAR(double(s.ref_dip_rad), -65 * kDeg, 1e-5);
  // AND with new_field_s = 0 the same disturbance is never accepted
  MagDisturbanceParams<T> never = p;
  never.new_field_s = T(0);
  MagDisturbanceState<T> s2;
  MagDisturbance<T>::update(never, s2, T(45), dip, T(kDt));
  for (int k = 0; k < 30000; ++k) ASSERT_FALSE(MagDisturbance<T>::update(never, s2, T(30), dip, T(kDt)));
}

TYPED_TEST(RobustGatesTest, GivenEndlessRejectionWhenRunThenRecoveryBurstsOfTriggerOverRatio) {
  using T = TypeParam;
  // GIVEN every sample far from gravity, 10 ms steps
  AccelRejectionParams<T> p;  // trigger 5 s, ratio 4
  AccelRejectionState<T> s;
  const T dt = T(0.01);
  // WHEN it runs 20 s
  std::vector<int> used;
  for (int k = 0; k < 2000; ++k)
    if (AccelRejection<T>::update(p, s, true, dt)) used.push_back(k);
  // THEN the first 5 s are rejected; then recovery uses samples until the net time is back at 0
  // (5 s / 4 = 1.25 s), then rejection again for 5 s: bursts at [500, 625), [1125, 1250),
  // [1750, 1875)
  ASSERT_FALSE(used.empty());
  EXPECT_NEAR(used.front(), 500, 1);
  int burst = 0;
  while (burst < static_cast<int>(used.size()) && used[burst] == used.front() + burst) ++burst;
  EXPECT_NEAR(burst, 125, 2);
  EXPECT_NEAR(static_cast<double>(used.size()), 3 * 125.0, 4);
  // AND disabled, a far sample is never used
  p.enabled = false;
  AccelRejectionState<T> off;
  for (int k = 0; k < 2000; ++k) ASSERT_FALSE(AccelRejection<T>::update(p, off, true, dt));
}

// A Mahony of the robust defaults, or of the paper's form, with the README field's declination.
template <typename T>
MahonyParams<T> withSite(MahonyParams<T> p) {
  p.declination_rad = T(declinationRad());
  return p;
}

TYPED_TEST(RobustGatesTest, GivenGyroBiasAtRestWhenRobustThenLearnedWhereThePaperHoldsAnError) {
  using T = TypeParam;
  // GIVEN a resting node whose gyro reads a 1 deg/s bias, started at the truth
  const Eigen::Quaterniond truth = truthFromEuler(15 * kDeg, -10 * kDeg, 40 * kDeg);
  const Vec3<T> bias(T(0.01), T(-0.012), T(0.008));
  auto run = [&](const MahonyParams<T>& p) {
    Mahony<T> f(withSite(p), T(kDt));
    f.setState(initialisedAt<MahonyState<T>>(truth));
    runAtRest(f, truth, bias, 120000, kDt);
    if (p.rest.enabled) {
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(double(f.getState().rest.bias_S[i]), double(bias[i]), 1e-5);
    }
    return angleBetween(f.quat_WS(), truth);
  };
  // WHEN both run 120 s with ki = 0 (the robust heading returns with a time constant of some 16 s:
  // kp * mag_gain_ratio = 0.25 rad/s per unit error, on the field's horizontal share)
  MahonyParams<T> paper = paperMahonyParams<T>();
  paper.ki = T(0);
  paper.kp = T(0.5);
  const double err_paper = run(paper);
  const double err_robust = run(MahonyParams<T>{});
  // THEN the paper's proportional term holds an error near |b| / kp (> 1 deg); the robust filter's
  // rest bias removes it and the error the bias made before rest was detected has decayed
  // (float stalls once a step's correction is below half an ulp of q: at kp * ratio = 0.25 that
  // floor is some 0.08 deg of heading, docs/fusion.md)
  EXPECT_GT(err_paper, 1.0 * kDeg);
  EXPECT_LT(err_robust, (std::is_same_v<T, float> ? 0.1 : 0.02) * kDeg);
}

TYPED_TEST(RobustGatesTest, GivenAFieldTurnedAndTiltedWhenRobustThenHeadingHeldWherePaperFollows) {
  using T = TypeParam;
  // GIVEN a resting node at the truth, whose field is turned 30 deg about the vertical and its dip
  // raised 20 deg from the second second on (a magnet nearby)
  const Eigen::Quaterniond truth = truthFromEuler(5 * kDeg, 8 * kDeg, -20 * kDeg);
  const Eigen::Vector3d m_W = fieldW();
  const double h = std::hypot(m_W.x(), m_W.y());
  const double dip = std::atan2(-m_W.z(), h) - 20 * kDeg;
  const double az = std::atan2(m_W.y(), m_W.x()) + 30 * kDeg;
  const Eigen::Vector3d m_bent = m_W.norm() * Eigen::Vector3d(std::cos(dip) * std::cos(az),
                                                              std::cos(dip) * std::sin(az),
                                                              -std::sin(dip));
  auto run = [&](const MahonyParams<T>& p) {
    Mahony<T> f(withSite(p), T(kDt));
    for (int k = 0; k < 12000; ++k) {
      const Eigen::Vector3d m = k < 1000 ? m_W : m_bent;
      f.update(Vec3<T>::Zero(), cast<T>(restingF(truth)), cast<T>(truth.conjugate() * m),
               T(kDt));
    }
    return angleBetween(f.quat_WS(), truth);
  };
  // WHEN both run 12 s
  const double err_paper = run(paperMahonyParams<T>());
  const double err_robust = run(MahonyParams<T>{});
  // THEN the paper's filter turns its heading most of the way to the bent field (time constant
  // ~4 s at kp = 1); the robust one rejects it (dip 20 deg off) and holds the truth
  EXPECT_GT(err_paper, 20 * kDeg);
  EXPECT_LT(err_robust, 0.05 * kDeg);
}

TYPED_TEST(RobustGatesTest, GivenAnAccelOutsideTheBandWhenRobustThenRecoveryCorrectsTheTilt) {
  using T = TypeParam;
  // GIVEN a node at rest whose accelerometer reads 2.5 g along the true up (outside both bands),
  // started 10 deg off in roll
  const Eigen::Quaterniond truth = truthFromEuler(0, 0, 0);
  const Eigen::Quaterniond start = truthFromEuler(10 * kDeg, 0, 0);
  auto run = [&](const MahonyParams<T>& p) {
    Mahony<T> f(withSite(p), T(kDt));
    f.setState(initialisedAt<MahonyState<T>>(start));
    for (int k = 0; k < 60000; ++k)
      f.update(Vec3<T>::Zero(), cast<T>(2.5 * restingF(truth)), cast<T>(restingM(truth)),
               T(kDt));
    return f.euler().roll_rad;
  };
  // WHEN both run 60 s without the magnetometer's help on roll
  MahonyParams<T> paper = paperMahonyParams<T>();
  MahonyParams<T> robust{};
  paper.use_magnetometer = false;
  robust.use_magnetometer = false;
  // THEN the paper's gate locks the correction out for good; the robust recovery brings it back
  EXPECT_NEAR(double(run(paper)), 10 * kDeg, 1e-4);
  EXPECT_LT(std::abs(double(run(robust))), 0.1 * kDeg);
}

TYPED_TEST(RobustGatesTest, GivenAHeadingErrorWhenRobustThenReacquiredAtTheBoundedRate) {
  using T = TypeParam;
  // GIVEN a level node at rest started 20 deg off in heading
  const Eigen::Quaterniond truth = truthFromEuler(0, 0, 50 * kDeg);
  const Eigen::Quaterniond start = truthFromEuler(0, 0, 70 * kDeg);
  Mahony<T> f(withSite(MahonyParams<T>{}), T(kDt));
  f.setState(initialisedAt<MahonyState<T>>(start));
  double err_2s = 0;
  for (int k = 0; k < 120000; ++k) {
    f.update(Vec3<T>::Zero(), cast<T>(restingF(truth)), cast<T>(restingM(truth)), T(kDt));
    if (k == 1999) err_2s = angleBetween(f.quat_WS(), truth);
  }
  // WHEN 2 s have passed THEN at most mag_rate_max_rad_s * 2 s (4 deg) has been taken off
  EXPECT_GT(err_2s, (20.0 - 4.0) * kDeg - 1e-4);
  // AND after 120 s (the time constant near 16 s once below the bound) the heading is the truth
  EXPECT_LT(angleBetween(f.quat_WS(), truth), (std::is_same_v<T, float> ? 0.1 : 0.05) * kDeg);
}

}  // namespace
}  // namespace armtwin::fusion::test
