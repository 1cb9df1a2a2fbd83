#include "experiments/scoring/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond rz(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
}
Eigen::Quaterniond rx(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
}

TEST(RunningStats, GivenFourValuesWhenAddedThenHandComputedMoments) {
  RunningStats s;
  for (double x : {1.0, -2.0, 3.0, -4.0}) s.add(x);
  EXPECT_EQ(s.count(), 4);
  EXPECT_DOUBLE_EQ(s.mean(), -0.5);
  EXPECT_DOUBLE_EQ(s.rms(), std::sqrt(7.5));  // (1+4+9+16)/4
  EXPECT_DOUBLE_EQ(s.max_abs(), 4.0);
  EXPECT_DOUBLE_EQ(s.stddev(), std::sqrt(7.25));  // (2.25+2.25+12.25+12.25)/4
}

TEST(AttitudeError, GivenPureHeadingErrorThenAllOfItIsHeading) {
  const auto e = attitude_error(rz(10 * kDeg), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(e.total_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(e.heading_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(e.inclination_rad, 0.0, 1e-12);
}

TEST(AttitudeError, GivenPureTiltErrorThenAllOfItIsInclination) {
  const auto e = attitude_error(rx(10 * kDeg), Eigen::Quaterniond::Identity());
  EXPECT_NEAR(e.total_rad, 10 * kDeg, 1e-12);
  EXPECT_NEAR(e.heading_rad, 0.0, 1e-12);
  EXPECT_NEAR(e.inclination_rad, 10 * kDeg, 1e-12);
}

TEST(AttitudeError, GivenHeadingThenTiltOf90EachThenSplitAndTotalAsWorkedOut) {
  // e = Rz(90)Rx(90): w = cos45 cos45 = 0.5, so total = 2 acos(0.5) = 120 deg;
  // heading = 2 atan(tan 45) = 90 deg; inclination = 2 acos(cos 45) = 90 deg.
  const Eigen::Quaterniond q_true = rx(20 * kDeg) * rz(-30 * kDeg);
  const Eigen::Quaterniond q_est = rz(90 * kDeg) * rx(90 * kDeg) * q_true;
  const auto e = attitude_error(q_est, q_true);
  EXPECT_NEAR(e.total_rad, 120 * kDeg, 1e-9);
  EXPECT_NEAR(e.heading_rad, 90 * kDeg, 1e-9);
  EXPECT_NEAR(e.inclination_rad, 90 * kDeg, 1e-9);
  // The same rotations with the sign of a quaternion flipped describe the same error.
  Eigen::Quaterniond neg = q_est;
  neg.coeffs() *= -1.0;
  EXPECT_NEAR(attitude_error(neg, q_true).heading_rad, 90 * kDeg, 1e-9);
}

TEST(StepResponse, GivenOvershootingSeriesThenOvershootAndSettlingAsCounted) {
  const std::vector<double> t{0, 1, 2, 3, 4};
  const std::vector<double> a{0.5, 1.2, 0.96, 1.01, 1.0};
  const auto r = step_response(t, a, 0.0, 1.0, 0.05);
  EXPECT_NEAR(r.overshoot_rad, 0.2, 1e-12);
  EXPECT_TRUE(r.settled);
  EXPECT_DOUBLE_EQ(r.settling_time_s, 2.0);  // last sample outside the band is t = 1
}

TEST(StepResponse, GivenDownwardMoveThenOvershootMeasuredBelowTarget) {
  const auto r = step_response({0, 1, 2}, {-0.5, -1.3, -1.25}, 0.0, -1.0, 0.1);
  EXPECT_NEAR(r.overshoot_rad, 0.3, 1e-12);
  EXPECT_FALSE(r.settled);
}

TEST(DriftFit, GivenLinearRampThenSlopeRecovered) {
  DriftFit f;
  for (int k = 0; k < 1000; ++k) f.add(100.0 + 0.01 * k, 3.0 + 0.5 * (0.01 * k));
  EXPECT_NEAR(f.slope_per_s(), 0.5, 1e-9);
}

TEST(WrapPi, GivenAnglesOutsideRangeThenWrappedIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_pi(1.5 * std::numbers::pi), -0.5 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_pi(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_pi(std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_pi(7 * 2 * std::numbers::pi + 0.25), 0.25, 1e-9);
}

TEST(Window, GivenHalfOpenWindowThenEndExcluded) {
  const Window w{10.0, 15.0};
  EXPECT_TRUE(w.contains(10.0));
  EXPECT_TRUE(w.contains(14.999));
  EXPECT_FALSE(w.contains(15.0));
  EXPECT_FALSE(w.contains(9.999));
}

}  // namespace
}  // namespace armtwin::experiments
